// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// What the tests of osgtrilinear_edit share: running the program, the bound of a model, the
// centre of a cage point's blob in a picture.
#pragma once

#include "PluginTestUtil.h"

#include <osg/ComputeBoundsVisitor>
#include <osg/Image>

namespace edittest
{

inline std::string editTool()
{
    return plugintest::toolEnvironment() + "'" + OSGTRILINEAR_EDIT_TOOL + "' ";
}

/** Runs the program with arguments; its exit status, its output (stdout and stderr) in output. */
inline int runTool(const std::string& arguments, std::string& output)
{
    return plugintest::run(editTool() + arguments, output);
}

inline osg::BoundingBoxd boundOf(osg::Node* node)
{
    osg::ComputeBoundsVisitor b;
    node->accept(b);
    const osg::BoundingBox& bb = b.getBoundingBox();
    return osg::BoundingBoxd(bb._min, bb._max);
}

/** Pixel coordinates of a point for a view and projection in an image of w x h. */
inline osg::Vec2d project(const osg::Vec3d& p, const osg::Matrixd& view,
                          const osg::Matrixd& projection, int w, int h)
{
    const osg::Vec3d ndc = p * view * projection;
    return osg::Vec2d((ndc.x() + 1.0) * 0.5 * w, (ndc.y() + 1.0) * 0.5 * h);
}

/** The centroid of the cage's orange point pixels within 3 pixels of at; count 0 when none. */
inline osg::Vec2d cagePointNear(const osg::Image& image, const osg::Vec2d& at, int& count)
{
    osg::Vec2d sum;
    count = 0;
    for (int py = int(at.y()) - 3; py <= int(at.y()) + 3; ++py)
        for (int px = int(at.x()) - 3; px <= int(at.x()) + 3; ++px)
        {
            if (px < 0 || py < 0 || px >= image.s() || py >= image.t())
                continue;
            const unsigned char* p = image.data(px, py);
            if (p[0] > 200 && p[1] > 90 && p[1] < 170 && p[2] < 80)
            {
                sum += osg::Vec2d(px + 0.5, py + 0.5);
                ++count;
            }
        }
    return count ? sum / count : at;
}

} // namespace edittest
