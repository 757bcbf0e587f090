// SPDX-License-Identifier: MIT
// The application's own shaders under a deformation (issue 4 point 3): a subtree with its own
// osg::Program, a toon shader whose vertex shader calls osgTrilinear_deformVertex() and
// osgTrilinear_deformNormal() (added with addDeformationShaders()), renders deformed and with the
// user's shading. The reference is the CPU-baked geometry (bakeDeformations()) drawn with the
// same toon fragment shader and a plain vertex shader.
#include <osgTrilinear/Bake>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <support/ImageCompare.h>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Program>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

using namespace osgTrilinear;
using testsupport::compareImages;

namespace
{

const osg::Vec4 Background(0.2f, 0.2f, 0.4f, 1.0f);
const osg::Vec4ub BackgroundUB(51, 51, 102, 255);

const char* ToonDeformedVertex = R"(#version 130
vec4 osgTrilinear_deformVertex(vec4 vertex, out mat3 jacobian);
vec3 osgTrilinear_deformNormal(vec3 normal, mat3 jacobian);
out vec3 toonNormal;
void main()
{
    mat3 jacobian;
    vec4 ec = osgTrilinear_deformVertex(gl_Vertex, jacobian);
    toonNormal = osgTrilinear_deformNormal(gl_Normal, jacobian);
    gl_Position = gl_ProjectionMatrix * ec;
}
)";

// The same shading for plain (already deformed) geometry.
const char* ToonPlainVertex = R"(#version 130
out vec3 toonNormal;
void main()
{
    toonNormal = normalize(gl_NormalMatrix * gl_Normal);
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
)";

// N.L in eye space quantised into three bands.
const char* ToonFragment = R"(#version 130
in vec3 toonNormal;
void main()
{
    float d = max(dot(normalize(toonNormal), normalize(vec3(0.3, 0.5, 1.0))), 0.0);
    float band = d > 0.8 ? 1.0 : (d > 0.4 ? 0.6 : 0.25);
    gl_FragColor = vec4(vec3(1.0, 0.55, 0.1) * band, 1.0);
}
)";

// An ellipsoid elongated along x, with unit normals.
osg::ref_ptr<osg::Geode> makeEllipsoid(const osg::Vec3& radii, int slices, int stacks)
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    for (int j = 0; j <= stacks; ++j)
        for (int i = 0; i <= slices; ++i)
        {
            const double phi = osg::PI * j / stacks, theta = 2.0 * osg::PI * i / slices;
            const osg::Vec3 d(std::cos(phi), std::sin(phi) * std::cos(theta),
                              std::sin(phi) * std::sin(theta));
            v->push_back(osg::Vec3(d.x() * radii.x(), d.y() * radii.y(), d.z() * radii.z()));
            osg::Vec3 normal(d.x() / radii.x(), d.y() / radii.y(), d.z() / radii.z());
            normal.normalize();
            n->push_back(normal);
        }
    osg::ref_ptr<osg::DrawElementsUInt> e = new osg::DrawElementsUInt(GL_TRIANGLES);
    for (int j = 0; j < stacks; ++j)
        for (int i = 0; i < slices; ++i)
        {
            const unsigned a = j * (slices + 1) + i, b = a + 1, c = a + slices + 1, d = c + 1;
            for (unsigned idx : {a, b, c, b, d, c})
                e->push_back(idx);
        }
    g->setVertexArray(v.get());
    g->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(e.get());
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g.get());
    return geode;
}

osg::ref_ptr<osg::Program> toonProgram(bool deforming)
{
    osg::ref_ptr<osg::Program> p = new osg::Program;
    p->setName(deforming ? "toon_deformed" : "toon_plain");
    p->addShader(
        new osg::Shader(osg::Shader::VERTEX, deforming ? ToonDeformedVertex : ToonPlainVertex));
    p->addShader(new osg::Shader(osg::Shader::FRAGMENT, ToonFragment));
    if (deforming)
        addDeformationShaders(p.get(), DeformationNode::PRECISE);
    return p;
}

// The ellipsoid bent along x into an arc towards +y.
osg::ref_ptr<DeformationGrid> bentGrid()
{
    namespace m = osgTrilinear::math;
    const m::Box box(m::Vec3(-2.2, -0.8, -0.8), m::Vec3(2.2, 0.8, 0.8));
    m::Grid g;
    EXPECT_TRUE(m::Grid::sample(m::IVec3(12, 2, 2), box, m::bend(box, m::Axis::X, 2.0), g).ok());
    osg::ref_ptr<DeformationGrid> node = new DeformationGrid;
    node->setGrid(g);
    return node;
}

osg::ref_ptr<osg::Image> render(osg::Node* scene)
{
    RenderOptions o;
    o.width = 256;
    o.height = 192;
    o.clearColor = Background;
    o.computeNearFar = false;
    o.zNear = 0.5;
    o.zFar = 50.0;
    o.viewMatrix =
        osg::Matrixd::lookAt(osg::Vec3d(0, 0.5, 9.0), osg::Vec3d(0, 0.5, 0), osg::Vec3d(0, 1, 0));
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    EXPECT_TRUE(viewer->valid());
    viewer->setSceneData(scene);
    FrameCapture capture;
    for (int i = 0; i < 3; ++i)
        capture = viewer->renderFrame();
    EXPECT_TRUE(capture.drawn);
    return capture.color;
}

// Pixels that are not background, as a mask.
std::vector<bool> silhouette(const osg::Image& image)
{
    std::vector<bool> mask(std::size_t(image.s()) * image.t());
    for (int y = 0; y < image.t(); ++y)
        for (int x = 0; x < image.s(); ++x)
        {
            const osg::Vec4ub p = testsupport::pixelAt(image, x, y);
            mask[std::size_t(y) * image.s() + x] =
                p.r() != BackgroundUB.r() || p.g() != BackgroundUB.g() || p.b() != BackgroundUB.b();
        }
    return mask;
}

struct MaskComparison
{
    unsigned int inA = 0, inB = 0, onlyOne = 0;
};

MaskComparison compareMasks(const std::vector<bool>& a, const std::vector<bool>& b)
{
    MaskComparison c;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
        c.inA += a[i];
        c.inB += b[i];
        c.onlyOne += a[i] != b[i];
    }
    return c;
}

// Renders the bent ellipsoid with the deforming toon program on a group below the deformation
// (or, programAbove, on the root above it) and checks silhouette and bands against the baked
// reference.
void checkToon(bool programAbove)
{
    osg::ref_ptr<osg::Geode> content = makeEllipsoid(osg::Vec3(2.0f, 0.6f, 0.6f), 128, 48);
    osg::ref_ptr<DeformationGrid> grid = bentGrid();
    ASSERT_FALSE(grid->isLinear());

    osg::ref_ptr<osg::Group> deformedRoot = new osg::Group;
    osg::ref_ptr<osg::Group> userSubtree = new osg::Group;
    (programAbove ? deformedRoot : userSubtree)
        ->getOrCreateStateSet()
        ->setAttributeAndModes(toonProgram(true).get());
    userSubtree->addChild(content.get());
    grid->addChild(userSubtree.get());
    deformedRoot->addChild(grid.get());

    const unsigned int uploads = getDeformationStatistics().uploads;
    osg::ref_ptr<osg::Image> deformed = render(deformedRoot.get());
    EXPECT_GT(getDeformationStatistics().uploads, uploads) << "the GPU path was not taken";

    // Reference: the baked geometry with the plain toon program.
    osg::ref_ptr<osg::Group> bakedRoot = new osg::Group;
    bakedRoot->getOrCreateStateSet()->setAttributeAndModes(toonProgram(false).get());
    // (Baked from a copy of the grid without the user's StateSet, which the bake would keep.)
    osg::ref_ptr<DeformationGrid> bakeSource = new DeformationGrid(*grid);
    bakeSource->removeChildren(0, bakeSource->getNumChildren());
    bakeSource->addChild(content.get());
    osg::ref_ptr<osg::Node> baked = bakeDeformations(*bakeSource);
    ASSERT_TRUE(baked.valid());
    bakedRoot->addChild(baked.get());
    osg::ref_ptr<osg::Image> reference = render(bakedRoot.get());

    // The rest pose with the same program, to show the deformation changes the silhouette.
    osg::ref_ptr<osg::Group> restRoot = new osg::Group;
    restRoot->getOrCreateStateSet()->setAttributeAndModes(toonProgram(false).get());
    restRoot->addChild(content.get());
    osg::ref_ptr<osg::Image> rest = render(restRoot.get());
    ASSERT_TRUE(deformed && reference && rest);

    // Deformation: the silhouette is the baked one, up to rasterisation at the rim.
    const std::vector<bool> mDeformed = silhouette(*deformed), mReference = silhouette(*reference),
                            mRest = silhouette(*rest);
    const MaskComparison withBaked = compareMasks(mReference, mDeformed);
    const MaskComparison withRest = compareMasks(mReference, mRest);
    std::printf("[ toon ] object pixels %u (baked %u), silhouette mismatch %u; rest pose "
                "mismatch %u\n",
                withBaked.inB, withBaked.inA, withBaked.onlyOne, withRest.onlyOne);
    ASSERT_GT(withBaked.inA, 3000u) << "the object covers too little of the image";
    EXPECT_LT(withBaked.onlyOne, withBaked.inA / 200) << "silhouette differs from the baked one";
    EXPECT_GT(withRest.onlyOne, withBaked.inA / 5) << "the deformation hardly shows";

    // The user's shading: only the three band colours (no default program, no lighting), each
    // covering a good part of the object, and the same bands as the reference almost everywhere.
    std::set<unsigned int> colours;
    std::map<unsigned int, unsigned int> counts;
    for (int y = 0; y < deformed->t(); ++y)
        for (int x = 0; x < deformed->s(); ++x)
            if (mDeformed[std::size_t(y) * deformed->s() + x])
            {
                const osg::Vec4ub p = testsupport::pixelAt(*deformed, x, y);
                const unsigned int key = (p.r() << 16) | (p.g() << 8) | p.b();
                colours.insert(key);
                ++counts[key];
            }
    std::printf("[ toon ] distinct colours %zu:", colours.size());
    int printed = 0;
    for (const auto& kv : counts)
        if (printed++ < 6)
            std::printf(" #%06x x%u", kv.first, kv.second);
    std::printf("%s\n", counts.size() > 6 ? " ..." : "");
    EXPECT_EQ(colours.size(), 3u);
    if (colours.size() <= 3)
    {
        for (const auto& kv : counts)
            EXPECT_GT(kv.second, withBaked.inB / 20) << "band #" << std::hex << kv.first;
    }

    const testsupport::ImageDifference d = compareImages(*reference, *deformed, 2, false);
    std::printf("[ toon ] pixels differing from the baked render: %.4f\n", d.fractionOverThreshold);
    EXPECT_LT(d.fractionOverThreshold, 0.01);
    EXPECT_TRUE(testsupport::imagesMatch(*reference, *deformed, 2, 0.01, "toon"));
}

TEST(UserShaderGLTest, ToonProgramBelowADeformationDeformsAndKeepsItsShading)
{
    checkToon(false);
}

// A program set above the deformation is kept: the nodekit's default program is used only where
// the state reaching the deformation has no program.
TEST(UserShaderGLTest, ToonProgramAboveADeformationDeformsAndKeepsItsShading)
{
    checkToon(true);
}

} // namespace
