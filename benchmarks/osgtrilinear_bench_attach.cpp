// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Cost per frame of updating attachments on an animated RigGeometry host (N = 1, 10, 100, 1000
// anchors; one strip of N anchors, and N attachments of one anchor each), against the cost of
// the host's own software skinning (RigTransformSoftware) in the same run. No GL: the update
// traversal only. Prints a markdown table; --quick runs a few frames (smoke test).
#include "CommandLine.h"
#include "FigureScene.h"

#include <osg/FrameStamp>
#include <osgUtil/UpdateVisitor>

#include <chrono>
#include <cstdio>
#include <string>

namespace
{

using Clock = std::chrono::steady_clock;

double ms(Clock::duration d)
{
    return std::chrono::duration<double, std::milli>(d).count();
}

struct Row
{
    unsigned int anchors;
    double strip, single, skinning, bones;
};

// Row n: one strip of n anchors along the back, and n attachments of one anchor each, updated
// for frames frames (after two warm-up frames) with the host; false when placing failed or the
// strip was not rebuilt every frame.
bool measureRow(figure::Figure& f, unsigned int n, int frames, Row& row)
{
    const std::vector<osg::Vec3d> back = {osg::Vec3d(0.0, -1.0, 0.2), osg::Vec3d(0.0, -1.0, 3.8)};
    std::vector<osg::ref_ptr<osgTrilinear::Anchor>> anchors =
        osgTrilinear::placement::alongPolyline(*f.rig, back, n);
    if (anchors.size() != n)
    {
        std::fprintf(stderr, "placing %u anchors failed\n", n);
        return false;
    }
    osg::ref_ptr<osgTrilinear::Attachment> strip = new osgTrilinear::Attachment;
    strip->setHost(f.rig.get());
    strip->setAnchors(anchors);
    std::vector<osg::ref_ptr<osgTrilinear::Attachment>> singles;
    for (const auto& a : anchors)
    {
        singles.push_back(new osgTrilinear::Attachment);
        singles.back()->setHost(f.rig.get());
        singles.back()->setAnchors({a});
    }

    row = Row{n, 0.0, 0.0, 0.0, 0.0};
    osg::ref_ptr<osgUtil::UpdateVisitor> uv = new osgUtil::UpdateVisitor;
    osg::ref_ptr<osg::FrameStamp> fs = new osg::FrameStamp;
    uv->setFrameStamp(fs.get());
    int counted = 0;
    for (int frame = 0; frame < frames + 2; ++frame)
    {
        const double t = 0.05 * frame;
        f.pose(t);
        fs->setFrameNumber(frame);
        fs->setSimulationTime(t);
        uv->setTraversalNumber(frame);
        // The host's update: bones and the rig's software skinning.
        const Clock::time_point t0 = Clock::now();
        f.skeleton->accept(*uv);
        const Clock::time_point t1 = Clock::now();
        f.rig->update(); // the skinning alone, once more (same pose, same work)
        const Clock::time_point t2 = Clock::now();
        strip->refresh();
        const Clock::time_point t3 = Clock::now();
        for (const auto& s : singles)
            s->refresh();
        const Clock::time_point t4 = Clock::now();
        if (frame < 2)
            continue; // warm-up: first skinning set-up, first placement of the grids
        row.bones += ms(t1 - t0);
        row.skinning += ms(t2 - t1);
        row.strip += ms(t3 - t2);
        row.single += ms(t4 - t3);
        ++counted;
    }
    if (strip->getRebuildCount() < unsigned(counted))
    {
        std::fprintf(stderr, "the strip was not rebuilt every frame\n");
        return false;
    }
    row.bones /= counted;
    row.skinning /= counted;
    row.strip /= counted;
    row.single /= counted;
    return true;
}

} // namespace

int main(int argc, char** argv)
{
    int frames = 200;
    benchsupport::CommandLine line(argc, argv,
                                   "usage: osgtrilinear_bench_attach [--quick] [--frames N]");
    const int status = line.parse(
        [&](const std::string& a)
        {
            if (a == "--quick")
            {
                frames = 3;
                return true;
            }
            if (a == "--frames")
                return line.integer(frames);
            return false;
        });
    if (status >= 0)
        return status;
    figure::Options o;
    o.segments = 64;
    o.rings = 128; // 65 x 129 = 8385 vertices, 16384 triangles
    o.anchors = 2;
    figure::Figure f = figure::makeFigure(o);
    const unsigned int vertices = f.source->getVertexArray()->getNumElements();

    std::vector<Row> rows;
    for (unsigned int n : {1u, 10u, 100u, 1000u})
    {
        Row row{};
        if (!measureRow(f, n, frames, row))
            return 1;
        rows.push_back(row);
    }

    std::printf("Animated RigGeometry host: %u vertices, %d bones, %d frames per row (ms per "
                "frame, update traversal only)\n\n",
                vertices, o.bones, frames);
    std::printf("| anchors N | 1 strip of N anchors | N attachments of 1 anchor | host software "
                "skinning | host update traversal (bones + skinning) | strip / skinning "
                "|\n|---|---|---|---|---|---|\n");
    for (const Row& r : rows)
        std::printf("| %u | %.4f | %.4f | %.4f | %.4f | %.3f |\n", r.anchors, r.strip, r.single,
                    r.skinning, r.bones, r.strip / r.skinning);
    return 0;
}
