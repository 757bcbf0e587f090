// The per-path state of a non-linear deformation node: composed grids, their textures and the
// StateSets pushed during cull (internal).
#pragma once

#include <osgTrilinear/DeformationNode>
#include <osgTrilinear/math/Grid>

#include <osg/Image>
#include <osg/StateSet>
#include <osg/Texture3D>
#include <osg/Uniform>

#include <map>
#include <memory>
#include <vector>

#include <osgTrilinear/Bake>

#include "LightingState.h"

namespace osgUtil
{
class CullVisitor;
class IntersectionVisitor;
} // namespace osgUtil

namespace osgTrilinear
{

/** One path from the scene root to a non-linear deformation node. */
struct DeformationPath
{
    osg::NodePath path;

    /** The innermost non-linear deformation above this one on the path, if any. */
    std::shared_ptr<DeformationPath> parent;

    // What the composed grid was made from, to recompose only on change.
    unsigned int parentVersion = 0;
    unsigned int ownRevision = 0;
    osg::Matrixd between;
    bool composedOnce = false;

    /** Grows each time the composed grid changes. */
    unsigned int version = 0;

    /** This node's local space -> the space of the outermost deformation's parent. */
    math::Grid composed;
    double error = 0.0;
    bool capped = false;
    DeformationNode::EvaluationMode mode = DeformationNode::PRECISE;

    osg::ref_ptr<osg::Image> image;
    osg::ref_ptr<osg::Texture3D> texture;
    osg::ref_ptr<osg::Uniform> resolution, domainMin, domainScale;

    /** Per cull visitor (camera, view): the StateSet pushed in cull. An outermost path's holds the
     *  model-view matrix at the deformation and the lighting defines of the state reaching it;
     *  nested paths inherit those. */
    struct View
    {
        osg::ref_ptr<osg::StateSet> stateSet;
        osg::ref_ptr<osg::Uniform> outerModelView;
        unsigned int version = 0; ///< the path version whose texture and uniforms are set
        bool bound = false;
        int normalMethod = 0;   ///< the OSGTRILINEAR_NORMAL_METHOD define that is set
        LightingState lighting; ///< the lighting defines that are set (outermost paths)
        bool lightingSet = false;
    };
    std::map<const osgUtil::CullVisitor*, View> views;

    unsigned int lastFrame = 0;

    // The CPU path: the children deformed on the CPU, and what they were made from.
    osg::ref_ptr<osg::Node> baked;
    std::size_t bakedSignature = 0;
};

/** The normal method of the nearest deformation node on the path (from its end) that sets one. */
DeformationNode::NormalMethod resolveNormalMethod(const osg::NodePath& path);

class DeformationCache
{
public:
    void cull(DeformationNode& node, osgUtil::CullVisitor& cv);

    /** Whether the cull visitor's context takes the GPU path (else the CPU path, warned once). */
    bool usesGpu(const osgUtil::CullVisitor& cv) const;
    void resizeGLObjectBuffers(unsigned int maxSize);
    void dirtySubgraphState();
    void intersect(DeformationNode& node, osgUtil::IntersectionVisitor& iv);
    void releaseGLObjects(osg::State* state) const;

private:
    std::shared_ptr<DeformationPath> find(const osg::NodePath& path, unsigned int frame);
    void compose(DeformationNode& node, DeformationPath& entry, const osg::Matrixd& between);
    void upload(DeformationPath& entry);
    DeformationPath::View& view(DeformationPath& entry, const osgUtil::CullVisitor& cv);
    void prepareSubgraph(DeformationNode& node);
    void cullOnCpu(DeformationNode& node, osgUtil::CullVisitor& cv);

    std::vector<std::shared_ptr<DeformationPath>> _paths;
    unsigned int _lastPrune = 0;
    std::vector<const osg::Node*> _preparedChildren;

    // Picking: the subgraph deformed on the CPU, and its nodes' originals.
    osg::ref_ptr<osg::Node> _pickBaked;
    std::shared_ptr<const BakeOrigins> _pickOrigins;
    std::size_t _pickSignature = 0;
};

} // namespace osgTrilinear
