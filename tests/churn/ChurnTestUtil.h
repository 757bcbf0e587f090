// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Helpers of the churn tests (issue 14): the deformed paths of a graph counted by walking it,
// resident memory, and the frame counts under sanitizers.
#ifndef OSGTRILINEAR_TESTS_CHURN_CHURN_TEST_UTIL_H
#define OSGTRILINEAR_TESTS_CHURN_CHURN_TEST_UTIL_H 1

#include <osgTrilinear/DeformationNode>

#include <osg/NodeVisitor>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace churntest
{

/** True in a build with AddressSanitizer or ThreadSanitizer (slower; memory not comparable). */
constexpr bool sanitized()
{
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
    return true;
#else
    return false;
#endif
#else
    return false;
#endif
}

/** The frame count of a test: the environment variable name if set (> 0), else fallback. */
inline unsigned int framesFromEnvironment(const char* name, unsigned int fallback)
{
    if (const char* s = std::getenv(name))
    {
        const long n = std::strtol(s, nullptr, 10);
        if (n > 0)
            return static_cast<unsigned int>(n);
    }
    return fallback;
}

/** The resident set size of this process in bytes (/proc/self/statm), 0 if unreadable. */
inline std::size_t residentBytes()
{
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f)
        return 0;
    unsigned long size = 0, resident = 0;
    const int n = std::fscanf(f, "%lu %lu", &size, &resident);
    std::fclose(f);
    return n == 2 ? std::size_t(resident) * std::size_t(sysconf(_SC_PAGESIZE)) : 0;
}

/** Counts the node paths from the root to non-linear deformation nodes (a node once per path
 *  that reaches it, every child traversed): what one frame's cull enters when nothing is
 *  culled. Independent of the nodekit's cache: only the graph and isLinear() are read. */
class DeformedPathCounter : public osg::NodeVisitor
{
public:
    DeformedPathCounter() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}

    void apply(osg::Transform& t) override
    {
        if (const osgTrilinear::DeformationNode* d =
                dynamic_cast<const osgTrilinear::DeformationNode*>(&t))
            if (!d->isLinear())
                ++count;
        traverse(t);
    }

    unsigned int count = 0;
};

inline unsigned int countDeformedPaths(osg::Node& root)
{
    DeformedPathCounter counter;
    root.accept(counter);
    return counter.count;
}

} // namespace churntest

#endif
