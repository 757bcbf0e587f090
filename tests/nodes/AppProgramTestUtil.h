// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Shared helpers of the application-program GL tests: plain-OSG shaders, the test content, the
// bent and near-identity grids, rendering, and the comparison with the thresholds of issue 10
// (<= 1% silhouette mismatch, <= 2% mean colour difference over the object).
#pragma once

#include <osgTrilinear/Bake>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <support/ImageCompare.h>

#include "NodeTestUtil.h"

#include <osg/Geode>
#include <osg/Program>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

namespace appprogram
{

using namespace osgTrilinear;

inline const osg::Vec4 Background(0.2f, 0.2f, 0.4f, 1.0f);
inline const osg::Vec4ub BackgroundUB(51, 51, 102, 255);

// Three vertex shaders of the same shading, as plain OpenSceneGraph applications write them.
inline const char* const FtransformVertex = R"(#version 120
varying vec3 eyeNormal;
varying vec3 objectPosition;
void main()
{
    eyeNormal = normalize(gl_NormalMatrix * gl_Normal);
    objectPosition = gl_Vertex.xyz;
    gl_Position = ftransform();
}
)";

inline const char* const MvpVertex = R"(#version 120
varying vec3 eyeNormal;
varying vec3 objectPosition;
void main()
{
    eyeNormal = normalize(gl_NormalMatrix * gl_Normal);
    objectPosition = gl_Vertex.xyz;
    vec4 eye = gl_ModelViewMatrix * gl_Vertex; // unused, but must deform too
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
)";

// With osg::State's vertex attribute aliasing and model-view/projection uniforms.
inline const char* const OsgUniformsVertex = R"(#version 130
in vec4 osg_Vertex;
in vec3 osg_Normal;
uniform mat4 osg_ModelViewMatrix, osg_ModelViewProjectionMatrix;
uniform mat3 osg_NormalMatrix;
out vec3 eyeNormal;
out vec3 objectPosition;
void main()
{
    eyeNormal = normalize(osg_NormalMatrix * osg_Normal);
    objectPosition = osg_Vertex.xyz;
    gl_Position = osg_ModelViewProjectionMatrix * osg_Vertex;
}
)";

// Diffuse from the eye-space normal; stripes from the object coordinates where asked.
inline const char* const ShadingFragment = R"(#version 120
varying vec3 eyeNormal;
varying vec3 objectPosition;
uniform bool stripes;
void main()
{
    float d = max(dot(normalize(eyeNormal), normalize(vec3(0.3, 0.5, 1.0))), 0.0);
    vec3 base = vec3(1.0, 0.55, 0.1);
    if (stripes && fract(objectPosition.x * 1.5) > 0.5)
        base = vec3(0.1, 0.8, 0.4);
    gl_FragColor = vec4(base * (0.2 + 0.8 * d), 1.0);
}
)";

enum class Variant
{
    Ftransform,
    ModelViewProjection,
    OsgUniforms
};

inline const char* vertexSource(Variant v)
{
    return v == Variant::Ftransform            ? FtransformVertex
           : v == Variant::ModelViewProjection ? MvpVertex
                                               : OsgUniformsVertex;
}

inline osg::ref_ptr<osg::Program> userProgram(Variant v)
{
    osg::ref_ptr<osg::Program> p = new osg::Program;
    p->setName(v == Variant::Ftransform            ? "user_ftransform"
               : v == Variant::ModelViewProjection ? "user_mvp"
                                                   : "user_osg_uniforms");
    p->addShader(new osg::Shader(osg::Shader::VERTEX, vertexSource(v)));
    p->addShader(new osg::Shader(osg::Shader::FRAGMENT, ShadingFragment));
    return p;
}

// An ellipsoid along x (radii 2, 0.6, 0.6) with unit normals.
inline osg::ref_ptr<osg::Geode> makeContent()
{
    osg::ref_ptr<osg::Geometry> g = nodetest::makeSphere(osg::Vec3(), 1.0f, 96, 40);
    osg::Vec3Array* v = static_cast<osg::Vec3Array*>(g->getVertexArray());
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    const osg::Vec3 radii(2.0f, 0.6f, 0.6f);
    for (osg::Vec3& p : *v)
    {
        osg::Vec3 normal(p.x() / radii.x(), p.y() / radii.y(), p.z() / radii.z());
        normal.normalize();
        n->push_back(normal);
        p = osg::Vec3(p.x() * radii.x(), p.y() * radii.y(), p.z() * radii.z());
    }
    g->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g.get());
    return geode;
}

inline const osgTrilinear::math::Box ContentBox(osgTrilinear::math::Vec3(-2.2, -0.8, -0.8),
                                                osgTrilinear::math::Vec3(2.2, 0.8, 0.8));

// The ellipsoid bent along x into an arc towards +y.
inline osg::ref_ptr<DeformationGrid> bentGrid()
{
    namespace m = osgTrilinear::math;
    m::Grid g;
    EXPECT_TRUE(
        m::Grid::sample(m::IVec3(12, 2, 2), ContentBox, m::bend(ContentBox, m::Axis::X, 2.0), g)
            .ok());
    osg::ref_ptr<DeformationGrid> node = new DeformationGrid;
    node->setGrid(g);
    return node;
}

// The identity plus 1e-4 of the extent (a smooth bulge): non-linear, so the GPU path is taken.
inline osg::ref_ptr<DeformationGrid> nearIdentityGrid()
{
    namespace m = osgTrilinear::math;
    const m::Vec3 size = ContentBox.size();
    const double eps = 1e-4 * std::max(size.x, std::max(size.y, size.z));
    m::Grid g;
    EXPECT_TRUE(m::Grid::sample(
                    m::IVec3(4, 2, 2), ContentBox,
                    [&](const m::Vec3& p)
                    {
                        const m::Vec3 u = (p - ContentBox.min) / size;
                        return p + m::Vec3(0.0, eps * u.x * u.x * u.z, 0.0);
                    },
                    g)
                    .ok());
    osg::ref_ptr<DeformationGrid> node = new DeformationGrid;
    node->setGrid(g);
    return node;
}

struct Render
{
    bool osgUniforms = false; // vertex attribute aliasing and matrix uniforms
    std::optional<osg::Matrixd> view;
    int frames = 2; // osgAnimation's hardware paths set up over the first updates
};

inline osg::ref_ptr<osg::Image> render(osg::Node* scene, const Render& how = Render())
{
    RenderOptions o;
    o.width = 200;
    o.height = 150;
    o.clearColor = Background;
    o.computeNearFar = false;
    o.zNear = 0.5;
    o.zFar = 50.0;
    o.viewMatrix = how.view ? *how.view
                            : osg::Matrixd::lookAt(osg::Vec3d(0, 0.5, 9.0), osg::Vec3d(0, 0.5, 0),
                                                   osg::Vec3d(0, 1, 0));
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    EXPECT_TRUE(viewer->valid());
    if (!viewer->valid())
        return nullptr;
    if (how.osgUniforms)
    {
        osg::State* state = viewer->getCamera()->getGraphicsContext()->getState();
        state->setUseVertexAttributeAliasing(true);
        state->setUseModelViewAndProjectionUniforms(true);
    }
    viewer->setSceneData(scene);
    FrameCapture capture;
    for (int i = 0; i < how.frames; ++i)
        capture = viewer->renderFrame();
    EXPECT_TRUE(capture.drawn);
    return capture.color;
}

inline bool isObject(const osg::Image& image, int x, int y)
{
    const osg::Vec4ub p = testsupport::pixelAt(image, x, y);
    return p.r() != BackgroundUB.r() || p.g() != BackgroundUB.g() || p.b() != BackgroundUB.b();
}

/** How an image compares with its reference: silhouettes and colours over the object. */
struct Comparison
{
    unsigned int referencePixels = 0, actualPixels = 0;
    double silhouetteMismatch = 1.0;  ///< pixels in exactly one silhouette / reference pixels
    double meanColorDifference = 1.0; ///< mean |a - b| / 255 over both silhouettes, RGB
};

inline Comparison compare(const osg::Image& reference, const osg::Image& actual)
{
    Comparison c;
    unsigned int onlyOne = 0, either = 0;
    double sum = 0.0;
    for (int y = 0; y < reference.t(); ++y)
        for (int x = 0; x < reference.s(); ++x)
        {
            const bool r = isObject(reference, x, y), a = isObject(actual, x, y);
            c.referencePixels += r;
            c.actualPixels += a;
            onlyOne += r != a;
            if (!r && !a)
                continue;
            ++either;
            const osg::Vec4ub p = testsupport::pixelAt(reference, x, y);
            const osg::Vec4ub q = testsupport::pixelAt(actual, x, y);
            for (int k = 0; k < 3; ++k)
                sum += std::abs(int(p[k]) - int(q[k])) / 255.0;
        }
    if (c.referencePixels)
        c.silhouetteMismatch = double(onlyOne) / c.referencePixels;
    if (either)
        c.meanColorDifference = sum / (3.0 * either);
    return c;
}

inline void expectMatch(const osg::Image* reference, const osg::Image* actual,
                        const std::string& what, unsigned int minPixels = 2000)
{
    ASSERT_TRUE(reference && actual);
    const Comparison c = compare(*reference, *actual);
    std::printf("[ programs ] %-40s object %5u (reference %5u)  silhouette %.4f  colour %.4f\n",
                what.c_str(), c.actualPixels, c.referencePixels, c.silhouetteMismatch,
                c.meanColorDifference);
    EXPECT_GT(c.referencePixels, minPixels) << what << ": the reference shows too little";
    EXPECT_LE(c.silhouetteMismatch, 0.01) << what;
    EXPECT_LE(c.meanColorDifference, 0.02) << what;
    if (c.silhouetteMismatch > 0.01 || c.meanColorDifference > 0.02)
    {
        testsupport::writeTestImage(*reference, what + "_reference");
        testsupport::writeTestImage(*actual, what + "_actual");
    }
}

// The CPU bake of content under grid, in the grid's parent space.
inline osg::ref_ptr<osg::Node> baked(const DeformationGrid& grid, osg::Node* content)
{
    osg::ref_ptr<DeformationGrid> source = new DeformationGrid(grid);
    source->removeChildren(0, source->getNumChildren());
    source->addChild(content);
    return bakeDeformations(*source);
}

inline osg::ref_ptr<osg::Group> plainScene(osg::Node* content, osg::Program* program, bool stripes)
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->getOrCreateStateSet()->setAttribute(program);
    root->getOrCreateStateSet()->addUniform(new osg::Uniform("stripes", stripes));
    root->addChild(content);
    return root;
}

} // namespace appprogram
