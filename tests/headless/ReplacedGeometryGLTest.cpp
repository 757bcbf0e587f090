// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Geometry replaced between frames draws as new geometry. OSG 3.6's VertexArrayState skips
// setting an array whose address and modified count equal those of the array it set last; a new
// array allocated where a freed one was (the memory allocator hands the same block back) is then
// drawn through the freed array's pointers, into a deleted buffer object: a crash in the driver,
// or the old geometry's picture. HeadlessViewer makes the state forget its arrays at the start of
// each frame's draw.

#include <osgTrilinear/headless/Headless>

#include "support/ImageCompare.h"

#include <osg/Geode>
#include <osg/Geometry>
#include <osgUtil/CullVisitor>

#include <gtest/gtest.h>

#include <vector>

using namespace osgTrilinear;
using testsupport::pixelAt;

namespace
{

/** Arrays whose storage is handed out last freed, first used, so that a new array takes the
 *  address of the one freed last: what the memory allocator often does, made certain. */
template <typename Base> class Recycled : public Base
{
public:
    explicit Recycled(unsigned int n) : Base(n) {}

    static void* operator new(std::size_t size)
    {
        std::vector<void*>& free = freed();
        if (size == sizeof(Recycled) && !free.empty())
        {
            void* p = free.back();
            free.pop_back();
            return p;
        }
        return ::operator new(size);
    }
    static void operator delete(void* p, std::size_t size)
    {
        if (size == sizeof(Recycled))
            freed().push_back(p);
        else
            ::operator delete(p);
    }

    /** Gives the blocks kept for reuse back to the allocator (once the arrays are gone). */
    static void releaseAll()
    {
        for (void* p : freed())
            ::operator delete(p);
        freed().clear();
    }

private:
    static std::vector<void*>& freed()
    {
        static std::vector<void*> blocks;
        return blocks;
    }
};

// A square of size 0.8 centred at (x, 0), drawn from a buffer object, coloured per vertex, its
// arrays dirtied once (modified count 1), as a new copy of a baked or edited geometry has them.
osg::ref_ptr<osg::Geometry> square(float x, const osg::Vec4& colour)
{
    osg::ref_ptr<osg::Vec3Array> vertices = new Recycled<osg::Vec3Array>(4);
    (*vertices)[0].set(x - 0.4f, -0.4f, 0.0f);
    (*vertices)[1].set(x + 0.4f, -0.4f, 0.0f);
    (*vertices)[2].set(x + 0.4f, 0.4f, 0.0f);
    (*vertices)[3].set(x - 0.4f, 0.4f, 0.0f);
    osg::ref_ptr<osg::Vec4Array> colours = new Recycled<osg::Vec4Array>(4);
    for (osg::Vec4& c : *colours)
        c = colour;
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    g->setUseDisplayList(false);
    g->setUseVertexBufferObjects(true);
    g->setVertexArray(vertices.get());
    g->setColorArray(colours.get(), osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(new osg::DrawArrays(GL_QUADS, 0, 4));
    vertices->dirty();
    colours->dirty();
    return g;
}

/** In each cull, before its children are culled, replaces each child's geometry by a new one:
 *  the old geometries (no longer held by the last frame's render graph) are freed, then the
 *  new ones are made, as the CPU path replaces its baked copies. */
class ReplaceInCull : public osg::Group
{
public:
    ReplaceInCull()
    {
        for (int i = 0; i < 2; ++i)
        {
            osg::ref_ptr<osg::Geode> geode = new osg::Geode;
            geode->addDrawable(make(i).get());
            addChild(geode.get());
        }
        getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    }

    void traverse(osg::NodeVisitor& nv) override
    {
        if (nv.getVisitorType() == osg::NodeVisitor::CULL_VISITOR)
        {
            // All old ones go first: the allocator hands the last freed blocks (the square
            // drawn last) to the first new square, which is drawn first.
            for (unsigned int i = 0; i < getNumChildren(); ++i)
                getChild(i)->asGeode()->removeDrawables(0, 1);
            for (unsigned int i = 0; i < getNumChildren(); ++i)
                getChild(i)->asGeode()->addDrawable(make(int(i)).get());
        }
        osg::Group::traverse(nv);
    }

    unsigned int replaced = 0;

private:
    osg::ref_ptr<osg::Geometry> make(int i)
    {
        ++replaced;
        return i == 0 ? square(-0.5f, osg::Vec4(1.0f, 0.0f, 0.0f, 1.0f))
                      : square(0.5f, osg::Vec4(0.0f, 1.0f, 0.0f, 1.0f));
    }
};

RenderOptions twoSquaresView()
{
    RenderOptions options;
    options.width = 64;
    options.height = 32;
    options.projectionMatrix = osg::Matrixd::ortho(-1.0, 1.0, -0.5, 0.5, -1.0, 1.0);
    options.viewMatrix = osg::Matrixd();
    options.computeNearFar = false;
    options.clearColor = osg::Vec4(0.0f, 0.0f, 0.0f, 1.0f);
    return options;
}

} // namespace

TEST(ReplacedGeometryGLTest, GeometryReplacedInEveryCullDrawsItsOwnArrays)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(twoSquaresView());
    ASSERT_TRUE(viewer->valid());
    osg::ref_ptr<ReplaceInCull> scene = new ReplaceInCull;
    viewer->setSceneData(scene.get());
    for (int frame = 0; frame < 12; ++frame)
    {
        const FrameCapture c = viewer->renderFrame();
        ASSERT_TRUE(c.color.valid()) << "frame " << frame;
        // Red square left, green square right, black between and around (the squares'
        // centres at x = -0.5 and 0.5 fall on pixels 16 and 48).
        EXPECT_EQ(pixelAt(*c.color, 16, 16), osg::Vec4ub(255, 0, 0, 255)) << "frame " << frame;
        EXPECT_EQ(pixelAt(*c.color, 48, 16), osg::Vec4ub(0, 255, 0, 255)) << "frame " << frame;
        EXPECT_EQ(pixelAt(*c.color, 32, 16), osg::Vec4ub(0, 0, 0, 255)) << "frame " << frame;
    }
    EXPECT_GE(scene->replaced, 2u + 2u * 12u);
    // The viewer and the scene go first: their arrays return to the pools, then the pools'
    // blocks to the allocator.
    viewer = nullptr;
    scene = nullptr;
    Recycled<osg::Vec3Array>::releaseAll();
    Recycled<osg::Vec4Array>::releaseAll();
}
