// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Shared helpers of the attachment tests: update traversals without a viewer, a capture of
// osg::notify, analytic hosts (a waving plane), and reference frames written from the issue's
// definition (never from the library's code paths).
#pragma once

#include <osgTrilinear/attachment/Attachment>

#include <osg/FrameStamp>
#include <osg/Geometry>
#include <osg/Notify>
#include <osgUtil/UpdateVisitor>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace attachtest
{

/** Runs one update traversal of frame `frame` at time `time` (as a viewer's update would). */
inline void update(osg::Node* root, unsigned int frame, double time)
{
    osg::ref_ptr<osgUtil::UpdateVisitor> uv = new osgUtil::UpdateVisitor;
    osg::ref_ptr<osg::FrameStamp> fs = new osg::FrameStamp;
    fs->setFrameNumber(frame);
    fs->setReferenceTime(time);
    fs->setSimulationTime(time);
    uv->setFrameStamp(fs.get());
    uv->setTraversalNumber(frame);
    root->accept(*uv);
}

/** Every osg::notify message at WARN or more severe, while alive (the handler is reference
 *  counted by osg::setNotifyHandler: it lives on the heap). */
class NotifyCapture
{
public:
    NotifyCapture() : _handler(new Handler), text(_handler->text)
    {
        _previous = osg::getNotifyHandler();
        osg::setNotifyHandler(_handler.get());
    }
    ~NotifyCapture() { osg::setNotifyHandler(_previous.get()); }
    NotifyCapture(const NotifyCapture&) = delete;
    NotifyCapture& operator=(const NotifyCapture&) = delete;

private:
    struct Handler : public osg::NotifyHandler
    {
        void notify(osg::NotifySeverity severity, const char* message) override
        {
            if (severity <= osg::WARN)
                text += message;
        }
        std::string text;
    };
    osg::ref_ptr<Handler> _handler;
    osg::ref_ptr<osg::NotifyHandler> _previous;

public:
    const std::string& text;
};

inline bool finite(const osg::Vec3d& v)
{
    return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

/** The height of the waving plane at time t. */
inline double wave(double x, double y, double t)
{
    return 0.3 * std::sin(1.5 * x + t) * std::cos(0.7 * y);
}

/** A plane [0, 4] x [0, 2] of n x m quads (two counter-clockwise triangles each, normal +z at
 *  rest), texture coordinates (x / 4, y / 2), vertices x fastest. */
inline osg::ref_ptr<osg::Geometry> makePlane(int n = 16, int m = 8)
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec2Array> uv = new osg::Vec2Array;
    for (int j = 0; j <= m; ++j)
        for (int i = 0; i <= n; ++i)
        {
            v->push_back(osg::Vec3(4.0f * i / n, 2.0f * j / m, 0.0f));
            uv->push_back(osg::Vec2(float(i) / n, float(j) / m));
        }
    osg::ref_ptr<osg::DrawElementsUInt> t = new osg::DrawElementsUInt(GL_TRIANGLES);
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < n; ++i)
        {
            const unsigned int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            for (unsigned int e : {a, b, d, a, d, c})
                t->push_back(e);
        }
    g->setVertexArray(v.get());
    g->setTexCoordArray(0, uv.get(), osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(t.get());
    g->setDataVariance(osg::Object::DYNAMIC);
    g->setUseDisplayList(false);
    return g;
}

/** Moves the plane's vertices to the wave at the frame's simulation time (rest x, y kept). */
class WaveCallback : public osg::DrawableUpdateCallback
{
public:
    void update(osg::NodeVisitor* nv, osg::Drawable* d) override
    {
        if (frozen)
            return;
        auto* v = static_cast<osg::Vec3Array*>(d->asGeometry()->getVertexArray());
        const double t = time >= 0.0 ? time : nv->getFrameStamp()->getSimulationTime();
        for (osg::Vec3& p : *v)
            p.z() = float(wave(p.x(), p.y(), t));
        v->dirty();
        d->dirtyBound();
    }
    bool frozen = false;
    double time = -1.0; ///< used instead of the frame's simulation time when >= 0
};

/** The reference frame of a triangle (issue 5): origin at the position, normal of the triangle,
 *  tangent towards the second point in the plane, bitangent = normal x tangent. */
inline osgTrilinear::AnchorFrame referenceFrame(const osg::Vec3d& p0, const osg::Vec3d& p1,
                                                const osg::Vec3d& p2, const osg::Vec3d& bary,
                                                const osg::Vec3d& tangentBary)
{
    osgTrilinear::AnchorFrame f;
    const double s = bary.x() + bary.y() + bary.z(),
                 st = tangentBary.x() + tangentBary.y() + tangentBary.z();
    f.origin = (p0 * bary.x() + p1 * bary.y() + p2 * bary.z()) / s;
    const osg::Vec3d q = (p0 * tangentBary.x() + p1 * tangentBary.y() + p2 * tangentBary.z()) / st;
    f.normal = (p1 - p0) ^ (p2 - p0);
    f.normal.normalize();
    f.tangent = (q - f.origin) - f.normal * ((q - f.origin) * f.normal);
    f.tangent.normalize();
    f.bitangent = f.normal ^ f.tangent;
    return f;
}

/** The control points of a strip of anchors on a plain host (the definition, from
 *  referenceFrame() of the host's current vertex array): per anchor i, the two layers k along the
 *  normal (offset + k * thickness) and the two sides j across the bitangent ((j - 1/2) * width),
 *  x fastest. */
inline std::vector<osg::Vec3d>
stripPoints(const osg::Geometry& host,
            const std::vector<osg::ref_ptr<osgTrilinear::Anchor>>& anchors, double width,
            double offset, double thickness)
{
    const auto& v = *static_cast<const osg::Vec3Array*>(host.getVertexArray());
    std::vector<osgTrilinear::AnchorFrame> frames;
    for (const auto& a : anchors)
        frames.push_back(
            referenceFrame(osg::Vec3d(v[a->getVertex(0)]), osg::Vec3d(v[a->getVertex(1)]),
                           osg::Vec3d(v[a->getVertex(2)]), a->getPosition(), a->getTangentPoint()));
    std::vector<osg::Vec3d> pts;
    for (int k = 0; k <= 1; ++k)
        for (int j = 0; j <= 1; ++j)
            for (const osgTrilinear::AnchorFrame& f : frames)
                pts.push_back(f.origin + f.bitangent * ((j - 0.5) * width) +
                              f.normal * (offset + k * thickness));
    return pts;
}

/** The largest distance between two point lists of the same size. */
inline double maxDistance(const std::vector<osg::Vec3d>& a, const std::vector<osg::Vec3d>& b)
{
    EXPECT_EQ(a.size(), b.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
        worst = std::max(worst, (a[i] - b[i]).length());
    return worst;
}

} // namespace attachtest
