// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/math/DeformSpec>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace osgTrilinear
{
namespace math
{
namespace deform
{

namespace
{

constexpr int DefaultCells = 16;

bool parseNumber(const std::string& text, double& value)
{
    if (text.empty())
        return false;
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    value = std::strtod(begin, &end);
    return end == begin + text.size() && errno == 0 && std::isfinite(value);
}

bool parseInt(const std::string& text, int& value)
{
    if (text.empty() || text.size() > 9)
        return false;
    for (char c : text)
        if (!std::isdigit(static_cast<unsigned char>(c)))
            return false;
    value = std::atoi(text.c_str());
    return true;
}

std::string trim(const std::string& s)
{
    const std::size_t b = s.find_first_not_of(" \t");
    if (b == std::string::npos)
        return std::string();
    const std::size_t e = s.find_last_not_of(" \t");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> splitCommas(const std::string& s)
{
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (;;)
    {
        const std::size_t comma = s.find(',', start);
        parts.push_back(trim(s.substr(start, comma - start)));
        if (comma == std::string::npos)
            return parts;
        start = comma + 1;
    }
}

struct KindInfo
{
    const char* name;
    std::size_t minNumbers, maxNumbers; // numeric arguments
    bool takesAxis;                     // one optional axis after the numbers
    const char* signature;
    const char* description;
};

const KindInfo Kinds[] = {
    {"twist", 1, 1, true, "twist(angle[,axis])",
     "rotation about the axis through the box centre, 0 at the box minimum to angle at its "
     "maximum (axis z by default)"},
    {"bend", 1, 1, true, "bend(angle[,axis])",
     "the extent along axis bent into an arc of angle, curving towards the next axis (x->y, "
     "y->z, z->x; axis x by default)"},
    {"taper", 1, 1, true, "taper(scale[,axis])",
     "the two other axes scaled about the centre, 1 at the box minimum to scale at its maximum "
     "(axis z by default)"},
    {"cylinder", 1, 2, false, "cylinder(angle[,radius])",
     "x wrapped around the y axis over angle, z added to the radius (default radius: x extent / "
     "angle, lengths kept)"},
    {"torus", 2, 4, false, "torus(majorAngle,minorAngle[,majorRadius,minorRadius])",
     "x wrapped over the major angle, y over the minor angle, z added to the minor radius "
     "(default radii: x extent / major, y extent / minor)"},
};

// One line that names the mistake; the full usage is on request (osgconv --format deform).
math::Status error(const std::string& what)
{
    return math::Status::error(what);
}

} // namespace

std::vector<KindHelp> kinds()
{
    std::vector<KindHelp> help;
    for (const KindInfo& k : Kinds)
        help.push_back({k.signature, k.description});
    return help;
}

math::Status parse(const std::string& fileName, Spec& spec)
{
    std::string name = fileName;
    const std::string ext = ".deform";
    if (name.size() >= ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0)
        name.resize(name.size() - ext.size());
    if (name.empty() || name.back() != ')')
        return error("'" + fileName + "' does not end in '<kind>(<arguments>).deform'");
    const std::size_t open = name.rfind('(');
    if (open == std::string::npos)
        return error("'" + fileName + "' has no '(' before the arguments");
    std::size_t start = open; // the kind: the letters before '('
    while (start > 0 && std::isalpha(static_cast<unsigned char>(name[start - 1])))
        --start;
    if (start > 0 && (name[start - 1] == '(' || name[start - 1] == ')'))
        return error("unbalanced parentheses in '" + fileName + "'");
    if (start == open || start < 2 || name[start - 1] != '.')
        return error("'" + fileName + "' has no '<model file>.<kind>(' before the arguments");
    spec.modelFile = name.substr(0, start - 1);
    spec.kind = name.substr(start, open - start);
    const std::string args = name.substr(open + 1, name.size() - open - 2);
    if (args.find_first_of("()") != std::string::npos)
        return error("unbalanced parentheses in '" + fileName + "'");

    const KindInfo* kind = nullptr;
    for (const KindInfo& k : Kinds)
        if (spec.kind == k.name)
            kind = &k;
    if (!kind)
    {
        std::string known;
        for (const KindInfo& k : Kinds)
            known += std::string(known.empty() ? "" : ", ") + k.signature;
        return error("unknown deformation '" + spec.kind + "' (known: " + known + ")");
    }

    std::vector<std::string> parts =
        trim(args).empty() ? std::vector<std::string>() : splitCommas(args);
    spec.numbers.clear();
    spec.axisGiven = false;
    if (kind->takesAxis && parts.size() == kind->maxNumbers + 1)
    {
        if (!parseAxis(parts.back(), spec.axis))
            return error(std::string(kind->name) + ": axis '" + parts.back() +
                         "' is not x, y or z in " + kind->signature);
        spec.axisGiven = true;
        parts.pop_back();
    }
    if (parts.size() < kind->minNumbers || parts.size() > kind->maxNumbers)
        return error(std::string(kind->name) + " takes " + kind->signature + ", not '" + args +
                     "'");
    for (const std::string& p : parts)
    {
        double v = 0.0;
        if (!parseNumber(p, v))
            return error(std::string(kind->name) + ": '" + p + "' is not a finite number in " +
                         kind->signature);
        spec.numbers.push_back(v);
    }
    if (!spec.axisGiven)
        spec.axis = spec.kind == "bend" ? math::Axis::X : math::Axis::Z;
    if (spec.kind == "cylinder" || spec.kind == "torus")
    {
        if (spec.numbers[0] == 0.0 || (spec.kind == "torus" && spec.numbers[1] == 0.0))
            return error(spec.kind + ": the angles must not be 0");
        for (std::size_t i = spec.kind == "torus" ? 2 : 1; i < spec.numbers.size(); ++i)
            if (spec.numbers[i] <= 0.0)
                return error(spec.kind + ": the radii must be positive");
    }
    return math::Status();
}

math::Status parseResolution(const std::string& text, math::IVec3& res)
{
    const std::vector<std::string> parts = splitCommas(text);
    int v[3] = {0, 0, 0};
    if (parts.size() != 1 && parts.size() != 3)
        return math::Status::error("DeformResolution '" + text + "' is not N or NX,NY,NZ");
    for (std::size_t i = 0; i < parts.size(); ++i)
        if (!parseInt(parts[i], v[i]))
            return math::Status::error("DeformResolution '" + text +
                                       "' is not N or NX,NY,NZ (positive integers)");
    res = parts.size() == 1 ? math::IVec3(v[0]) : math::IVec3(v[0], v[1], v[2]);
    const math::Status s = math::Grid::checkResolution(res);
    if (!s)
        return math::Status::error("DeformResolution '" + text + "': " + s.message());
    return s;
}

math::IVec3 defaultResolution(const Spec& spec)
{
    const int a = int(spec.axis);
    math::IVec3 res(1);
    if (spec.kind == "twist")
    {
        // Rotating cross-sections: fine along the axis, some cells across it.
        res = math::IVec3(4);
        res[a] = DefaultCells * 2;
    }
    else if (spec.kind == "taper")
    {
        // Bilinear in the cross-section already; the axis scales linearly.
        res = math::IVec3(1);
        res[a] = DefaultCells;
    }
    else if (spec.kind == "bend")
    {
        res = math::IVec3(1);
        res[a] = DefaultCells * 2;
        res[(a + 1) % 3] = 2;
    }
    else if (spec.kind == "cylinder")
        res = math::IVec3(DefaultCells * 2, 1, 2);
    else if (spec.kind == "torus")
        res = math::IVec3(DefaultCells * 2, DefaultCells, 2);
    return res;
}

math::Status parseSmooth(const std::string& text, math::Interpolation& kind)
{
    if (text.empty() || text == "CUBIC_BSPLINE")
        kind = math::Interpolation::CubicBSpline;
    else if (text == "CATMULL_ROM")
        kind = math::Interpolation::CatmullRom;
    else if (text == "TRILINEAR")
        kind = math::Interpolation::Trilinear;
    else
        return math::Status::error("DeformSmooth '" + text +
                                   "' is not CUBIC_BSPLINE, CATMULL_ROM or TRILINEAR");
    return math::Status();
}

math::Status parseBorderRule(const std::string& text, math::BorderRule& rule)
{
    if (text == "LINEAR")
        rule = math::BorderRule::Linear;
    else if (text == "CLAMPED")
        rule = math::BorderRule::Clamped;
    else if (text == "ZERO")
        rule = math::BorderRule::Zero;
    else
        return math::Status::error("DeformBorder '" + text + "' is not LINEAR, CLAMPED or ZERO");
    return math::Status();
}

math::Status parseStrength(const std::string& text, double& strength)
{
    // The whole text a number, in [0, 1] (NaN and infinities fail the range test).
    char* end = nullptr;
    const double value = text.empty() ? std::nan("") : std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(value >= 0.0 && value <= 1.0))
        return math::Status::error("DeformStrength '" + text + "' is not a number in [0, 1]");
    strength = value;
    return math::Status();
}

math::Status makeGrid(const Spec& spec, const math::Box& box, const math::IVec3& res,
                      math::Grid& grid, math::Interpolation kind, math::BorderRule rule)
{
    const std::vector<double>& n = spec.numbers;
    const math::Vec3 size = box.size();
    math::Function f;
    if (spec.kind == "twist")
        f = math::twist(box, spec.axis, degreesToRadians(n[0]));
    else if (spec.kind == "taper")
        f = math::taper(box, spec.axis, n[0]);
    else if (spec.kind == "bend")
        f = math::bend(box, spec.axis, degreesToRadians(n[0]));
    else if (spec.kind == "cylinder")
    {
        const double angle = degreesToRadians(n[0]);
        const double radius = n.size() > 1 ? n[1] : size.x / std::abs(angle);
        f = math::cylinder(box, radius, angle);
    }
    else if (spec.kind == "torus")
    {
        const double major = degreesToRadians(n[0]), minor = degreesToRadians(n[1]);
        const double bigR = n.size() > 2 ? n[2] : size.x / std::abs(major);
        const double smallR = n.size() > 3 ? n[3] : size.y / std::abs(minor);
        f = math::torus(box, bigR, smallR, major, minor);
    }
    else
        return math::Status::error("unknown deformation '" + spec.kind + "'");
    return math::Grid::sample(res, box, f, kind, rule, grid);
}

} // namespace deform
} // namespace math
} // namespace osgTrilinear
