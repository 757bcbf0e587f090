// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// What the serializer tests of attachments share: the 3 x 2 anchor patch of their scenes, the
// children of a read root, whole files, and the check that mutated files fail with a message.
#pragma once

#include "AttachmentTestUtil.h"

#include <osg/Geode>
#include <osgDB/Registry>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace attachtest
{

/** Six anchors for a 3 x 2 patch on makePlane(8, 4): anchor n on vertices 10 + n, 11 + n, 20 + n,
 *  with weights that need all 17 digits. */
inline std::vector<osg::ref_ptr<osgTrilinear::Anchor>> patchAnchors()
{
    std::vector<osg::ref_ptr<osgTrilinear::Anchor>> anchors;
    for (unsigned int n = 0; n < 6; ++n)
    {
        const unsigned int v = 10 + n;
        anchors.push_back(new osgTrilinear::Anchor(v, v + 1, v + 10,
                                                   osg::Vec3d(0.1234567890123, 1.0 / 3.0, 0.5),
                                                   osg::Vec3d(0.0, 2.0 / 7.0, 5.0 / 7.0)));
    }
    return anchors;
}

/** The grid of a 3 x 2 patch of anchors on a host (frames written out by referenceFrame() from
 *  the host's vertex array): point (i, j, k) = origin + (offset + k * thickness) * normal of
 *  anchor i + 3 j, x fastest. */
inline std::vector<osg::Vec3d>
patchPoints(const osg::Geometry& host,
            const std::vector<osg::ref_ptr<osgTrilinear::Anchor>>& anchors, double offset,
            double thickness)
{
    const auto& v = *static_cast<const osg::Vec3Array*>(host.getVertexArray());
    std::vector<osg::Vec3d> points;
    for (int k = 0; k <= 1; ++k)
        for (const osg::ref_ptr<osgTrilinear::Anchor>& a : anchors)
        {
            const osgTrilinear::AnchorFrame f = referenceFrame(
                osg::Vec3d(v[a->getVertex(0)]), osg::Vec3d(v[a->getVertex(1)]),
                osg::Vec3d(v[a->getVertex(2)]), a->getPosition(), a->getTangentPoint());
            points.push_back(f.origin + f.normal * (offset + k * thickness));
        }
    return points;
}

/** The first child of root (a group) that is a T, or null. */
template <class T> T* childOf(osg::Node* root)
{
    osg::Group* g = root ? root->asGroup() : nullptr;
    for (unsigned int i = 0; g && i < g->getNumChildren(); ++i)
        if (auto* c = dynamic_cast<T*>(g->getChild(i)))
            return c;
    return nullptr;
}

/** The geometry of root's first Geode child (the host of the scenes), or null. */
inline osg::Geometry* geometryOf(osg::Node* root)
{
    osg::Geode* geode = childOf<osg::Geode>(root);
    return geode && geode->getNumDrawables() ? geode->getDrawable(0)->asGeometry() : nullptr;
}

inline std::string readWhole(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void writeWhole(const std::string& path, const std::string& text)
{
    std::ofstream(path, std::ios::binary) << text;
}

/** A mutated file and the message its read must fail with. */
struct BadFile
{
    const char* name;
    std::string text;
    const char* expected;
};

/** Each file, written as <prefix><name>.osgt, must fail to read with its message (warned or in
 *  the read result). */
inline void expectReadsFail(const std::string& prefix, const std::vector<BadFile>& files)
{
    for (const BadFile& b : files)
    {
        const std::string path = prefix + b.name + ".osgt";
        writeWhole(path, b.text);
        NotifyCapture capture;
        osgDB::ReaderWriter::ReadResult rr =
            osgDB::Registry::instance()->readNode(path, osgDB::Registry::instance()->getOptions());
        std::remove(path.c_str());
        EXPECT_FALSE(rr.validNode()) << b.name << " read as a scene";
        EXPECT_TRUE(capture.text.find(b.expected) != std::string::npos ||
                    rr.message().find(b.expected) != std::string::npos)
            << b.name << ": expected '" << b.expected << "' in\n"
            << capture.text << "\nread result: " << rr.message();
    }
}

} // namespace attachtest
