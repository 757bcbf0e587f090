// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/attachment/Attachment>

namespace osgTrilinear
{

Attachment::Attachment() : _driver(new UpdateAttachment)
{
    // The update visitor only enters nodes that ask for it: the driver runs there.
    setNumChildrenRequiringUpdateTraversal(getNumChildrenRequiringUpdateTraversal() + 1);
}

Attachment::Attachment(const Attachment& node, const osg::CopyOp& copyop)
    : DeformationGrid(node, copyop), _driver(new UpdateAttachment(*node._driver, copyop))
{
    setNumChildrenRequiringUpdateTraversal(getNumChildrenRequiringUpdateTraversal() + 1);
}

void Attachment::setAnchors(unsigned int columns, unsigned int rows,
                            const std::vector<osg::ref_ptr<Anchor>>& anchors)
{
    _driver->setAnchors(columns, rows, anchors);
    // Accepted (else warned and unchanged): the resolution now, as before the driver.
    const osg::Vec3i res = _driver->getLatticeResolution();
    if (_driver->getAnchors() == anchors && res != getResolution())
        setResolution(res);
}

void Attachment::traverse(osg::NodeVisitor& nv)
{
    if (nv.getVisitorType() == osg::NodeVisitor::UPDATE_VISITOR)
        _driver->refresh(*this, &nv);
    DeformationGrid::traverse(nv);
}

void Attachment::accept(osg::NodeVisitor& nv)
{
    if (nv.getVisitorType() == osg::NodeVisitor::CULL_VISITOR)
        _driver->checkLateHost(*this);
    DeformationGrid::accept(nv);
}

} // namespace osgTrilinear
