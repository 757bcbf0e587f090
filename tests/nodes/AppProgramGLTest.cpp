// SPDX-License-Identifier: MIT
// Application programs written for plain OpenSceneGraph below non-linear deformations (issue 10
// point 3): they are drawn deformed by a program the nodekit derives from them. References are
// independent of the GPU path: the CPU bake of the same scene (bakeDeformations()) drawn with the
// same program, or plain OpenSceneGraph against a deformation that is the identity up to 1e-4 of
// its extent. Thresholds: <= 1% silhouette mismatch, <= 2% mean colour difference.
#include "AppProgramTestUtil.h"

#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/TrilinearTransform>

#include <osg/MatrixTransform>
#include <osg/ShapeDrawable>
#include <osg/Texture2D>
#include <osgUtil/CullVisitor>

#include <string>
#include <vector>

using namespace osgTrilinear;
using namespace appprogram;

namespace
{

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

namespace
{

// Pushes a StateSet of its own around the traversal of its node, as nodekits' cull callbacks
// and effects do (the StateSet is in no node of the graph).
class PushStateSet : public osg::NodeCallback
{
public:
    explicit PushStateSet(osg::StateSet* stateSet) : _stateSet(stateSet) {}
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        osgUtil::CullVisitor* cv = nv->asCullVisitor();
        if (cv)
            cv->pushStateSet(_stateSet.get());
        traverse(node, nv);
        if (cv)
            cv->popStateSet();
    }

private:
    osg::ref_ptr<osg::StateSet> _stateSet;
};

} // namespace

// A program that reaches the cull only through a cull callback below the deformation: drawn
// with the program derived from it, as when it is on a StateSet of the graph.
TEST(AppProgramCullCallbackGLTest, ProgramPushedByACullCallbackIsDerived)
{
    osg::ref_ptr<osg::Program> program = userProgram(Variant::Ftransform);
    osg::ref_ptr<DeformationGrid> grid = bentGrid();
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->getOrCreateStateSet()->addUniform(new osg::Uniform("stripes", false));
    osg::ref_ptr<osg::Group> group = new osg::Group;
    osg::ref_ptr<osg::StateSet> pushed = new osg::StateSet;
    pushed->setAttribute(program.get());
    group->setCullCallback(new PushStateSet(pushed.get()));
    group->addChild(makeContent().get());
    grid->addChild(group.get());
    root->addChild(grid.get());
    osg::ref_ptr<osg::Image> deformed = render(root.get());

    osg::ref_ptr<osg::Node> bake = baked(*grid, makeContent().get());
    ASSERT_TRUE(bake.valid());
    expectMatch(render(plainScene(bake.get(), program.get(), false)).get(), deformed.get(),
                "cull_callback_bent");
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

// OVERRIDE and PROTECTED as OpenSceneGraph applies them: a program set with OVERRIDE above the
// deformation wins over one set below; a PROTECTED one below wins over the override.
TEST(AppProgramOverrideGLTest, OverrideAndProtectedProgramsAreRespected)
{
    for (bool protectedBelow : {false, true})
    {
        auto scene = [&](bool deformed)
        {
            osg::ref_ptr<osg::Group> root = new osg::Group;
            root->getOrCreateStateSet()->setAttribute(userProgram(Variant::Ftransform).get(),
                                                      osg::StateAttribute::OVERRIDE);
            root->getOrCreateStateSet()->addUniform(new osg::Uniform("stripes", true));
            osg::ref_ptr<osg::Group> group = new osg::Group;
            osg::ref_ptr<osg::Program> below = new osg::Program;
            below->addShader(new osg::Shader(osg::Shader::VERTEX, MvpVertex));
            below->addShader(new osg::Shader(osg::Shader::FRAGMENT,
                                             "void main() { gl_FragColor = vec4(0.1, 0.9, 0.9, "
                                             "1.0); }\n"));
            group->getOrCreateStateSet()->setAttribute(
                below.get(), protectedBelow ? osg::StateAttribute::PROTECTED : 0u);
            group->addChild(makeContent().get());
            if (deformed)
            {
                osg::ref_ptr<DeformationGrid> grid = nearIdentityGrid();
                grid->addChild(group.get());
                root->addChild(grid.get());
            }
            else
                root->addChild(group.get());
            return root;
        };
        expectMatch(render(scene(false).get()).get(), render(scene(true).get()).get(),
                    protectedBelow ? "protected_below" : "override_above");
    }
}

// A texture program on an osg::ShapeDrawable (texture coordinates from gl_MultiTexCoord0, the
// texture on unit 0): near the identity as plain OpenSceneGraph draws it, bent as the bake.
const char* const TextureVertex = R"(#version 120
varying vec2 uv;
varying vec3 eyeNormal;
void main()
{
    uv = (gl_TextureMatrix[0] * gl_MultiTexCoord0).xy;
    eyeNormal = normalize(gl_NormalMatrix * gl_Normal);
    gl_Position = ftransform();
}
)";

const char* const TextureFragment = R"(#version 120
uniform sampler2D image;
varying vec2 uv;
varying vec3 eyeNormal;
void main()
{
    float d = max(dot(normalize(eyeNormal), vec3(0.0, 0.0, 1.0)), 0.0);
    gl_FragColor = vec4(texture2D(image, uv).rgb * (0.3 + 0.7 * d), 1.0);
}
)";

osg::ref_ptr<osg::Geode> makeTexturedBox()
{
    osg::ref_ptr<osg::Image> checker = new osg::Image;
    checker->allocateImage(8, 8, 1, GL_RGBA, GL_UNSIGNED_BYTE);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
        {
            unsigned char* p = checker->data(x, y);
            const bool on = (x + y) % 2 == 0;
            p[0] = on ? 240 : 40, p[1] = on ? 200 : 90, p[2] = on ? 60 : 200, p[3] = 255;
        }
    osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D(checker.get());
    texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::NEAREST);
    texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::NEAREST);
    osg::ref_ptr<osg::ShapeDrawable> box =
        new osg::ShapeDrawable(new osg::Box(osg::Vec3(), 3.6f, 1.2f, 1.2f));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(box.get());
    osg::StateSet* ss = geode->getOrCreateStateSet();
    ss->setTextureAttributeAndModes(0, texture.get());
    ss->addUniform(new osg::Uniform("image", 0));
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->setName("user_texture");
    program->addShader(new osg::Shader(osg::Shader::VERTEX, TextureVertex));
    program->addShader(new osg::Shader(osg::Shader::FRAGMENT, TextureFragment));
    ss->setAttribute(program.get());
    return geode;
}

TEST(AppProgramTextureGLTest, TextureProgramOnAShapeDrawable)
{
    Render how;
    how.view =
        osg::Matrixd::lookAt(osg::Vec3d(2.0, 3.0, 8.0), osg::Vec3d(0, 0.5, 0), osg::Vec3d(0, 1, 0));
    osg::ref_ptr<osg::Image> plain = render(makeTexturedBox().get(), how);
    osg::ref_ptr<DeformationGrid> identity = nearIdentityGrid();
    identity->addChild(makeTexturedBox().get());
    expectMatch(plain.get(), render(identity.get(), how).get(), "texture_identity");

    osg::ref_ptr<DeformationGrid> bent = bentGrid();
    bent->addChild(makeTexturedBox().get());
    osg::ref_ptr<osg::Image> deformed = render(bent.get(), how);
    osg::ref_ptr<osg::Node> bake = baked(*bent, makeTexturedBox().get());
    ASSERT_TRUE(bake.valid());
    expectMatch(render(bake.get(), how).get(), deformed.get(), "texture_bent");
    EXPECT_GT(compare(*plain, *deformed).silhouetteMismatch, 0.2) << "the bend hardly shows";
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

// A program whose derived program does not compile (here: neither does the original, a call to
// a function it never defines; plain OSG draws it with the fixed pipeline) is deformed on the CPU
// from the frame after the failure: drawn like the bake with the same program, never at the
// inner model-view matrix.
TEST(AppProgramFallbackGLTest, DerivedProgramThatFailsToCompileIsDeformedOnTheCpu)
{
    const char* const BrokenVertex = R"(#version 120
void main()
{
    gl_FrontColor = gl_Color;
    gl_Position = ftransform() + undefinedOffset();
}
)";
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->setName("user_that_does_not_compile");
    program->addShader(new osg::Shader(osg::Shader::VERTEX, BrokenVertex));
    std::string reason;
    ASSERT_NE(getDeformingProgram(program.get(), DeformationNode::PRECISE, &reason), nullptr)
        << "the rewrite adapts it; only the GL compiler rejects it";

    osg::ref_ptr<DeformationGrid> grid = bentGrid();
    osg::ref_ptr<osg::Group> scene =
        deformedScene(grid.get(), program.get(), Placement::Below, false);
    nodetest::ScopedNotifyCapture notes;
    osg::ref_ptr<osg::Image> deformed = render(scene.get());
    osg::ref_ptr<osg::Image> reference =
        render(plainScene(baked(*grid, makeContent().get()).get(), program.get(), false));
    expectMatch(reference.get(), deformed.get(), "fallback_failed_compile");
    EXPECT_EQ(getDeformingProgram(program.get(), DeformationNode::PRECISE, &reason), nullptr);
    EXPECT_NE(reason.find("compile"), std::string::npos) << reason;
    unsigned int warnings = 0;
    for (const std::string& m : notes->messages)
        warnings += m.find("user_that_does_not_compile") != std::string::npos &&
                    m.find("osgTrilinear") != std::string::npos;
    EXPECT_GE(warnings, 1u) << "a warning naming the program";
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

} // namespace

// Issue 22, point 8: a program that reads OSG's matrix uniforms in a context whose osg::State
// does not set them (setUseModelViewAndProjectionUniforms(true)) draws nothing without a
// deformation, while below one the derived program provides them: the application's mistake is
// warned about once, naming the uniform. A program reading only the gl_ built-ins is not.
TEST(AppProgramUniformsGLTest, OsgMatrixUniformsTheStateDoesNotSetAreWarnedOnce)
{
    const char* const osgUniformsVertex = R"(#version 120
uniform mat4 osg_ModelViewProjectionMatrix;
void main()
{
    gl_Position = osg_ModelViewProjectionMatrix * gl_Vertex;
    gl_FrontColor = gl_Color;
}
)";
    const char* const builtInVertex = R"(#version 120
void main()
{
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
    gl_FrontColor = gl_Color;
}
)";
    for (const bool osgUniforms : {true, false})
    {
        osg::ref_ptr<osg::Program> program = new osg::Program;
        program->setName(osgUniforms ? "user_reads_osg_uniforms" : "user_reads_gl_builtins");
        program->addShader(
            new osg::Shader(osg::Shader::VERTEX, osgUniforms ? osgUniformsVertex : builtInVertex));
        nodetest::ScopedNotifyCapture notes;
        for (Placement placement : {Placement::Above, Placement::Below})
        {
            osg::ref_ptr<DeformationGrid> grid = bentGrid();
            osg::ref_ptr<osg::Group> scene =
                deformedScene(grid.get(), program.get(), placement, false);
            ASSERT_TRUE(render(scene.get()).valid());
            ASSERT_TRUE(render(scene.get()).valid());
        }
        unsigned int warnings = 0;
        for (const std::string& m : notes->messages)
            warnings += m.find("osg_ModelViewProjectionMatrix") != std::string::npos &&
                        m.find("setUseModelViewAndProjectionUniforms") != std::string::npos;
        EXPECT_EQ(warnings, osgUniforms ? 1u : 0u) << program->getName();
    }
}
