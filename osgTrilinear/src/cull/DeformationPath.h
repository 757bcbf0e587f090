// SPDX-License-Identifier: MIT
// One path from the scene root to a non-linear deformation node, and what it needs to be drawn
// (internal).
#pragma once

#include <osgTrilinear/DeformationNode>
#include <osgTrilinear/math/Grid>

#include "cull/Counters.h"
#include "cull/GridTexture.h"
#include "state/ProgramBinding.h"
#include "state/ReachingState.h"

#include <osg/Matrixd>
#include <osg/Node>
#include <osg/StateSet>
#include <osg/Uniform>

#include <atomic>
#include <cstring>
#include <map>
#include <memory>

namespace osgTrilinear
{

/** Grows whenever a deformation node's normal method changes: paths resolve theirs again
 *  (cull/PathStateSets.cpp). */
unsigned int normalMethodEpoch();

/** A frame of one viewer: who counts the frames (several viewers count them each on their own)
 *  and the frame number. */
struct FrameMark
{
    const void* counter = nullptr;
    unsigned int frame = 0;
};

/**
 * The StateSets a cull pushes come in pairs: with a draw thread per context the draw of one
 * frame can still pop a StateSet (read its define and attribute lists) after its last DYNAMIC
 * leaf, while the next frame's cull runs. A StateSet is pushed frame after frame while its lists
 * (defines, attributes, uniforms) stay the same, so that the cull visitor's state graph keeps its
 * nodes (a new StateSet above makes its whole subtree anew); a change of the lists is written
 * into the StateSet of the pair that was not pushed in the frame before. Only the value of a
 * DYNAMIC uniform (the outer model-view matrix) is set in place: OSG starts the next cull once
 * the DYNAMIC leaves below it are drawn, and a pop reads no uniform value.
 */
template <typename Slot> class PushedPair
{
public:
    /** The one of the pair pushed last. */
    Slot& current() { return _slots[_current]; }
    const Slot& current() const { return _slots[_current]; }

    /** The one to change in frame (a frame number of the cull): the current one, unless a draw
     *  may still read it (pushed in this frame or the one before); then the other, which becomes
     *  the current one. */
    Slot& toChange(unsigned int frame)
    {
        const unsigned int pushed = _slots[_current].pushedFrame;
        if (_slots[_current].stateSet && pushed != ~0u && !(frame > pushed && frame - pushed >= 2))
            _current ^= 1u;
        return _slots[_current];
    }

    /** Marks the current one pushed in frame. */
    void pushed(unsigned int frame) { _slots[_current].pushedFrame = frame; }

    template <typename F> void forEach(F f) const
    {
        for (const Slot& s : _slots)
            f(s);
    }

private:
    Slot _slots[2];
    unsigned int _current = 0;
};

/**
 * One path from the scene root to a non-linear deformation node, owned by that node's
 * PathCache (and shared with the nested paths below it and with the cull step culling it).
 *
 * A path is evaluated in at most two stages. The outer stage is the outermost non-linear
 * deformation on the path: its own grid, shared by every path below it (one texture per node,
 * see NonLinearImplementation), carried to eye space by the model-view matrix at that node. The
 * inner stage maps this node's local space into the outermost deformation's local space: nothing on
 * an outermost path, the linear transforms between and this node's grid otherwise, composed with
 * the inner stages of the non-linear deformations between (exact for one of them: a cuboid is
 * then eight points in a uniform; an error-bounded composition for more).
 *
 * What it keeps together: the inner stage and the inputs it was composed from (innerVersion
 * grows with each new stage; the nested StateSets carry the version they bound); the StateSet
 * pairs (PushedPair) of a nested path and of each view of an outermost path; the CPU path's copy
 * and the signature it was baked for; the frame it was last seen in and the graph check of that
 * sighting (PathCache's sweep).
 */
class DeformationPath
{
public:
    enum InnerKind
    {
        NO_INNER = 0,     ///< an outermost path
        INNER_CUBOID = 1, ///< one trilinear transformation, in a uniform
        INNER_GRID = 2    ///< a grid, in a texture of its own
    };

    /** A nested path's StateSet (shared by every view: what it holds belongs to the path). */
    struct Nested
    {
        osg::ref_ptr<osg::StateSet> stateSet;
        int ownInnerDefine = 0; ///< the defines it sets (0: none, it inherits them)
        int ownNormalDefine = 0;
        unsigned int boundInnerVersion = ~0u; ///< the inner stage it carries (innerVersion())
        unsigned int pushedFrame = ~0u;       ///< the frame it was last pushed in
    };

    /** An outermost path's StateSet for one view: the model-view matrix at the deformation, the
     *  outer stage and the fixed-function state reaching it. */
    struct ViewSlot
    {
        osg::ref_ptr<osg::StateSet> stateSet;
        osg::ref_ptr<osg::Uniform> outerModelView;
        unsigned int outerGeneration = 0;     ///< the outer texture object that is set
        bool hasNested = false;               ///< the define of nested paths below is set
        unsigned int normalMethodStamp = ~0u; ///< the epoch its normal-method define is for
        ReachingState reaching;               ///< the fixed-function defines that are set
        bool reachingSet = false;
        ProgramSlot program;            ///< the program it carries
        unsigned int pushedFrame = ~0u; ///< the frame it was last pushed in
    };

    /** An outermost path's state per view (camera, eye: viewKey()). */
    struct View
    {
        PushedPair<ViewSlot> slots;
        FrameMark lastSeen; ///< the frame it was last pushed in (dropped when unseen)
        /** Counts the view in DeformationStatistics::cachedViews while it lives. */
        struct Counted
        {
            Counted() { counters::countViews(1); }
            Counted(const Counted&) { counters::countViews(1); }
            Counted& operator=(const Counted&) = default;
            ~Counted() { counters::countViews(-1); }
        } counted;
    };

    /** A path from the scene root (for every view, or, nested below a transform that follows
     *  the camera, for the view of cullView only: see PathCache::find()). */
    DeformationPath(const osg::NodePath& path, const void* cullView);
    ~DeformationPath();
    DeformationPath(const DeformationPath&) = delete;
    DeformationPath& operator=(const DeformationPath&) = delete;

    const osg::NodePath& nodePath() const { return _path; }
    /** Whether an osgShadow::ShadowedScene is on the path: its technique may frame its shadow
     *  cameras from the render leaves' boxes (DeformedBoundsLeaf). */
    bool belowShadowedScene() const { return _belowShadowedScene; }
    /** The view (viewKey()) the path is kept for; nullptr: every view. */
    const void* cullView() const { return _cullView; }

    // Where the node's local space is taken from on the GPU: its domain's centre (drawables
    // below see their model-view matrix followed by a translation by -domainOrigin(), computed
    // in double, so that the GPU's coordinates stay small far from the origin).
    const math::Vec3& domainOrigin() const { return _domainOrigin; }
    osg::RefMatrix* toLocalOrigin() const { return _toLocalOrigin.get(); }
    /** Takes the local space from origin; whether it moved (or was never placed). */
    bool placeAt(const math::Vec3& origin)
    {
        if (_toLocalOrigin && origin == _domainOrigin)
            return false;
        moveTo(origin);
        return true;
    }

    /** The innermost non-linear deformation above this one on the path, if any. */
    const std::shared_ptr<DeformationPath>& parent() const { return _parent; }
    bool isNested() const { return _parent != nullptr; }

    // The inner stage (nested paths).
    InnerKind kind() const { return _kind; }
    /** This node's local space -> the outermost deformation's local space. */
    const math::Grid& inner() const { return _inner; }
    double error() const { return _error; }
    bool capped() const { return _capped; }
    /** The linear transforms between the parent and this node it was composed with. */
    const osg::Matrixd& between() const { return _between; }
    /** Grows each time the inner stage changes. */
    unsigned int innerVersion() const { return _innerVersion; }
    /** INNER_CUBOID: the cuboid as osgTrilinear_innerCuboid (domain minimum, cells per unit,
     *  then the polynomial's coefficients 1, x, y, z, xy, xz, yz, xyz). */
    osg::Uniform* cuboid() const { return _cuboid.get(); }
    /** INNER_GRID: the grid's texture and uniforms. */
    GridTexture* innerTexture() const { return _innerTexture.get(); }

    /** The path as an outermost one: a parent, an inner stage and the nested StateSets go when it
     *  had a parent, was never made or moved (the paths below then compose again: their inner
     *  stages are relative to its origin). Returns the parent it had, to be released once the
     *  lock is given back. */
    std::shared_ptr<DeformationPath> becomeOutermost(bool moved);
    /** Whether two matrices are the same bit for bit (per object and frame: osg::Matrixd's
     *  operator== compares element by element). */
    static bool sameBits(const osg::Matrixd& a, const osg::Matrixd& b)
    {
        return std::memcmp(a.ptr(), b.ptr(), sizeof(osg::Matrixd::value_type) * 16) == 0;
    }
    /** Whether the inner stage was composed from other inputs than these. */
    bool innerStageStale(const std::shared_ptr<DeformationPath>& parent, unsigned int ownRevision,
                         const osg::Matrixd& between) const
    {
        return !_composedOnce || _parent != parent || _ownRevision != ownRevision ||
               _parentInnerVersion != parent->_innerVersion || !sameBits(_between, between);
    }
    /** Records the inputs the inner stage is composed from next (setInnerStage(); a failed
     *  composition keeps the last valid stage). A path that was outermost drops its per-view
     *  StateSets (they were of the other kind). Returns the parent it had, to be released once
     *  the lock is given back. */
    std::shared_ptr<DeformationPath> setInnerInputs(const std::shared_ptr<DeformationPath>& parent,
                                                    unsigned int ownRevision,
                                                    const osg::Matrixd& between);
    /** A newly composed inner stage (its kind by its resolution); innerVersion() grows. The GPU
     *  form is written next: innerCuboid() or innerGridTexture(). */
    void setInnerStage(math::Grid&& inner, double error, bool capped);
    /** The cuboid's uniform, made by make on first use. */
    osg::Uniform& innerCuboid(osg::Uniform* (*make)());
    /** The inner grid's texture, made on first use. */
    GridTexture& innerGridTexture();

    /** A nested path's StateSet pair. */
    PushedPair<Nested>& nested() { return _nested; }
    const PushedPair<Nested>& nested() const { return _nested; }

    /** The per-view state of an outermost path, made on first use; marked seen in frame. */
    View& view(const void* key, const FrameMark& frame)
    {
        View& v = _views[key];
        v.lastSeen = frame;
        return v;
    }
    bool hasViews() const { return !_views.empty(); }
    /** Drops the state of the views for which drops(lastSeen) is true. */
    template <typename F> void dropViews(F drops)
    {
        for (auto v = _views.begin(); v != _views.end();)
            v = drops(v->second.lastSeen) ? _views.erase(v) : std::next(v);
    }

    /** The path's normal method (DeformationNode::NormalMethod), resolved again after some
     *  node's method changed (normalMethodEpoch()). */
    int normalMethod()
    {
        if (_normalMethodStamp != normalMethodEpoch())
            resolveNormalMethod();
        return _normalMethod;
    }

    /** Outermost paths: a nested path below was culled in frame (a frame number). Called by
     *  the nested paths' cull steps, without this path's lock (written only when it changes:
     *  the steps of every nested path below read it). */
    void noteNestedBelow(unsigned int frame)
    {
        if (_nestedFrame.load(std::memory_order_relaxed) != frame)
            _nestedFrame.store(frame, std::memory_order_relaxed);
    }
    /** Outermost paths: whether a nested path below was culled in frame or the one before. */
    bool nestedBelow(unsigned int frame) const
    {
        const unsigned int nested = _nestedFrame.load(std::memory_order_relaxed);
        return nested != ~0u && frame - nested <= 1;
    }

    /** Nested paths: whether a cull step of frame checked (composed or kept) the inner stage
     *  already; with mutex() of the node's PathCache held. */
    bool stageCheckedIn(const FrameMark& frame) const
    {
        return _stageChecked.counter == frame.counter && _stageChecked.frame == frame.frame;
    }
    void markStageChecked(const FrameMark& frame) { _stageChecked = frame; }

    // When a cull last reached the path, and whether its nodes were checked to be in the graph
    // since (a hidden path is checked once, in the first frame that misses it).
    const FrameMark& lastSeen() const { return _lastSeen; }
    void markSeen(const FrameMark& frame) { _lastSeen = frame; }
    /** Whether its nodes were checked to be in the graph since it was last seen. */
    bool graphCheckedForLastSighting() const
    {
        return _graphCheckedFor.counter == _lastSeen.counter &&
               _graphCheckedFor.frame == _lastSeen.frame;
    }
    void markGraphChecked() { _graphCheckedFor = _lastSeen; }

    // The CPU path: the children deformed on the CPU, and the subgraph signature they were
    // baked for.
    osg::Node* baked() const { return _baked.get(); }
    bool bakedFor(std::size_t signature) const { return _baked && _bakedSignature == signature; }
    /** Returns the copy it had, to be released once the lock is given back (it may hold
     *  deformation nodes). */
    osg::ref_ptr<osg::Node> setBaked(osg::ref_ptr<osg::Node> baked, std::size_t signature)
    {
        _baked.swap(baked);
        _bakedSignature = signature;
        return baked;
    }

    /** Of the GL objects it holds (textures, StateSets, the CPU copy). */
    void resizeGLObjectBuffers(unsigned int maxSize);
    void releaseGLObjects(osg::State* state) const;

private:
    /** Calls f with each osg::Object holding GL objects of the path. */
    template <typename F> void forEachGLObjectHolder(F f) const;
    void moveTo(const math::Vec3& origin);
    void resolveNormalMethod();

    osg::NodePath _path;
    const void* _cullView;
    bool _belowShadowedScene = false;

    math::Vec3 _domainOrigin{0.0};
    osg::ref_ptr<osg::RefMatrix> _toLocalOrigin;

    std::shared_ptr<DeformationPath> _parent;

    // What the inner stage was made from, to compose it again only on change.
    unsigned int _parentInnerVersion = 0;
    unsigned int _ownRevision = 0;
    osg::Matrixd _between;
    bool _composedOnce = false;

    unsigned int _innerVersion = 0;
    InnerKind _kind = NO_INNER;
    math::Grid _inner;
    double _error = 0.0;
    bool _capped = false;
    osg::ref_ptr<osg::Uniform> _cuboid;
    std::unique_ptr<GridTexture> _innerTexture;

    PushedPair<Nested> _nested;
    std::map<const void*, View> _views; ///< by viewKey()

    int _normalMethod = 0;
    unsigned int _normalMethodStamp = ~0u;       ///< the epoch _normalMethod was resolved in
    std::atomic<unsigned int> _nestedFrame{~0u}; ///< a nested path below was last culled in

    FrameMark _lastSeen;
    FrameMark _stageChecked{nullptr, ~0u}; ///< the frame a step last checked the inner stage in
    FrameMark _graphCheckedFor;

    osg::ref_ptr<osg::Node> _baked;
    std::size_t _bakedSignature = 0;
};

} // namespace osgTrilinear
