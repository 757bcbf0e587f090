// Application programs written for plain OpenSceneGraph below non-linear deformations (issue 10
// point 3): they are drawn deformed by a program the nodekit derives from them. References are
// independent of the GPU path: the CPU bake of the same scene (bakeDeformations()) drawn with the
// same program, or plain OpenSceneGraph against a deformation that is the identity up to 1e-4 of
// its extent. Thresholds: <= 1% silhouette mismatch, <= 2% mean colour difference.
#include "NodeTestUtil.h"

#include <osgTrilinear/Bake>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Headless>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/math/Deformations>

#include <support/ImageCompare.h>

#include <osg/MatrixTransform>
#include <osg/Program>
#include <osgParticle/ParticleSystem>
#include <osgParticle/ParticleSystemUpdater>
#include <osgText/Text>

#include <FigureScene.h>

#include <osgAnimation/MorphGeometry>
#include <osgAnimation/MorphTransformHardware>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

using namespace osgTrilinear;

namespace
{

const osg::Vec4 Background(0.2f, 0.2f, 0.4f, 1.0f);
const osg::Vec4ub BackgroundUB(51, 51, 102, 255);

// Three vertex shaders of the same shading, as plain OpenSceneGraph applications write them.
const char* const FtransformVertex = R"(#version 120
varying vec3 eyeNormal;
varying vec3 objectPosition;
void main()
{
    eyeNormal = normalize(gl_NormalMatrix * gl_Normal);
    objectPosition = gl_Vertex.xyz;
    gl_Position = ftransform();
}
)";

const char* const MvpVertex = R"(#version 120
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

// A displacement shader: the point it transforms is not gl_Vertex.
const char* const DisplacingVertex = R"(#version 120
uniform vec3 displacement;
varying vec3 eyeNormal;
varying vec3 objectPosition;
void main()
{
    eyeNormal = normalize(gl_NormalMatrix * gl_Normal);
    objectPosition = gl_Vertex.xyz;
    gl_Position = gl_ModelViewProjectionMatrix * (gl_Vertex + vec4(displacement, 0.0));
}
)";

// With osg::State's vertex attribute aliasing and model-view/projection uniforms.
const char* const OsgUniformsVertex = R"(#version 130
in vec4 osg_Vertex;
in vec3 osg_Normal;
uniform mat4 osg_ModelViewProjectionMatrix;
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
const char* const ShadingFragment = R"(#version 120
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

// Hardware skinning as osgAnimation's RigTransformHardware expects it (MAX_MATRIX is replaced).
const char* const SkinningVertex = R"(#version 120
uniform mat4 matrixPalette[MAX_MATRIX];
attribute vec4 boneWeight0;
void main()
{
    vec4 p = boneWeight0.y * (matrixPalette[int(boneWeight0.x)] * gl_Vertex) +
             boneWeight0.w * (matrixPalette[int(boneWeight0.z)] * gl_Vertex);
    gl_Position = gl_ModelViewProjectionMatrix * vec4(p.xyz, 1.0);
    gl_FrontColor = gl_Color;
}
)";

// Hardware morphing as osgAnimation's MorphTransformHardware expects it (relative targets, vertex
// and normal interleaved in a texture buffer; MAX_MORPHWEIGHT is replaced).
const char* const MorphingVertex = R"(#version 140
#extension GL_ARB_compatibility : enable
uniform int nbMorphVertex;
uniform samplerBuffer morphTargets;
uniform float morphWeights[MAX_MORPHWEIGHT];
void main()
{
    vec4 p = vec4(gl_Vertex.xyz, 1.0);
    int index = gl_VertexID * 2;
    for (int i = 0; i < morphWeights.length(); ++i)
    {
        p.xyz += texelFetch(morphTargets, index).xyz * morphWeights[i];
        index += 2 * nbMorphVertex;
    }
    gl_Position = gl_ModelViewProjectionMatrix * p;
    gl_FrontColor = gl_Color;
}
)";

// A pass-through geometry shader: the nodekit cannot adapt such a program.
const char* const PassThroughGeometry = R"(#version 150 compatibility
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 eyeNormal[];
in vec3 objectPosition[];
out vec3 eyeNormalG;
out vec3 objectPositionG;
void main()
{
    for (int i = 0; i < 3; ++i)
    {
        gl_Position = gl_in[i].gl_Position;
        eyeNormalG = eyeNormal[i];
        objectPositionG = objectPosition[i];
        EmitVertex();
    }
    EndPrimitive();
}
)";

const char* const GeometryFragment = R"(#version 150 compatibility
in vec3 eyeNormalG;
in vec3 objectPositionG;
void main()
{
    float d = max(dot(normalize(eyeNormalG), normalize(vec3(0.3, 0.5, 1.0))), 0.0);
    gl_FragColor = vec4(vec3(1.0, 0.55, 0.1) * (0.2 + 0.8 * d), 1.0);
}
)";

enum class Variant
{
    Ftransform,
    ModelViewProjection,
    OsgUniforms
};

const char* vertexSource(Variant v)
{
    return v == Variant::Ftransform            ? FtransformVertex
           : v == Variant::ModelViewProjection ? MvpVertex
                                               : OsgUniformsVertex;
}

osg::ref_ptr<osg::Program> userProgram(Variant v)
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
osg::ref_ptr<osg::Geode> makeContent()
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

const osgTrilinear::math::Box ContentBox(osgTrilinear::math::Vec3(-2.2, -0.8, -0.8),
                                         osgTrilinear::math::Vec3(2.2, 0.8, 0.8));

// The ellipsoid bent along x into an arc towards +y.
osg::ref_ptr<DeformationGrid> bentGrid()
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
osg::ref_ptr<DeformationGrid> nearIdentityGrid()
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

osg::ref_ptr<osg::Image> render(osg::Node* scene, const Render& how = Render())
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

bool isObject(const osg::Image& image, int x, int y)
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

Comparison compare(const osg::Image& reference, const osg::Image& actual)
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

void expectMatch(const osg::Image* reference, const osg::Image* actual, const std::string& what,
                 unsigned int minPixels = 2000)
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
osg::ref_ptr<osg::Node> baked(const DeformationGrid& grid, osg::Node* content)
{
    osg::ref_ptr<DeformationGrid> source = new DeformationGrid(grid);
    source->removeChildren(0, source->getNumChildren());
    source->addChild(content);
    return bakeDeformations(*source);
}

enum class Placement
{
    Above, ///< on the root, above the deformation
    Below  ///< on a group below the deformation
};

struct Case
{
    Variant variant;
    Placement placement;
};

std::string caseName(const Case& c)
{
    return std::string(c.variant == Variant::Ftransform            ? "Ftransform"
                       : c.variant == Variant::ModelViewProjection ? "ModelViewProjection"
                                                                   : "OsgUniforms") +
           (c.placement == Placement::Above ? "Above" : "Below");
}

// A scene: root -> [grid -> group -> content], with the program on root or group.
osg::ref_ptr<osg::Group> deformedScene(DeformationGrid* grid, osg::Program* program,
                                       Placement placement, bool stripes)
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<osg::Group> group = new osg::Group;
    osg::StateSet* ss = (placement == Placement::Above ? root : group)->getOrCreateStateSet();
    ss->setAttribute(program);
    root->getOrCreateStateSet()->addUniform(new osg::Uniform("stripes", stripes));
    group->addChild(makeContent().get());
    grid->addChild(group.get());
    root->addChild(grid);
    return root;
}

osg::ref_ptr<osg::Group> plainScene(osg::Node* content, osg::Program* program, bool stripes)
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->getOrCreateStateSet()->setAttribute(program);
    root->getOrCreateStateSet()->addUniform(new osg::Uniform("stripes", stripes));
    root->addChild(content);
    return root;
}

class AppProgramGLTest : public ::testing::TestWithParam<Case>
{
};

// Under a real bend: the derived program against the CPU bake drawn with the same program (the
// shading follows the normals, which both deform the same way; gl_Vertex differs in the bake).
TEST_P(AppProgramGLTest, BentMatchesTheCpuBake)
{
    const Case c = GetParam();
    const Render how{c.variant == Variant::OsgUniforms};
    osg::ref_ptr<osg::Program> program = userProgram(c.variant);
    osg::ref_ptr<DeformationGrid> grid = bentGrid();
    ASSERT_FALSE(grid->isLinear());
    osg::ref_ptr<osg::Group> scene = deformedScene(grid.get(), program.get(), c.placement, false);

    const unsigned int uploads = getDeformationStatistics().uploads;
    osg::ref_ptr<osg::Image> deformed = render(scene.get(), how);
    EXPECT_GT(getDeformationStatistics().uploads, uploads) << "the GPU path was not taken";

    osg::ref_ptr<osg::Node> bake = baked(*grid, makeContent().get());
    ASSERT_TRUE(bake.valid());
    osg::ref_ptr<osg::Image> reference = render(plainScene(bake.get(), program.get(), false), how);
    expectMatch(reference.get(), deformed.get(), caseName(c) + "_bent");

    // The bend shows: the rest pose is far from the reference.
    osg::ref_ptr<osg::Image> rest =
        render(plainScene(makeContent().get(), program.get(), false), how);
    ASSERT_TRUE(rest.valid());
    EXPECT_GT(compare(*reference, *rest).silhouetteMismatch, 0.2) << "the bend hardly shows";
}

// Near the identity: the derived program draws as plain OpenSceneGraph does, shading from
// gl_Vertex (object coordinates, left alone) included.
TEST_P(AppProgramGLTest, NearIdentityMatchesPlainOpenSceneGraph)
{
    const Case c = GetParam();
    const Render how{c.variant == Variant::OsgUniforms};
    osg::ref_ptr<osg::Program> program = userProgram(c.variant);
    osg::ref_ptr<DeformationGrid> grid = nearIdentityGrid();
    ASSERT_FALSE(grid->isLinear());
    osg::ref_ptr<osg::Image> deformed =
        render(deformedScene(grid.get(), program.get(), c.placement, true).get(), how);
    osg::ref_ptr<osg::Image> plain =
        render(plainScene(makeContent().get(), program.get(), true).get(), how);
    expectMatch(plain.get(), deformed.get(), caseName(c) + "_identity");
}

// The deformation applies where the shader puts the vertex: gl_Vertex displaced by a uniform,
// against the bake of the displaced content drawn without displacement.
TEST(AppProgramDisplacementGLTest, DisplacedVerticesAreDeformedWhereTheShaderPutsThem)
{
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->setName("user_displacement");
    program->addShader(new osg::Shader(osg::Shader::VERTEX, DisplacingVertex));
    program->addShader(new osg::Shader(osg::Shader::FRAGMENT, ShadingFragment));
    const osg::Vec3 displacement(0.9f, 0.3f, 0.0f);

    osg::ref_ptr<DeformationGrid> grid = bentGrid();
    osg::ref_ptr<osg::Group> scene =
        deformedScene(grid.get(), program.get(), Placement::Below, false);
    scene->getOrCreateStateSet()->addUniform(new osg::Uniform("displacement", displacement));
    osg::ref_ptr<osg::Image> deformed = render(scene.get());

    osg::ref_ptr<osg::MatrixTransform> displaced =
        new osg::MatrixTransform(osg::Matrix::translate(displacement));
    displaced->addChild(makeContent().get());
    osg::ref_ptr<osg::Group> reference =
        plainScene(baked(*grid, displaced.get()).get(), program.get(), false);
    reference->getOrCreateStateSet()->addUniform(new osg::Uniform("displacement", osg::Vec3()));
    expectMatch(render(reference.get()).get(), deformed.get(), "displacement");
}

// Changes to the application's StateSet below the deformation (a uniform replaced, the program
// replaced) reach the draw, in every threading model, with the application's StateSets untouched.
TEST(AppProgramThreadingGLTest, ChangesBelowTheDeformationAreDrawnInEveryThreadingModel)
{
    using TM = osgViewer::ViewerBase::ThreadingModel;
    osg::ref_ptr<osg::Image> plainStripes =
        render(plainScene(makeContent().get(), userProgram(Variant::Ftransform).get(), true).get());
    for (TM model :
         {osgViewer::ViewerBase::SingleThreaded, osgViewer::ViewerBase::CullDrawThreadPerContext,
          osgViewer::ViewerBase::DrawThreadPerContext,
          osgViewer::ViewerBase::CullThreadPerCameraDrawThreadPerContext})
    {
        osg::ref_ptr<osg::Program> first = userProgram(Variant::ModelViewProjection);
        osg::ref_ptr<DeformationGrid> grid = nearIdentityGrid();
        osg::ref_ptr<osg::Group> scene =
            deformedScene(grid.get(), first.get(), Placement::Below, false);
        osg::StateSet* user = grid->getChild(0)->getStateSet();
        ASSERT_NE(user, nullptr);

        RenderOptions o;
        o.width = 200;
        o.height = 150;
        o.clearColor = Background;
        o.computeNearFar = false;
        o.zNear = 0.5;
        o.zFar = 50.0;
        o.threadingModel = model;
        o.viewMatrix = osg::Matrixd::lookAt(osg::Vec3d(0, 0.5, 9.0), osg::Vec3d(0, 0.5, 0),
                                            osg::Vec3d(0, 1, 0));
        osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
        ASSERT_TRUE(viewer->valid());
        viewer->setSceneData(scene.get());
        osg::ref_ptr<osg::Program> second = userProgram(Variant::Ftransform);
        const std::vector<FrameCapture> frames =
            viewer->renderFrames(8,
                                 [&](unsigned int i, HeadlessViewer&)
                                 {
                                     // Between frames, as an application's update would.
                                     if (i == 3)
                                         user->addUniform(new osg::Uniform("stripes", true));
                                     if (i == 5)
                                         user->setAttribute(second.get());
                                 });
        ASSERT_EQ(frames.size(), 8u);
        EXPECT_EQ(user->getAttribute(osg::StateAttribute::PROGRAM), second.get())
            << "the application's StateSet was changed";
        const std::string name = "threading" + std::to_string(int(model));
        expectMatch(plainStripes.get(), frames[4].color.get(), name + "_uniform");
        expectMatch(plainStripes.get(), frames[7].color.get(), name + "_program");
        const Comparison before = compare(*plainStripes, *frames[1].color);
        EXPECT_GT(before.meanColorDifference, 0.02) << "the stripes were there before the change";
    }
}

// Below nested deformations (two stages: the outer bend, an inner non-linear cuboid): the
// derived program against the bake of the whole nest.
TEST(AppProgramNestedGLTest, NestedDeformationsMatchTheCpuBake)
{
    osg::ref_ptr<osg::Program> program = userProgram(Variant::Ftransform);
    osg::ref_ptr<DeformationGrid> outer = bentGrid();
    osg::ref_ptr<TrilinearTransform> inner = new TrilinearTransform;
    const osg::BoundingBoxd box(-2.2, -0.8, -0.8, 2.2, 0.8, 0.8);
    inner->setDomain(box);
    for (unsigned int i = 0; i < 8; ++i)
        inner->setCorner(i, box.corner(i) + (i == 7 ? osg::Vec3d(0.3, 0.4, 0.2) : osg::Vec3d()));
    ASSERT_FALSE(inner->isLinear());
    osg::ref_ptr<osg::Group> group = new osg::Group;
    group->getOrCreateStateSet()->setAttribute(program.get());
    group->addChild(makeContent().get());
    inner->addChild(group.get());
    outer->addChild(inner.get());
    osg::ref_ptr<osg::Group> scene = new osg::Group;
    scene->getOrCreateStateSet()->addUniform(new osg::Uniform("stripes", false));
    scene->addChild(outer.get());
    osg::ref_ptr<osg::Image> deformed = render(scene.get());

    osg::ref_ptr<TrilinearTransform> innerSource = new TrilinearTransform(*inner);
    innerSource->removeChildren(0, innerSource->getNumChildren());
    innerSource->addChild(makeContent().get());
    expectMatch(
        render(plainScene(baked(*outer, innerSource.get()).get(), program.get(), false).get())
            .get(),
        deformed.get(), "nested");
}

INSTANTIATE_TEST_SUITE_P(Programs, AppProgramGLTest,
                         ::testing::Values(Case{Variant::Ftransform, Placement::Above},
                                           Case{Variant::Ftransform, Placement::Below},
                                           Case{Variant::ModelViewProjection, Placement::Above},
                                           Case{Variant::ModelViewProjection, Placement::Below},
                                           Case{Variant::OsgUniforms, Placement::Above},
                                           Case{Variant::OsgUniforms, Placement::Below}),
                         [](const ::testing::TestParamInfo<Case>& info)
                         { return caseName(info.param); });

// One program for deformed and undeformed parts: root(program) -> [grid -> content, offset
// transform -> content]. Both a plain program (derived below the deformation) and one calling
// osgTrilinear_deformVertex() (the plain transform where no deformation is active).
void checkShared(osg::Program* program, const std::string& what)
{
    osg::ref_ptr<DeformationGrid> grid = bentGrid();
    osg::ref_ptr<osg::MatrixTransform> offset =
        new osg::MatrixTransform(osg::Matrix::translate(0.0, -2.2, 0.0));
    offset->addChild(makeContent().get());
    grid->addChild(makeContent().get());
    osg::ref_ptr<osg::Group> scene = plainScene(grid.get(), program, false);
    scene->addChild(offset.get());
    osg::ref_ptr<osg::Image> deformed = render(scene.get());

    osg::ref_ptr<osg::Group> reference = plainScene(baked(*grid, makeContent().get()).get(),
                                                    userProgram(Variant::Ftransform).get(), false);
    reference->addChild(offset.get());
    expectMatch(render(reference.get()).get(), deformed.get(), what, 4000);
}

const char* const AwareVertex = R"(#version 130
vec4 osgTrilinear_deformVertex(vec4 vertex, out mat3 jacobian);
vec3 osgTrilinear_deformNormal(vec3 normal, mat3 jacobian);
varying vec3 eyeNormal;
varying vec3 objectPosition;
void main()
{
    mat3 jacobian;
    vec4 ec = osgTrilinear_deformVertex(gl_Vertex, jacobian);
    eyeNormal = osgTrilinear_deformNormal(gl_Normal, jacobian);
    objectPosition = gl_Vertex.xyz;
    gl_Position = gl_ProjectionMatrix * ec;
}
)";

TEST(AppProgramSharedGLTest, PlainProgramDrawsDeformedAndUndeformedParts)
{
    checkShared(userProgram(Variant::Ftransform).get(), "shared_plain");
}

TEST(AppProgramSharedGLTest, DeformingProgramDrawsUndeformedPartsToo)
{
    osg::ref_ptr<osg::Program> p = new osg::Program;
    p->setName("user_aware");
    p->addShader(new osg::Shader(osg::Shader::VERTEX, AwareVertex));
    p->addShader(new osg::Shader(osg::Shader::FRAGMENT, ShadingFragment));
    addDeformationShaders(p.get(), DeformationNode::PRECISE);
    checkShared(p.get(), "shared_aware");
}

// A program with a geometry shader cannot be adapted: the subgraph is deformed on the CPU (drawn,
// and like the bake), with one warning naming the program.
TEST(AppProgramFallbackGLTest, GeometryShaderProgramIsDeformedOnTheCpuAndWarnsOnce)
{
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->setName("user_with_geometry_stage");
    program->addShader(new osg::Shader(osg::Shader::VERTEX, FtransformVertex));
    program->addShader(new osg::Shader(osg::Shader::GEOMETRY, PassThroughGeometry));
    program->addShader(new osg::Shader(osg::Shader::FRAGMENT, GeometryFragment));
    std::string reason;
    EXPECT_EQ(getDeformingProgram(program.get(), DeformationNode::PRECISE, &reason), nullptr);
    EXPECT_NE(reason.find("geometry"), std::string::npos) << reason;

    for (Placement placement : {Placement::Above, Placement::Below})
    {
        osg::ref_ptr<DeformationGrid> grid = bentGrid();
        osg::ref_ptr<osg::Group> scene = deformedScene(grid.get(), program.get(), placement, false);
        nodetest::ScopedNotifyCapture notes;
        osg::ref_ptr<osg::Image> deformed = render(scene.get());
        osg::ref_ptr<osg::Image> deformedAgain = render(scene.get());
        osg::ref_ptr<osg::Image> reference =
            render(plainScene(baked(*grid, makeContent().get()).get(), program.get(), false));
        unsigned int warnings = 0;
        for (const std::string& m : notes->messages)
            warnings += m.find("user_with_geometry_stage") != std::string::npos;
        if (placement == Placement::Above)
            EXPECT_EQ(warnings, 1u) << "one warning naming the program";
        else
            EXPECT_LE(warnings, 1u) << "at most one warning (the first case warned already)";
        expectMatch(reference.get(), deformed.get(),
                    placement == Placement::Above ? "fallback_above" : "fallback_below");
        expectMatch(reference.get(), deformedAgain.get(),
                    placement == Placement::Above ? "fallback_above_again"
                                                  : "fallback_below_again");
    }
}

// Where a program cannot be adapted the reasons are given; where it can, the derived program
// keeps the other stages and is cached.
TEST(AppProgramGLTest, DerivedProgramsAreCachedAndKeepTheOtherStages)
{
    osg::ref_ptr<osg::Program> program = userProgram(Variant::Ftransform);
    osg::Program* a = getDeformingProgram(program.get(), DeformationNode::PRECISE);
    osg::Program* b = getDeformingProgram(program.get(), DeformationNode::PRECISE);
    osg::Program* h = getDeformingProgram(program.get(), DeformationNode::HARDWARE);
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, h);
    EXPECT_NE(a, program.get());
    bool fragmentKept = false;
    for (unsigned int i = 0; i < a->getNumShaders(); ++i)
        fragmentKept = fragmentKept || a->getShader(i) == program->getShader(1);
    EXPECT_TRUE(fragmentKept);

    // A changed shader gives a new derived program.
    program->getShader(0)->setShaderSource(MvpVertex);
    EXPECT_NE(getDeformingProgram(program.get(), DeformationNode::PRECISE), a);

    // Unknown inputs: the vertex is placed by a matrix of the application's own.
    osg::ref_ptr<osg::Program> custom = new osg::Program;
    custom->addShader(new osg::Shader(osg::Shader::VERTEX, "uniform mat4 myMatrix;\n"
                                                           "void main() { gl_Position = myMatrix "
                                                           "* gl_Vertex; }\n"));
    std::string reason;
    EXPECT_EQ(getDeformingProgram(custom.get(), DeformationNode::PRECISE, &reason), nullptr);
    EXPECT_FALSE(reason.empty());

    nodetest::ScopedNotifyCapture notes;
    EXPECT_EQ(getDeformingProgram(nullptr, DeformationNode::PRECISE), nullptr);
    EXPECT_TRUE(notes->mentions("no program"));
}

// osgText::Text brings its own program (on the drawable's StateSet): below a deformation it is
// drawn with the program derived from it.
osg::ref_ptr<osg::Geode> makeLabel()
{
    osg::ref_ptr<osgText::Text> text = new osgText::Text;
    text->setCharacterSize(0.6f);
    text->setPosition(osg::Vec3(-2.0f, 0.2f, 0.0f));
    text->setColor(osg::Vec4(1.0f, 0.9f, 0.2f, 1.0f));
    text->setText("DEFORM ME");
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(text.get());
    return geode;
}

TEST(AppProgramTextGLTest, TextBelowADeformationIsDrawn)
{
    osg::ref_ptr<osg::Image> plain = render(makeLabel().get());

    // Near the identity: as plain OpenSceneGraph draws it.
    osg::ref_ptr<DeformationGrid> identity = nearIdentityGrid();
    identity->addChild(makeLabel().get());
    expectMatch(plain.get(), render(identity.get()).get(), "text_identity", 500);

    // Bent: drawn, about as many pixels, elsewhere than the rest pose.
    osg::ref_ptr<DeformationGrid> bent = bentGrid();
    bent->addChild(makeLabel().get());
    osg::ref_ptr<osg::Image> deformed = render(bent.get());
    ASSERT_TRUE(plain && deformed);
    const Comparison c = compare(*plain, *deformed);
    std::printf("[ programs ] text bent: %u pixels (rest %u), silhouette change %.3f\n",
                c.actualPixels, c.referencePixels, c.silhouetteMismatch);
    EXPECT_GT(c.actualPixels, c.referencePixels / 2) << "the bent text is not drawn";
    EXPECT_LT(c.actualPixels, c.referencePixels * 2);
    EXPECT_GT(c.silhouetteMismatch, 0.3) << "the text does not bend";
}

// osgAnimation's hardware skinning (RigTransformHardware sets its program on the RigGeometry's
// StateSet in the update traversal) below a bend, in a pose far from the bind pose: drawn like the
// software skinning below the same bend (the skinned point is not gl_Vertex: the derived program
// deforms the point the skinning computes).
TEST(AppProgramRigGLTest, HardwareSkinningBelowADeformationMatchesSoftwareSkinning)
{
    namespace m = osgTrilinear::math;
    const m::Box box(m::Vec3(-2.0, -2.5, -0.5), m::Vec3(2.0, 2.5, 4.5));
    m::Grid g;
    ASSERT_TRUE(m::Grid::sample(m::IVec3(2, 2, 12), box, m::bend(box, m::Axis::Z, 1.2), g).ok());
    Render how;
    how.view = osg::Matrixd::lookAt(osg::Vec3d(9.0, -9.0, 3.0), osg::Vec3d(0.0, 0.0, 2.0),
                                    osg::Vec3d(0.0, 0.0, 1.0));
    how.frames = 4;
    osg::ref_ptr<osg::Image> images[2];
    for (int hardware = 0; hardware < 2; ++hardware)
    {
        figure::Options o;
        o.hardware = hardware != 0;
        figure::Figure f = figure::makeFigure(o);
        f.pose(2.0);
        if (o.hardware)
        {
            // osgAnimation's convention (its skinning.vert is a data file Debian does not ship):
            // two bones per vertex in boneWeight0 (palette index, weight, index, weight).
            auto* hw = dynamic_cast<osgAnimation::RigTransformHardware*>(
                f.rig->getRigTransformImplementation());
            ASSERT_NE(hw, nullptr);
            hw->setShader(new osg::Shader(osg::Shader::VERTEX, SkinningVertex));
        }
        osg::ref_ptr<DeformationGrid> grid = new DeformationGrid;
        grid->setGrid(g);
        // Turned so that the bones sway along x, across the bend (the bend's Jacobian changes
        // along x, not along y).
        osg::ref_ptr<osg::MatrixTransform> turn =
            new osg::MatrixTransform(osg::Matrix::rotate(osg::PI_2, osg::Z_AXIS));
        turn->addChild(f.skeleton.get());
        grid->addChild(turn.get());

        grid->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
        images[hardware] = render(grid.get(), how);
    }
    expectMatch(images[0].get(), images[1].get(), "rig_hardware_vs_software", 1500);
}

// osgAnimation's hardware morphing below a bend, against the software morphing below the same
// bend. Its texture buffer sits on texture unit 7 by default, the unit of the nodekit's grid: that
// subgraph is deformed on the CPU (warned; the bake moves the vertices, the shader adds the morph
// offsets undeformed); on another unit the derived program deforms it exactly.
void checkMorph(unsigned int unit)
{
    namespace m = osgTrilinear::math;
    osg::ref_ptr<osg::Image> images[2];
    nodetest::ScopedNotifyCapture notes;
    for (int hardware = 0; hardware < 2; ++hardware)
    {
        osg::ref_ptr<osg::Geometry> base = makeContent()->getDrawable(0)->asGeometry();
        osg::ref_ptr<osg::Vec4Array> colors = new osg::Vec4Array(1);
        (*colors)[0] = osg::Vec4(0.9f, 0.6f, 0.3f, 1.0f);
        base->setColorArray(colors.get(), osg::Array::BIND_OVERALL);
        // The target: the ellipsoid thickened towards +y on its right half.
        osg::ref_ptr<osg::Geometry> target =
            new osg::Geometry(*base, osg::CopyOp::DEEP_COPY_ARRAYS);
        osg::Vec3Array* v = static_cast<osg::Vec3Array*>(target->getVertexArray());
        for (osg::Vec3& p : *v)
            if (p.x() > 0.0f && p.y() > 0.0f)
                p.y() += 0.5f * p.x() * p.y();
        osg::ref_ptr<osgAnimation::MorphGeometry> morph = new osgAnimation::MorphGeometry(*base);
        morph->addMorphTarget(target.get(), 1.0f);
        // (MorphTransformHardware reads the sources without checking them.)
        morph->setVertexSource(static_cast<osg::Vec3Array*>(
            base->getVertexArray()->clone(osg::CopyOp::DEEP_COPY_ARRAYS)));
        morph->setNormalSource(static_cast<osg::Vec3Array*>(
            base->getNormalArray()->clone(osg::CopyOp::DEEP_COPY_ARRAYS)));
        morph->setUpdateCallback(new osgAnimation::UpdateMorphGeometry);
        morph->setDataVariance(osg::Object::DYNAMIC);
        morph->setUseDisplayList(false);
        if (hardware)
        {
            osg::ref_ptr<osgAnimation::MorphTransformHardware> hw =
                new osgAnimation::MorphTransformHardware;
            hw->setShader(new osg::Shader(osg::Shader::VERTEX, MorphingVertex));
            hw->setReservedTextureUnit(unit);
            morph->setMorphTransformImplementation(hw.get());
        }
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(morph.get());
        osg::ref_ptr<DeformationGrid> grid = bentGrid();
        grid->addChild(geode.get());
        grid->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
        Render how;
        how.frames = 4;
        images[hardware] = render(grid.get(), how);
    }
    if (unit != getGridTextureUnit())
        expectMatch(images[0].get(), images[1].get(), "morph_unit" + std::to_string(unit));
    else
    {
        // Baked on the CPU, the offsets of the texture buffer are added undeformed: drawn, close.
        ASSERT_TRUE(images[0] && images[1]);
        const Comparison c = compare(*images[0], *images[1]);
        std::printf("[ programs ] morph on the grid's unit (CPU): silhouette %.4f colour %.4f\n",
                    c.silhouetteMismatch, c.meanColorDifference);
        EXPECT_GT(c.actualPixels, c.referencePixels * 9 / 10);
        EXPECT_LE(c.silhouetteMismatch, 0.1);
    }
    bool warned = false;
    for (const std::string& msg : notes->messages)
        warned = warned || msg.find("texture unit 7") != std::string::npos;
    EXPECT_EQ(warned, unit == getGridTextureUnit());
}

TEST(AppProgramMorphGLTest, HardwareMorphingOnTheGridUnitIsDeformedOnTheCpu)
{
    checkMorph(getGridTextureUnit());
}

TEST(AppProgramMorphGLTest, HardwareMorphingOnAnotherUnitUsesTheDerivedProgram)
{
    checkMorph(getGridTextureUnit() - 1);
}

// osgParticle below a deformation: the particles are drawn, at their deformed positions (the
// billboards of the fixed-function path face the inner model-view matrix; the point sprites of
// the shader path come with osgParticle's own program, derived).
osg::ref_ptr<osg::Group> makeParticles(bool shaders)
{
    osg::ref_ptr<osgParticle::ParticleSystem> ps = new osgParticle::ParticleSystem;
    if (shaders)
        ps->setDefaultAttributesUsingShaders("", false);
    else
        ps->setDefaultAttributes("", false, false);
    for (int i = 0; i < 9; ++i)
    {
        osgParticle::Particle* p = ps->createParticle(nullptr);
        p->setLifeTime(1000.0);
        p->setSizeRange(osgParticle::rangef(0.35f, 0.35f));
        p->setAlphaRange(osgParticle::rangef(1.0f, 1.0f));
        p->setColorRange(osgParticle::rangev4(osg::Vec4(1.0f, 0.8f, 0.3f, 1.0f),
                                              osg::Vec4(1.0f, 0.8f, 0.3f, 1.0f)));
        p->setPosition(osg::Vec3(-2.0f + 0.5f * i, 0.3f * std::sin(float(i)), 0.0f));
        p->setVelocity(osg::Vec3());
    }
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(ps.get());
    osg::ref_ptr<osgParticle::ParticleSystemUpdater> updater =
        new osgParticle::ParticleSystemUpdater;
    updater->addParticleSystem(ps.get());
    osg::ref_ptr<osg::Group> group = new osg::Group;
    group->addChild(geode.get());
    group->addChild(updater.get());
    return group;
}

TEST(AppProgramParticleGLTest, ParticlesBelowADeformationAreDrawn)
{
    for (bool shaders : {false, true})
    {
        const std::string name = shaders ? "particles_shaders" : "particles_fixed";
        osg::ref_ptr<osg::Image> plain = render(makeParticles(shaders).get());
        osg::ref_ptr<DeformationGrid> identity = nearIdentityGrid();
        identity->addChild(makeParticles(shaders).get());
        // (The shader path draws each particle as OpenSceneGraph does here: a one-pixel point.)
        expectMatch(plain.get(), render(identity.get()).get(), name + "_identity",
                    shaders ? 8 : 300);

        osg::ref_ptr<DeformationGrid> bent = bentGrid();
        bent->addChild(makeParticles(shaders).get());
        osg::ref_ptr<osg::Image> deformed = render(bent.get());
        ASSERT_TRUE(plain && deformed);
        const Comparison c = compare(*plain, *deformed);
        std::printf("[ programs ] %s bent: %u pixels (rest %u), silhouette change %.3f\n",
                    name.c_str(), c.actualPixels, c.referencePixels, c.silhouetteMismatch);
        EXPECT_GT(c.actualPixels, c.referencePixels / 2) << name << ": not drawn";
        EXPECT_GT(c.silhouetteMismatch, 0.3) << name << ": not deformed";
    }
}

} // namespace
