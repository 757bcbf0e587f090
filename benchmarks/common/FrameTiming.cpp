// SPDX-License-Identifier: MIT
#include "FrameTiming.h"

#include "BenchSupport.h"

#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>

#include <osg/Stats>

#include <algorithm>

namespace benchsupport
{

void Variant::add(const FrameSample& s)
{
    wall.push_back(s.wallMs);
    cull.push_back(s.cullMs);
    draw.push_back(s.drawMs);
    timedCompositions += s.compositions;
    timedUploads += s.uploads;
    if (drawables >= 0.0 && drawables != s.drawables)
        countsDiffer = true;
    drawables = s.drawables;
}

double fpsOf(const Variant& v)
{
    const double med = median(v.wall);
    return med > 0.0 ? 1000.0 / med : 0.0;
}

void enableStats(osgTrilinear::HeadlessViewer& viewer)
{
    osg::Stats* stats = viewer.getCamera()->getStats();
    stats->collectStats("rendering", true);
    stats->collectStats("scene", true);
}

FrameSample renderTimed(osgTrilinear::HeadlessViewer& viewer)
{
    FrameSample s;
    const osgTrilinear::DeformationStatistics before = osgTrilinear::getDeformationStatistics();
    const Clock::time_point t0 = Clock::now();
    const osgTrilinear::FrameCapture capture = viewer.renderFrame();
    s.wallMs = elapsedMs(t0, Clock::now());
    const osgTrilinear::DeformationStatistics after = osgTrilinear::getDeformationStatistics();
    s.compositions = after.compositions - before.compositions;
    s.uploads = after.uploads - before.uploads;
    s.ok = capture.drawn;
    const unsigned int frame = viewer.getViewer()->getFrameStamp()->getFrameNumber();
    osg::Stats* stats = viewer.getCamera()->getStats();
    double v = 0.0;
    if (stats->getAttribute(frame, "Cull traversal time taken", v))
        s.cullMs = 1000.0 * v;
    if (stats->getAttribute(frame, "Draw traversal time taken", v))
        s.drawMs = 1000.0 * v;
    if (stats->getAttribute(frame, "Visible number of drawables", v))
        s.drawables = v;
    if (stats->getAttribute(frame, "Visible vertex count", v))
        s.vertices = v;
    return s;
}

bool runVariant(osgTrilinear::HeadlessViewer& viewer, osg::Switch* sw, unsigned int index,
                Variant& variant, int warmup, int frames)
{
    sw->setSingleChildOn(index);
    bool ok = true;
    for (int i = 0; i < warmup; ++i)
    {
        const FrameSample s = renderTimed(viewer);
        ok = ok && s.ok;
        if (!variant.hasFirst)
        {
            variant.first = s;
            variant.hasFirst = true;
        }
    }
    for (int i = 0; i < frames; ++i)
    {
        const FrameSample s = renderTimed(viewer);
        ok = ok && s.ok;
        variant.add(s);
    }
    return ok;
}

bool runRounds(osgTrilinear::HeadlessViewer& viewer, osg::Switch* sw,
               std::vector<Variant>& variants, int rounds, int warmup, int frames)
{
    bool ok = true;
    for (int round = 0; round < rounds; ++round)
        for (std::size_t k = 0; k < variants.size(); ++k)
        {
            const std::size_t index = (k + std::size_t(round)) % variants.size();
            ok = runVariant(viewer, sw, unsigned(index), variants[index], warmup, frames) && ok;
        }
    return ok;
}

void releaseDefaultPrograms(osgTrilinear::HeadlessViewer& viewer)
{
    osg::GraphicsContext* gc = viewer.getCamera()->getGraphicsContext();
    if (!gc || !gc->getState())
        return;
    for (osgTrilinear::DeformationNode::EvaluationMode mode :
         {osgTrilinear::DeformationNode::PRECISE, osgTrilinear::DeformationNode::HARDWARE})
        osgTrilinear::getDefaultProgram(mode)->releaseGLObjects(gc->getState());
}

osgTrilinear::RenderOptions fixedNearFarOptions(int width, int height,
                                                const osg::BoundingSphere& bound,
                                                const osg::Matrixd* view)
{
    osgTrilinear::RenderOptions options;
    options.width = width;
    options.height = height;
    options.captureColor = false;
    options.computeNearFar = false;
    const double aspect = double(width) / double(height);
    const osg::Matrixd v =
        view ? *view
             : osgTrilinear::HeadlessViewer::computeHomeViewMatrix(
                   bound, osg::Matrixd::perspective(options.fovy, aspect, 1.0, 1000.0));
    const double dist = (bound.center() * v).length();
    options.zNear = std::max(0.1, dist - 2.5 * bound.radius());
    options.zFar = dist + 2.5 * bound.radius();
    options.viewMatrix = v;
    return options;
}

osg::Matrixd projectionOf(const osgTrilinear::RenderOptions& o)
{
    return osg::Matrixd::perspective(o.fovy, double(o.width) / double(o.height), o.zNear, o.zFar);
}

} // namespace benchsupport
