// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// A skinned figure built with osgAnimation: a tessellated body along z, bent by a chain of bones
// that each rotate about x (a creature bowing and swaying), and a chain of spheres attached along
// its back: a plain DeformationGrid driven by an osgTrilinear::UpdateAttachment (what new code
// uses; the example's), or the deprecated osgTrilinear::Attachment (its tests). Shared by the
// example, its tests and the benchmark.
#pragma once

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/attachment/AnchorPlacement>
#include <osgTrilinear/attachment/Attachment>
#include <osgTrilinear/attachment/UpdateAttachment>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Material>
#include <osg/ShapeDrawable>
#include <osgAnimation/Bone>
#include <osgAnimation/RigGeometry>
#include <osgAnimation/RigTransformHardware>
#include <osgAnimation/RigTransformSoftware>
#include <osgAnimation/Skeleton>
#include <osgAnimation/StackedRotateAxisElement>
#include <osgAnimation/StackedTranslateElement>
#include <osgAnimation/UpdateBone>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace figure
{

struct Options
{
    int segments = 24;        ///< around the body
    int rings = 32;           ///< along the body
    int bones = 4;            ///< in the spine chain
    double radius = 0.5;      ///< of the body
    double height = 4.0;      ///< of the body
    bool hardware = false;    ///< RigTransformHardware instead of RigTransformSoftware
    int spheres = 8;          ///< in the attached chain
    unsigned int anchors = 8; ///< along the back (>= 2)
    /** The chain under a DeformationGrid with an UpdateAttachment (Figure::grid and driver)
     *  instead of the deprecated Attachment (Figure::attachment, which its tests check). */
    bool updateAttachment = false;
};

struct Figure
{
    osg::ref_ptr<osg::Group> root;
    osg::ref_ptr<osgAnimation::Skeleton> skeleton;
    osg::ref_ptr<osgAnimation::RigGeometry> rig;
    osg::ref_ptr<osg::Geometry> source;
    std::vector<osg::ref_ptr<osgAnimation::StackedRotateAxisElement>> rotations;
    osg::ref_ptr<osgTrilinear::Attachment> attachment;   ///< unless Options::updateAttachment
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid;    ///< with Options::updateAttachment
    osg::ref_ptr<osgTrilinear::UpdateAttachment> driver; ///< grid's update callback

    /** The pose at time t (seconds): every bone bends the spine a little, with a phase. */
    void pose(double t)
    {
        for (std::size_t i = 0; i < rotations.size(); ++i)
            rotations[i]->setAngle(0.35 * std::sin(1.3 * t + 0.6 * double(i)) + (i ? 0.1 : 0.0));
    }
};

/** The body: a tessellated tube (closed at neither end) with its bind-pose texture coordinates
 *  (u around, v along). */
inline osg::ref_ptr<osg::Geometry> makeBody(const Options& o)
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec2Array> uv = new osg::Vec2Array;
    for (int r = 0; r <= o.rings; ++r)
        for (int s = 0; s <= o.segments; ++s)
        {
            const double a = 2.0 * M_PI * s / o.segments, z = o.height * r / o.rings;
            v->push_back(osg::Vec3(o.radius * std::cos(a), o.radius * std::sin(a), z));
            n->push_back(osg::Vec3(std::cos(a), std::sin(a), 0.0));
            uv->push_back(osg::Vec2(float(s) / o.segments, float(r) / o.rings));
        }
    osg::ref_ptr<osg::DrawElementsUInt> tris = new osg::DrawElementsUInt(GL_TRIANGLES);
    const int w = o.segments + 1;
    for (int r = 0; r < o.rings; ++r)
        for (int s = 0; s < o.segments; ++s)
        {
            const unsigned int a = r * w + s, b = a + 1, c = a + w, d = c + 1;
            for (unsigned int e : {a, b, d, a, d, c})
                tris->push_back(e);
        }
    g->setVertexArray(v.get());
    g->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    g->setTexCoordArray(0, uv.get(), osg::Array::BIND_PER_VERTEX);
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    c->push_back(osg::Vec4(0.85f, 0.7f, 0.55f, 1.0f));
    g->setColorArray(c.get(), osg::Array::BIND_OVERALL);
    g->addPrimitiveSet(tris.get());
    return g;
}

/** The chain of spheres in the attachment's local box [0, length] x [-w/2, w/2] x [0, w],
 *  w = length / spheres (the box the attachment's domain is set to). */
inline osg::ref_ptr<osg::Geode> makeChain(int spheres, double length)
{
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    const double w = length / spheres;
    for (int i = 0; i < spheres; ++i)
    {
        osg::ref_ptr<osg::ShapeDrawable> s = new osg::ShapeDrawable(new osg::Sphere(
            osg::Vec3(float((i + 0.5) * w), 0.0f, float(0.5 * w)), float(0.45 * w)));
        s->setColor(osg::Vec4(0.2f, 0.45f, 0.9f, 1.0f));
        geode->addDrawable(s.get());
    }
    return geode;
}

/** The skeleton of the figure: o.bones bones stacked along z, each with a rotation about x. */
inline void makeSkeleton(Figure& f, const Options& o)
{
    namespace oa = osgAnimation;
    f.skeleton = new oa::Skeleton;
    f.skeleton->setDefaultUpdateCallback();
    const double h = o.height / o.bones;
    osg::Group* parent = f.skeleton.get();
    for (int i = 0; i < o.bones; ++i)
    {
        osg::ref_ptr<oa::Bone> bone = new oa::Bone("bone" + std::to_string(i));
        bone->setDefaultUpdateCallback();
        auto* update = dynamic_cast<oa::UpdateBone*>(bone->getUpdateCallback());
        update->getStackedTransforms().push_back(new oa::StackedTranslateElement(
            "translate", osg::Vec3(0.0f, 0.0f, i ? float(h) : 0.0f)));
        osg::ref_ptr<oa::StackedRotateAxisElement> rotate =
            new oa::StackedRotateAxisElement("rotate", osg::X_AXIS, 0.0);
        update->getStackedTransforms().push_back(rotate.get());
        f.rotations.push_back(rotate);
        bone->setInvBindMatrixInSkeletonSpace(osg::Matrix::translate(0.0, 0.0, -h * i));
        parent->addChild(bone.get());
        parent = bone.get();
    }
}

/** The skinned body: each vertex blends the two bones nearest to its height. */
inline void makeRig(Figure& f, const Options& o)
{
    namespace oa = osgAnimation;
    const double h = o.height / o.bones;
    f.source = makeBody(o);
    const auto* v = static_cast<const osg::Vec3Array*>(f.source->getVertexArray());
    osg::ref_ptr<oa::VertexInfluenceMap> map = new oa::VertexInfluenceMap;
    for (unsigned int k = 0; k < v->size(); ++k)
    {
        const double s = std::min(std::max((*v)[k].z() / h - 0.5, 0.0), double(o.bones - 1));
        const int b0 = std::min(int(s), o.bones - 1), b1 = std::min(b0 + 1, o.bones - 1);
        const double t = s - b0;
        (*map)["bone" + std::to_string(b0)].push_back(oa::VertexIndexWeight(k, float(1.0 - t)));
        if (b1 != b0 && t > 0.0)
            (*map)["bone" + std::to_string(b1)].push_back(oa::VertexIndexWeight(k, float(t)));
    }
    for (auto& e : *map)
        e.second.setName(e.first);
    f.rig = new oa::RigGeometry;
    f.rig->setSourceGeometry(f.source.get());
    f.rig->copyFrom(*f.source);
    f.rig->setInfluenceMap(map.get());
    f.rig->setDataVariance(osg::Object::DYNAMIC);
    f.rig->setUseDisplayList(false);
    f.rig->setUpdateCallback(new oa::UpdateRigGeometry);
    if (o.hardware)
    {
        osg::ref_ptr<oa::RigTransformHardware> hw = new oa::RigTransformHardware;
        // osgAnimation's default skinning shader is a data file Debian does not ship.
        hw->setShader(new osg::Shader(osg::Shader::VERTEX, R"(#version 120
uniform mat4 matrixPalette[MAX_MATRIX];
attribute vec4 boneWeight0;
attribute vec4 boneWeight1;
void skin(vec4 bw, inout vec4 p) { p += bw.y * (matrixPalette[int(bw.x)] * gl_Vertex)
                                      + bw.w * (matrixPalette[int(bw.z)] * gl_Vertex); }
void main()
{
    vec4 p = vec4(0.0);
    skin(boneWeight0, p);
    skin(boneWeight1, p);
    gl_Position = gl_ModelViewProjectionMatrix * vec4(p.xyz, 1.0);
    gl_FrontColor = gl_Color;
}
)"));
        f.rig->setRigTransformImplementation(hw.get());
    }
}

inline Figure makeFigure(const Options& o)
{
    Figure f;
    f.root = new osg::Group;
    makeSkeleton(f, o);
    makeRig(f, o);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(f.rig.get());
    f.skeleton->addChild(geode.get());
    f.root->addChild(f.skeleton.get());

    // The chain along the back (-y), placed evenly on the bind pose; after the skeleton, so that
    // the rig's update has run when the attachment reads the bones.
    const std::vector<osg::Vec3d> back = {osg::Vec3d(0.0, -1.5 * o.radius, 0.1 * o.height),
                                          osg::Vec3d(0.0, -1.5 * o.radius, 0.9 * o.height)};
    const double length = 0.8 * o.height, w = length / o.spheres;
    const osg::BoundingBoxd domain(0.0, -0.5 * w, 0.0, length, 0.5 * w, w);
    if (o.updateAttachment)
    {
        f.driver = new osgTrilinear::UpdateAttachment;
        f.driver->setHost(f.rig.get());
        f.driver->setAnchors(osgTrilinear::placement::alongPolyline(*f.rig, back, o.anchors));
        f.driver->setThickness(w);
        f.driver->setWidth(w);
        f.grid = new osgTrilinear::DeformationGrid;
        f.grid->setName("back chain");
        f.grid->setUpdateCallback(f.driver.get());
        f.grid->setDomain(domain);
        f.grid->addChild(makeChain(o.spheres, length).get());
        f.root->addChild(f.grid.get());
        return f;
    }
    f.attachment = new osgTrilinear::Attachment;
    f.attachment->setName("back chain");
    f.attachment->setHost(f.rig.get());
    f.attachment->setAnchors(osgTrilinear::placement::alongPolyline(*f.rig, back, o.anchors));
    f.attachment->setThickness(w);
    f.attachment->setWidth(w);
    f.attachment->setDomain(domain);
    f.attachment->addChild(makeChain(o.spheres, length).get());
    f.root->addChild(f.attachment.get());
    return f;
}

} // namespace figure
