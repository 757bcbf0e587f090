// SPDX-License-Identifier: MIT
// What the benchmark programs share besides their command line and frame timing: the malloc
// settings, medians, and the meshes, materials and boxes of their scenes.
#pragma once

#include <osgTrilinear/math/Types>

#include <osg/BoundingBox>
#include <osg/Geometry>
#include <osg/Material>

#include <chrono>
#include <vector>

namespace benchsupport
{

using Clock = std::chrono::steady_clock;

/** Milliseconds from a to b. */
double elapsedMs(Clock::time_point a, Clock::time_point b);

/** docs/PLATFORM.md: keeps llvmpipe's large per-frame buffers mapped (M_MMAP_THRESHOLD 32 MiB,
 *  M_TRIM_THRESHOLD 1 GiB, M_TOP_PAD 64 MiB). Call it first in main(), before the first frame
 *  and before any viewer exists. */
void applyMallocSettings();

/** The settings of applyMallocSettings() in words, for the reports. */
extern const char* const MallocSettingsNote;

/** The median (the mean of the middle two of an even count); 0 for none. */
double median(std::vector<double> v);

/** The q-quantile (0 <= q <= 1) with linear interpolation between ranks; 0 for none. */
double percentile(std::vector<double> v, double q);

/** Whether a lat-long sphere keeps the degenerate triangles of its pole rings. */
enum class Poles
{
    Skip,      ///< one triangle per pole quad: 2 * rings * segments - 2 * segments triangles
    Degenerate ///< two per quad, one of them degenerate: 2 * rings * segments triangles
};

/** A unit sphere of rings x segments quads with unit per-vertex normals, 32-bit indices, drawn
 *  from a vertex buffer object. */
osg::ref_ptr<osg::Geometry> makeSphere(int rings, int segments, Poles poles = Poles::Skip);

/** The triangles of a geometry's first primitive set (an indexed triangle list). */
unsigned int triangleCount(const osg::Geometry& g);

/** The orange, moderately shiny material of the benchmark scenes. */
osg::ref_ptr<osg::Material> makeMaterial();

osgTrilinear::math::Box toMath(const osg::BoundingBox& b);

} // namespace benchsupport
