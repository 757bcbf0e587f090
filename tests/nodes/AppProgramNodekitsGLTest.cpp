// SPDX-License-Identifier: MIT
// Nodekits that bring their own programs, below non-linear deformations (issue 10 points 3 and
// 4): osgText labels, osgAnimation's hardware skinning and morphing, osgParticle. They are drawn,
// deformed: against plain OpenSceneGraph under a near-identity deformation, against the software
// paths of osgAnimation under the same deformation.
#include "AppProgramTestUtil.h"

#include <osgTrilinear/Shaders>

#include <osg/MatrixTransform>
#include <osgAnimation/MorphGeometry>
#include <osgAnimation/MorphTransformHardware>
#include <osgParticle/ParticleSystem>
#include <osgParticle/ParticleSystemUpdater>
#include <osgText/Text>

#include <FigureScene.h>

#include <string>

using namespace osgTrilinear;
using namespace appprogram;

namespace
{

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
