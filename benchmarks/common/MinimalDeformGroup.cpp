// SPDX-License-Identifier: MIT
#include "MinimalDeformGroup.h"

#include "BenchShaders.h"

#include <osg/Image>
#include <osg/Program>
#include <osg/Texture3D>
#include <osg/Uniform>
#include <osgUtil/CullVisitor>

#include <cstdio>
#include <cstring>

namespace benchsupport
{

const char* embedded::findShader(const char* name)
{
    for (unsigned int i = 0; i < shaderFileCount; ++i)
        if (!std::strcmp(shaderFiles[i].name, name))
            return shaderFiles[i].source;
    std::fprintf(stderr, "error: no embedded shader %s\n", name);
    return nullptr;
}

// Below this group the model-view matrix is the linear part only (as below the nodekit's
// deformations) and culling is off, since the shader deforms later.
namespace
{

class MinimalDeformCullCallback : public osg::NodeCallback
{
public:
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        osgUtil::CullVisitor* cv = nv->asCullVisitor();
        if (!cv)
        {
            traverse(node, nv);
            return;
        }
        osg::CullingSet& projection = cv->getProjectionCullingStack().back();
        const osg::CullingSet::Mask savedMask = projection.getCullingMask();
        projection.setCullingMask(0);
        const osgUtil::CullVisitor::ComputeNearFarMode nearFar = cv->getComputeNearFarMode();
        cv->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
        static const osg::ref_ptr<osg::RefMatrix> identity = new osg::RefMatrix;
        cv->pushModelViewMatrix(identity.get(), osg::Transform::ABSOLUTE_RF);
        traverse(node, nv);
        cv->popModelViewMatrix();
        cv->setComputeNearFarMode(nearFar);
        projection.setCullingMask(savedMask);
    }
};

osg::ref_ptr<osg::Group> makeGroup(const osgTrilinear::math::Grid& g, const osg::Matrixd& outerMVP,
                                   bool filtered, const char* programName, const char* file)
{
    const osgTrilinear::math::IVec3 n = g.resolution();
    osg::ref_ptr<osg::Image> image = new osg::Image;
    image->allocateImage(n.x + 1, n.y + 1, n.z + 1, GL_RGBA, GL_FLOAT);
    image->setInternalTextureFormat(GL_RGBA32F_ARB);
    float* data = reinterpret_cast<float*>(image->data());
    for (const osgTrilinear::math::Vec3& p : g.points())
    {
        *data++ = float(p.x);
        *data++ = float(p.y);
        *data++ = float(p.z);
        *data++ = 1.0f;
    }
    osg::ref_ptr<osg::Texture3D> texture = new osg::Texture3D(image.get());
    texture->setInternalFormat(GL_RGBA32F_ARB);
    texture->setSourceFormat(GL_RGBA);
    texture->setSourceType(GL_FLOAT);
    const osg::Texture::FilterMode filter = filtered ? osg::Texture::LINEAR : osg::Texture::NEAREST;
    texture->setFilter(osg::Texture::MIN_FILTER, filter);
    texture->setFilter(osg::Texture::MAG_FILTER, filter);
    texture->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
    texture->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
    texture->setWrap(osg::Texture::WRAP_R, osg::Texture::CLAMP_TO_EDGE);
    texture->setResizeNonPowerOfTwoHint(false);
    texture->setUseHardwareMipMapGeneration(false);

    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->setName(programName);
    const char* source = embedded::findShader(file);
    program->addShader(new osg::Shader(osg::Shader::VERTEX, source ? source : ""));

    const unsigned int unit = 7;
    osg::ref_ptr<osg::Group> group = new osg::Group;
    osg::StateSet* ss = group->getOrCreateStateSet();
    ss->setAttributeAndModes(program.get());
    ss->setTextureAttribute(unit, texture.get()); // no fixed-function texturing mode
    ss->addUniform(new osg::Uniform("bench_grid", int(unit)));
    osg::ref_ptr<osg::Uniform> res = new osg::Uniform(osg::Uniform::INT_VEC3, "bench_resolution");
    res->set(n.x, n.y, n.z);
    ss->addUniform(res.get());
    const osgTrilinear::math::Box& d = g.domain();
    const osgTrilinear::math::Vec3 scale = osgTrilinear::math::Vec3(n) / d.size();
    ss->addUniform(new osg::Uniform("bench_domainMin",
                                    osg::Vec3f(float(d.min.x), float(d.min.y), float(d.min.z))));
    ss->addUniform(new osg::Uniform("bench_domainScale",
                                    osg::Vec3f(float(scale.x), float(scale.y), float(scale.z))));
    ss->addUniform(new osg::Uniform("bench_outerModelViewProjection", osg::Matrixf(outerMVP)));
    group->setCullCallback(new MinimalDeformCullCallback);
    return group;
}

} // namespace

osg::ref_ptr<osg::Group> makeMinimalDeformGroup(const osgTrilinear::math::Grid& g,
                                                const osg::Matrixd& outerMVP, bool filtered)
{
    return filtered
               ? makeGroup(g, outerMVP, true, "bench_minimal_filtered",
                           "bench_minimal_filtered.vert")
               : makeGroup(g, outerMVP, false, "bench_minimal_trilinear", "bench_minimal.vert");
}

osg::ref_ptr<osg::Group> makeMinimalLitDeformGroup(const osgTrilinear::math::Grid& g,
                                                   const osg::Matrixd& outerModelView,
                                                   const osg::Matrixd& projection)
{
    osg::ref_ptr<osg::Group> group = makeGroup(g, outerModelView * projection, false,
                                               "bench_minimal_lit", "bench_minimal_lit.vert");
    group->getStateSet()->addUniform(
        new osg::Uniform("bench_outerModelView", osg::Matrixf(outerModelView)));
    return group;
}

} // namespace benchsupport
