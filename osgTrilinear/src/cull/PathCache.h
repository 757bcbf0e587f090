// The paths that reach one non-linear deformation node, and what each needs to be drawn
// (internal).
#pragma once

#include <osgTrilinear/DeformationNode>
#include <osgTrilinear/math/Grid>

#include "cull/Counters.h"
#include "cull/GridTexture.h"
#include "state/LightingState.h"
#include "state/ProgramBinding.h"

#include <osg/Node>
#include <osg/StateSet>
#include <osg/Uniform>

#include <OpenThreads/Mutex>

#include <map>
#include <memory>
#include <unordered_map>
#include <vector>

namespace osgUtil
{
class CullVisitor;
}

namespace osg
{
class FrameStamp;
}

namespace osgTrilinear
{

/** A frame of one viewer: who counts the frames (several viewers count them each on their own)
 *  and the frame number. */
struct FrameMark
{
    const void* counter = nullptr;
    unsigned int frame = 0;
};

/** The frame a cull visitor traverses: counted by the frame stamp of its root camera's view
 *  (a viewer's, shared by the views of a CompositeViewer; osgViewer gives each SceneView its
 *  own copy of it, so the cull visitor's stamp is no key), else by that view, that camera or
 *  the cull visitor's frame stamp. */
FrameMark frameMarkOf(osgUtil::CullVisitor& cv);

/**
 * One path from the scene root to a non-linear deformation node.
 *
 * A path is evaluated in at most two stages. The outer stage is the outermost non-linear
 * deformation on the path: its own grid, shared by every path below it (one texture per node,
 * see DeformationCache), carried to eye space by the model-view matrix at that node. The inner
 * stage maps this node's local space into the outermost deformation's local space: nothing on
 * an outermost path, the linear transforms between and this node's grid otherwise, composed with
 * the inner stages of the non-linear deformations between (exact for one of them: a cuboid is
 * then eight points in a uniform; an error-bounded composition for more).
 */
struct DeformationPath
{
    enum InnerKind
    {
        NO_INNER = 0,     ///< an outermost path
        INNER_CUBOID = 1, ///< one trilinear transformation, in a uniform
        INNER_GRID = 2    ///< a grid, in a texture of its own
    };

    osg::NodePath path;

    /** Where the node's local space is taken from on the GPU: its domain's centre (drawables
     *  below see their model-view matrix followed by a translation by -domainOrigin, computed in
     *  double, so that the GPU's coordinates stay small far from the origin). */
    math::Vec3 domainOrigin{0.0};
    osg::ref_ptr<osg::RefMatrix> toLocalOrigin;

    /** The innermost non-linear deformation above this one on the path, if any. */
    std::shared_ptr<DeformationPath> parent;

    // What the inner stage was made from, to compose it again only on change.
    unsigned int parentInnerVersion = 0;
    unsigned int ownRevision = 0;
    osg::Matrixd between;
    bool composedOnce = false;

    /** Grows each time the inner stage changes. */
    unsigned int innerVersion = 0;

    InnerKind kind = NO_INNER;
    /** This node's local space -> the outermost deformation's local space (nested paths). */
    math::Grid inner;
    double error = 0.0;
    bool capped = false;

    /** INNER_CUBOID: the cuboid as osgTrilinear_innerCuboid (domain minimum, cells per unit,
     *  then the polynomial's coefficients 1, x, y, z, xy, xz, yz, xyz). */
    osg::ref_ptr<osg::Uniform> cuboid;
    /** INNER_GRID: the grid's texture and uniforms. */
    std::unique_ptr<GridTexture> innerTexture;

    // The StateSets a cull pushes come in pairs: with a draw thread per context the draw of
    // one frame can still pop a StateSet (read its define and attribute lists) after its last
    // DYNAMIC leaf, while the next frame's cull runs. The outermost paths' per-view StateSets
    // and the nested paths' StateSets are pushed frame after frame while their lists (defines,
    // attributes, uniforms) stay the same, so that the cull visitor's state graph keeps its
    // nodes (a new StateSet above makes its whole subtree anew); a change of the lists is
    // written into the StateSet of the pair that was not pushed in the frame before. Only the
    // value of a DYNAMIC uniform (the outer model-view matrix) is set in place: OSG starts the
    // next cull once the DYNAMIC leaves below it are drawn, and a pop reads no uniform value.

    /** A nested path's StateSet (shared by every view: what it holds belongs to the path). */
    struct Nested
    {
        osg::ref_ptr<osg::StateSet> stateSet;
        int ownInnerDefine = 0; ///< the defines it sets (0: none, it inherits them)
        int ownNormalDefine = 0;
        unsigned int boundInnerVersion = ~0u; ///< the inner stage it carries (innerVersion)
        unsigned int pushedFrame = ~0u;       ///< the frame it was last pushed in
    };
    Nested nested[2];
    unsigned int nestedCurrent = 0; ///< the one of the pair pushed last

    /** An outermost path's StateSet per view (camera, eye: viewKey()): it holds the model-view
     *  matrix at the deformation, the outer stage and the lighting state reaching it. */
    struct View
    {
        struct Slot
        {
            osg::ref_ptr<osg::StateSet> stateSet;
            osg::ref_ptr<osg::Uniform> outerModelView;
            unsigned int outerGeneration = 0;     ///< the outer texture object that is set
            bool hasNested = false;               ///< the define of nested paths below is set
            unsigned int normalMethodStamp = ~0u; ///< the epoch its normal-method define is for
            LightingState lighting;               ///< the lighting defines that are set
            bool lightingSet = false;
            ProgramSlot program;            ///< the program it carries
            unsigned int pushedFrame = ~0u; ///< the frame it was last pushed in
        };
        Slot slots[2];
        unsigned int current = 0; ///< the one of the pair pushed last
        FrameMark lastSeen;       ///< the frame it was last pushed in (dropped when unseen)
        /** Counts the view in DeformationStatistics::cachedViews while it lives. */
        struct Counted
        {
            Counted() { counters::countViews(1); }
            Counted(const Counted&) { counters::countViews(1); }
            Counted& operator=(const Counted&) = default;
            ~Counted() { counters::countViews(-1); }
        } counted;
    };
    std::map<const void*, View> views; ///< by viewKey()

    /** The path's normal method, and the epoch (normalMethodEpoch()) it was resolved in. */
    int normalMethod = 0;
    unsigned int normalMethodStamp = ~0u;
    /** Outermost paths: the inner-stage define (1) is set on the StateSets (nested paths below). */
    bool innerDefineOnOuter = false;

    /** The frame in which a nested path below this one was last culled (outermost paths). */
    unsigned int nestedFrame = ~0u;
    FrameMark lastSeen; ///< the frame a cull last reached the path in
    /** The lastSeen its nodes were last checked to be in the graph for, and the frame (of that
     *  viewer) of the check: a hidden path is checked when it is first missed, then every
     *  eighth frame. */
    FrameMark graphCheckedFor;
    unsigned int graphCheckedAt = 0;

    // The CPU path: the children deformed on the CPU, and what they were made from.
    osg::ref_ptr<osg::Node> baked;
    std::size_t bakedSignature = 0;

    DeformationPath();
    ~DeformationPath();
    DeformationPath(const DeformationPath&) = delete;
    DeformationPath& operator=(const DeformationPath&) = delete;
};

/** What an outermost path's per-view state is found by: the cull visitor's Identifier where it
 *  has one, else the cull visitor. (osgViewer's Renderer culls into two SceneViews in turn when
 *  the draw has a thread of its own; their cull visitors share the camera's Identifier, so the
 *  state of a view is not dropped and made again at every frame.) */
const void* viewKey(const osgUtil::CullVisitor& cv);

/** The lock of every deformation cache (and of the registry of path caches): cull threads of
 *  several cameras may meet on the same path (its parent entries belong to other nodes). */
OpenThreads::Mutex& pathCacheMutex();

struct KeepRule;

/**
 * The paths of one node, found by their node path.
 *
 * A path that no cull traversal reached in a frame keeps its state for the grace period
 * (getPathGraceFrames()); its per-view state, and a path whose nodes left the graph, go when
 * the next frame's cull begins (beginFrame()). Every cache that holds paths is in a registry,
 * and each viewer's frames schedule the caches they have to look at: the caches reached in the
 * frame before and the one before that, and the hidden caches whose next check or end of grace
 * falls due. A frame's sweep costs what the culled paths cost plus the hidden ones that fall
 * due, never what all cached paths do. Frames are those of the viewer that last reached a path
 * (frameMarkOf()): viewers that count their frames each on their own do not drop each other's
 * paths, and what a viewer that stopped drawing reached goes after a few frames of the others.
 * Every member is called with pathCacheMutex() held, the destructor excepted (it takes the
 * lock).
 */
class PathCache
{
public:
    using Entries = std::vector<std::shared_ptr<DeformationPath>>;

    PathCache() = default;
    ~PathCache();
    PathCache(const PathCache&) = delete;
    PathCache& operator=(const PathCache&) = delete;

    /** The entry of a path, made on first use; marks it seen in this frame. */
    std::shared_ptr<DeformationPath> find(const osg::NodePath& path, const FrameMark& frame);

    template <typename F> void forEach(F f) const
    {
        for (const auto& p : _paths)
            f(*p.second);
    }

    std::size_t size() const { return _paths.size(); }

    /** Called by every cull step before find(): when frame is a new frame of its viewer, drops
     *  (into dropped, to be released once the lock is given back: releasing a path can delete
     *  nodes) every path and per-view state that this viewer reached last, but not in its frame
     *  before. */
    static void beginFrame(const FrameMark& frame, Entries& dropped);

private:
    struct PathHash
    {
        std::size_t operator()(const osg::NodePath& path) const;
    };

    friend struct PathRegistry;

    void sweep(const KeepRule& keep, Entries& dropped);
    /** Marks the cache reached in frame (filed with its viewer once per frame). */
    void touch(const FrameMark& frame);
    /** The frame (of the viewer) this cache was last reached in by it, ~0u: never. */
    unsigned int touchedFrame(const void* counter) const;
    /** The earliest frame of the viewer keep sweeps for at whose start a hidden path of the
     *  cache falls due (a graph check or the end of its grace), ~0u: none. */
    unsigned int nextDue(const KeepRule& keep) const;

    std::unordered_map<osg::NodePath, std::shared_ptr<DeformationPath>, PathHash> _paths;
    /** The path found last: most nodes are reached by one path, found again without a hash. */
    std::shared_ptr<DeformationPath> _last;
    /** The frame each viewer last reached the cache in (most caches know one viewer). */
    std::vector<FrameMark> _touched;
};

} // namespace osgTrilinear
