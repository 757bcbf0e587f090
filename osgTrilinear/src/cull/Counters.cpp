// SPDX-License-Identifier: MIT
#include "cull/Counters.h"

#include <osgTrilinear/Statistics>

#include <algorithm>
#include <atomic>

namespace osgTrilinear
{

namespace
{

std::atomic<unsigned int> g_compositions{0};
std::atomic<unsigned int> g_uploads{0};
std::atomic<int> g_paths{0};
std::atomic<unsigned int> g_capped{0};
std::atomic<double> g_largestError{0.0};
std::atomic<int> g_views{0};
std::atomic<unsigned int> g_folds{0};
std::atomic<unsigned int> g_swept{0};

} // namespace

namespace counters
{

void countComposition()
{
    ++g_compositions;
}

void countComposition(double error, bool capped)
{
    ++g_compositions;
    if (capped)
        ++g_capped;
    double largest = g_largestError.load();
    while (error > largest && !g_largestError.compare_exchange_weak(largest, error))
    {
    }
}

void countUpload()
{
    ++g_uploads;
}

void countFold()
{
    ++g_folds;
}

void countPaths(int delta)
{
    g_paths += delta;
}

void countSweptPaths(unsigned int n)
{
    g_swept.fetch_add(n, std::memory_order_relaxed);
}

void countViews(int delta)
{
    g_views += delta;
}

} // namespace counters

DeformationStatistics getDeformationStatistics()
{
    DeformationStatistics s;
    s.compositions = g_compositions.load();
    s.uploads = g_uploads.load();
    s.cappedCompositions = g_capped.load();
    s.largestCompositionError = g_largestError.load();
    s.cachedPaths = static_cast<unsigned int>(std::max(0, g_paths.load()));
    s.cachedViews = static_cast<unsigned int>(std::max(0, g_views.load()));
    s.foldedLattices = g_folds.load();
    s.sweptPaths = g_swept.load();
    return s;
}

void resetDeformationStatistics()
{
    g_compositions = 0;
    g_uploads = 0;
    g_capped = 0;
    g_largestError = 0.0;
    g_folds = 0;
    g_swept = 0;
}

} // namespace osgTrilinear
