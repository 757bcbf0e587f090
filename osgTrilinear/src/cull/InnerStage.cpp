// SPDX-License-Identifier: MIT
#include "cull/InnerStage.h"

#include <osgTrilinear/Convert>
#include <osgTrilinear/math/Compose>

#include "cull/Counters.h"

#include <osg/Notify>

namespace osgTrilinear
{

using namespace convert;

const char* const InnerCuboidUniform = "osgTrilinear_innerCuboid";

namespace
{

const int CuboidValues = 10;

// Domain minimum, cells per unit and the eight polynomial coefficients of a 1x1x1 grid, the
// domain less domainOrigin and the image less pointOrigin.
void setCuboid(osg::Uniform& uniform, const math::Grid& g, const math::Vec3& domainOrigin,
               const math::Vec3& pointOrigin)
{
    const math::Coefficients c = g.cell(0, 0, 0).coefficients();
    const math::Vec3 values[CuboidValues] = {g.domain().min - domainOrigin,
                                             1.0 / g.domain().size(),
                                             c.one - pointOrigin,
                                             c.x,
                                             c.y,
                                             c.z,
                                             c.xy,
                                             c.xz,
                                             c.yz,
                                             c.xyz};
    for (int i = 0; i < CuboidValues; ++i)
        uniform.setElement(i, osg::Vec3f(toOsg(values[i])));
}

osg::Uniform* newCuboidUniform()
{
    osg::Uniform* u = new osg::Uniform(osg::Uniform::FLOAT_VEC3, InnerCuboidUniform, CuboidValues);
    u->setDataVariance(osg::Object::DYNAMIC);
    return u;
}

} // namespace

osg::Uniform* identityInnerCuboid()
{
    static const osg::ref_ptr<osg::Uniform> identity = []
    {
        osg::ref_ptr<osg::Uniform> u = newCuboidUniform();
        math::Grid g; // the 1x1x1 identity of the unit cube
        setCuboid(*u, g, math::Vec3(0.0), math::Vec3(0.0));
        u->setDataVariance(osg::Object::STATIC);
        return u;
    }();
    return identity.get();
}

bool composeInnerStage(const DeformationNode& node, DeformationPath& entry,
                       const math::Vec3& pointOrigin)
{
    // The linear transforms between the two deformations compose exactly with this grid.
    math::Grid local;
    if (const math::Status s = math::compose(toMath(entry.between()), node.getGrid(), local); !s)
    {
        OSG_WARN << "osgTrilinear: composing " << node.className() << " \"" << node.getName()
                 << "\" with the transforms above it failed: " << s.message() << std::endl;
        return false;
    }
    math::ComposeOptions options;
    options.relativeTolerance = node.getCompositionTolerance();
    options.maxResolution = node.getMaxCompositionResolution();
    math::ComposeResult result;
    if (entry.parent()->kind() == DeformationPath::NO_INNER)
    {
        // The inner stage is trilinear on the GPU: a cubic grid is refined into trilinear
        // cells within the composition's tolerance (exact for a trilinear grid).
        const math::Status status = math::linearize(local, options, result);
        if (!status)
        {
            OSG_WARN << "osgTrilinear: refining the cubic " << node.className() << " \""
                     << node.getName() << "\" into trilinear cells failed: " << status.message()
                     << std::endl;
            return false;
        }
        if (result.capped && !entry.capped())
            OSG_NOTICE << "osgTrilinear: refining the cubic " << node.className() << " \""
                       << node.getName() << "\" reached the resolution cap; error " << result.error
                       << " over tolerance " << result.tolerance << std::endl;
    }
    else
    {
        // Below two or more non-linear deformations: the parent's inner stage is sampled at a
        // resolution that bounds the error.
        const math::Status status = math::compose(entry.parent()->inner(), local, options, result);
        if (!status)
        {
            OSG_WARN << "osgTrilinear: composing " << node.className() << " \"" << node.getName()
                     << "\" with the deformations above it failed: " << status.message()
                     << std::endl;
            return false;
        }
        if (result.capped && !entry.capped())
            OSG_NOTICE << "osgTrilinear: the composition of " << node.className() << " \""
                       << node.getName() << "\" reached the resolution cap; error " << result.error
                       << " over tolerance " << result.tolerance << std::endl;
    }
    entry.setInnerStage(std::move(result.grid), result.error, result.capped);
    counters::countComposition(entry.error(), entry.capped());
    if (entry.kind() == DeformationPath::INNER_CUBOID)
        setCuboid(entry.innerCuboid(newCuboidUniform), entry.inner(), entry.domainOrigin(),
                  pointOrigin);
    else
        entry.innerGridTexture().update(entry.inner(), false, entry.domainOrigin(), pointOrigin);
    return true;
}

} // namespace osgTrilinear
