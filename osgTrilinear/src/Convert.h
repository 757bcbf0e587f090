// Conversions between OpenSceneGraph's types and the math core's (internal).
#pragma once

#include <osgTrilinear/Units>
#include <osgTrilinear/math/Types>

#include <osg/BoundingBox>
#include <osg/Matrixd>
#include <osg/Vec3d>

#include <glm/gtc/type_ptr.hpp>

namespace osgTrilinear
{
namespace convert
{

inline math::Vec3 toMath(const osg::Vec3d& v)
{
    return math::Vec3(v.x(), v.y(), v.z());
}

inline osg::Vec3d toOsg(const math::Vec3& v)
{
    return osg::Vec3d(v.x, v.y, v.z);
}

// The boxes as the public <osgTrilinear/Units> converts them.
inline math::Box toMath(const osg::BoundingBoxd& b)
{
    return toMathBox(b);
}

inline osg::BoundingBoxd toOsg(const math::Box& b)
{
    return toBoundingBox(b);
}

// OSG's row-vector matrices (p' = p * M) have the memory layout of GLM's column-vector
// matrices (p' = M * p) for the same map.
inline math::Mat4 toMath(const osg::Matrixd& m)
{
    return glm::make_mat4(m.ptr());
}

inline osg::Matrixd toOsg(const math::Mat4& m)
{
    return osg::Matrixd(glm::value_ptr(m));
}

} // namespace convert
} // namespace osgTrilinear
