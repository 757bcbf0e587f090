// SPDX-License-Identifier: MIT
// The counters behind getDeformationStatistics() (internal).
#pragma once

namespace osgTrilinear
{
namespace counters
{

void countComposition();
/** A composition of the inner stage: its error (parent units) and whether the cap stopped it. */
void countComposition(double error, bool capped);
void countUpload();
/** A revision of a node's grid found folded at cull. */
void countFold();
/** Paths kept by every deformation's cache: +1 when one is made, -1 when one is dropped. */
void countPaths(int delta);
/** Paths a frame's sweep looked at. */
void countSweptPaths(unsigned int n);
/** Per-view states kept on outermost paths: +1 made, -1 dropped. */
void countViews(int delta);

} // namespace counters
} // namespace osgTrilinear
