// The bare minimal trilinear shader of the benchmarks: eight texelFetch and the polynomial,
// position only, set up outside the nodekit. It is the limit any implementation can reach on the
// same mesh (issues 6 and 7), so the frame benchmarks measure the nodekit against it.
#pragma once

#include <osgTrilinear/math/Grid>

#include <osg/Group>
#include <osg/Image>
#include <osg/Program>
#include <osg/Texture3D>
#include <osg/Uniform>
#include <osgUtil/CullVisitor>

namespace benchsupport
{

inline const char* const MinimalVertexShader = R"(#version 130
// Eight texelFetch and the trilinear polynomial, position only: nothing else.
uniform sampler3D bench_grid;
uniform ivec3 bench_resolution;
uniform vec3 bench_domainMin;
uniform vec3 bench_domainScale;
uniform mat4 bench_outerModelViewProjection;

void main()
{
    vec3 q = (gl_ModelViewMatrix * gl_Vertex).xyz;
    vec3 s = (q - bench_domainMin) * bench_domainScale;
    vec3 f = clamp(floor(s), vec3(0.0), vec3(bench_resolution - 1));
    ivec3 c = ivec3(f);
    vec3 t = s - f;
    vec3 p0 = texelFetch(bench_grid, c, 0).xyz;
    vec3 p1 = texelFetch(bench_grid, c + ivec3(1, 0, 0), 0).xyz;
    vec3 p2 = texelFetch(bench_grid, c + ivec3(0, 1, 0), 0).xyz;
    vec3 p3 = texelFetch(bench_grid, c + ivec3(1, 1, 0), 0).xyz;
    vec3 p4 = texelFetch(bench_grid, c + ivec3(0, 0, 1), 0).xyz;
    vec3 p5 = texelFetch(bench_grid, c + ivec3(1, 0, 1), 0).xyz;
    vec3 p6 = texelFetch(bench_grid, c + ivec3(0, 1, 1), 0).xyz;
    vec3 p7 = texelFetch(bench_grid, c + ivec3(1, 1, 1), 0).xyz;
    vec3 cx = p1 - p0;
    vec3 cy = p2 - p0;
    vec3 cz = p4 - p0;
    vec3 cxy = p3 - p2 - cx;
    vec3 cxz = p5 - p4 - cx;
    vec3 cyz = p6 - p4 - cy;
    vec3 cxyz = p7 - p6 - p5 + p4 - cxy;
    vec3 p = p0 + cx * t.x + cy * t.y + cz * t.z + cxy * (t.x * t.y) + cxz * (t.x * t.z) +
             cyz * (t.y * t.z) + cxyz * (t.x * t.y * t.z);
    gl_Position = bench_outerModelViewProjection * vec4(p, 1.0);
}
)";

// The same limit with one filtered fetch (the paper's way, the HARDWARE mode's): the texture
// unit's trilinear filter does the interpolation, inside the domain only.
inline const char* const MinimalFilteredVertexShader = R"(#version 130
uniform sampler3D bench_grid;
uniform ivec3 bench_resolution;
uniform vec3 bench_domainMin;
uniform vec3 bench_domainScale;
uniform mat4 bench_outerModelViewProjection;

void main()
{
    vec3 q = (gl_ModelViewMatrix * gl_Vertex).xyz;
    vec3 s = (q - bench_domainMin) * bench_domainScale;
    vec3 p = texture(bench_grid, (s + 0.5) / vec3(bench_resolution + 1)).xyz;
    gl_Position = bench_outerModelViewProjection * vec4(p, 1.0);
}
)";

// Below this group the model-view matrix is the linear part only (as below the nodekit's
// deformations) and culling is off, since the shader deforms later.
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

// A group that draws its children through the minimal shader with grid g, the grid's space
// mapped to clip space by outerMVP (OSG's row-vector convention: view * projection); filtered:
// the one-fetch shader instead of the eight texelFetch.
inline osg::ref_ptr<osg::Group> makeMinimalDeformGroup(const osgTrilinear::math::Grid& g,
                                                       const osg::Matrixd& outerMVP,
                                                       bool filtered = false)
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
    program->setName(filtered ? "bench_minimal_filtered" : "bench_minimal_trilinear");
    program->addShader(new osg::Shader(osg::Shader::VERTEX, filtered ? MinimalFilteredVertexShader
                                                                     : MinimalVertexShader));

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

} // namespace benchsupport
