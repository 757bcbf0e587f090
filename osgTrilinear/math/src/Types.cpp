// SPDX-License-Identifier: MIT
#include <osgTrilinear/math/Types>

#include <algorithm>
#include <limits>
#include <sstream>

namespace osgTrilinear
{
namespace math
{

bool isFinite(const Mat4& m)
{
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r]))
                return false;
    return true;
}

Status Status::error(std::string message)
{
    Status s;
    s._ok = false;
    s._message = std::move(message);
    return s;
}

bool Box::isValidDomain() const
{
    return checkDomain().ok();
}

Status Box::checkDomain() const
{
    if (!isFinite(min) || !isFinite(max))
        return Status::error("domain box is not finite");
    // Before the range: an empty box is often one that was never expanded (+-huge corners).
    if (max.x < min.x || max.y < min.y || max.z < min.z)
    {
        std::ostringstream msg;
        msg << "domain box is empty (min above max): min (" << min.x << ", " << min.y << ", "
            << min.z << "), max (" << max.x << ", " << max.y << ", " << max.z << ")";
        return Status::error(msg.str());
    }
    if (!isInRange(min) || !isInRange(max))
        return Status::error("domain box reaches beyond +-1e30 (math::MaxCoordinate)");
    if (!(max.x > min.x && max.y > min.y && max.z > min.z))
    {
        std::ostringstream msg;
        msg << "domain box is empty or of zero extent: min (" << min.x << ", " << min.y << ", "
            << min.z << "), max (" << max.x << ", " << max.y << ", " << max.z << ")";
        return Status::error(msg.str());
    }
    // The unit mapping divides by the extent: refuse extents that underflow against the
    // box's position (they would give infinite unit coordinates).
    const Vec3 extent = max - min;
    const double scale = std::max({std::abs(min.x), std::abs(min.y), std::abs(min.z),
                                   std::abs(max.x), std::abs(max.y), std::abs(max.z), 1e-300});
    if (std::min({extent.x, extent.y, extent.z}) <= scale * 1e-12 || !isFinite(1.0 / extent))
        return Status::error("domain box extent is too small for its position");
    return Status();
}

Box fitDomain(const Box& bound)
{
    Box box = bound;
    const Vec3 size = box.size();
    const double largest = std::max({size.x, size.y, size.z});
    const double pad = largest > 0.0 ? 1e-3 * largest : 0.5;
    for (int a = 0; a < 3; ++a)
        if (!(size[a] > 0.0))
        {
            box.min[a] -= pad;
            box.max[a] += pad;
        }
    return box;
}

Box Box::empty()
{
    const double inf = std::numeric_limits<double>::infinity();
    return Box(Vec3(inf), Vec3(-inf));
}

void Box::expand(const Vec3& p)
{
    min = glm::min(min, p);
    max = glm::max(max, p);
}

bool Box::contains(const Vec3& p, double margin) const
{
    return p.x >= min.x - margin && p.y >= min.y - margin && p.z >= min.z - margin &&
           p.x <= max.x + margin && p.y <= max.y + margin && p.z <= max.z + margin;
}

} // namespace math
} // namespace osgTrilinear
