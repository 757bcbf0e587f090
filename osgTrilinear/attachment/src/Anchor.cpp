// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/attachment/Anchor>

#include <osg/Notify>

#include <algorithm>
#include <cmath>

namespace osgTrilinear
{

namespace
{

bool finite(const osg::Vec3d& v)
{
    return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Barycentric weights normalised to sum 1 (checked non-zero by the setters).
osg::Vec3d normalised(const osg::Vec3d& b)
{
    const double sum = b.x() + b.y() + b.z();
    return b / sum;
}

bool validBarycentric(const char* method, const osg::Vec3d& b)
{
    if (Anchor::isValidBarycentric(b))
        return true;
    OSG_WARN << "osgTrilinear::Anchor::" << method << ": "
             << (finite(b) ? "barycentric coordinates sum to zero"
                           : "non-finite barycentric coordinates")
             << ", ignored" << std::endl;
    return false;
}

} // namespace

const char* AnchorFrame::statusName(Status status)
{
    switch (status)
    {
    case VALID:
        return "valid";
    case DEGENERATE_TRIANGLE:
        return "degenerate triangle";
    case COINCIDENT_POINTS:
        return "coincident anchor points";
    case INVALID_VERTEX:
        return "invalid vertex";
    }
    return "unknown";
}

bool Anchor::isValidBarycentric(const osg::Vec3d& b)
{
    if (!finite(b))
        return false;
    const double sum = b.x() + b.y() + b.z();
    const double size = std::max({std::fabs(b.x()), std::fabs(b.y()), std::fabs(b.z())});
    return std::fabs(sum) > 1e-12 * std::max(1.0, size);
}

Anchor::Anchor() = default;

Anchor::Anchor(unsigned int v0, unsigned int v1, unsigned int v2, const osg::Vec3d& position,
               const osg::Vec3d& tangentPoint)
{
    setVertices(v0, v1, v2);
    setPosition(position);
    setTangentPoint(tangentPoint);
}

Anchor::Anchor(const Anchor& anchor, const osg::CopyOp& copyop)
    : osg::Object(anchor, copyop), _position(anchor._position), _tangentPoint(anchor._tangentPoint)
{
    std::copy(anchor._vertices, anchor._vertices + 3, _vertices);
}

void Anchor::setVertices(unsigned int v0, unsigned int v1, unsigned int v2)
{
    _vertices[0] = v0;
    _vertices[1] = v1;
    _vertices[2] = v2;
}

void Anchor::setPosition(const osg::Vec3d& barycentric)
{
    if (validBarycentric("setPosition", barycentric))
        _position = barycentric;
}

void Anchor::setTangentPoint(const osg::Vec3d& barycentric)
{
    if (validBarycentric("setTangentPoint", barycentric))
        _tangentPoint = barycentric;
}

AnchorFrame Anchor::computeFrame(const osg::Vec3d& p0, const osg::Vec3d& p1, const osg::Vec3d& p2,
                                 const osg::Vec3d& position, const osg::Vec3d& tangentPoint,
                                 double tolerance)
{
    AnchorFrame frame;
    if (!finite(p0) || !finite(p1) || !finite(p2))
    {
        frame.status = AnchorFrame::INVALID_VERTEX;
        return frame;
    }
    const osg::Vec3d b = normalised(position), c = normalised(tangentPoint);
    frame.origin = p0 * b.x() + p1 * b.y() + p2 * b.z();
    const osg::Vec3d target = p0 * c.x() + p1 * c.y() + p2 * c.z();

    const osg::Vec3d e1 = p1 - p0, e2 = p2 - p0, e3 = p2 - p1;
    const double longest = std::max({e1.length(), e2.length(), e3.length()});
    const osg::Vec3d cross = e1 ^ e2;
    const double area2 = cross.length();
    // Relative to the triangle's size: a sliver of a large triangle is as degenerate as a point.
    if (!(longest > 0.0) || !(area2 > tolerance * longest * longest))
    {
        frame.status = AnchorFrame::DEGENERATE_TRIANGLE;
        return frame;
    }
    const osg::Vec3d n = cross / area2;
    osg::Vec3d d = target - frame.origin;
    d -= n * (d * n); // into the triangle's plane
    const double length = d.length();
    if (!(length > tolerance * longest))
    {
        frame.status = AnchorFrame::COINCIDENT_POINTS;
        return frame;
    }
    frame.normal = n;
    frame.tangent = d / length;
    frame.bitangent = n ^ frame.tangent;
    frame.status = AnchorFrame::VALID;
    return frame;
}

AnchorFrame Anchor::computeFrame(const osg::Vec3Array& vertices) const
{
    for (unsigned int v : _vertices)
        if (v >= vertices.size())
        {
            AnchorFrame frame;
            frame.status = AnchorFrame::INVALID_VERTEX;
            return frame;
        }
    return computeFrame(osg::Vec3d(vertices[_vertices[0]]), osg::Vec3d(vertices[_vertices[1]]),
                        osg::Vec3d(vertices[_vertices[2]]));
}

} // namespace osgTrilinear
