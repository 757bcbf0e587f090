// SPDX-License-Identifier: MIT
#include "cull/PositionalState.h"

#include <osgTrilinear/Convert>

#include "cull/DeformedSpace.h"
#include "state/FixedFunctionState.h"

#include <osg/Light>
#include <osg/TexGen>
#include <osgUtil/CullVisitor>
#include <osgUtil/RenderStage>

namespace osgTrilinear
{

namespace
{

// A matrix that maps a light's frame into the outermost deformation's local space: placed by a
// nested deformation's inner stage, waiting for the outermost one's grid and model-view matrix.
class OuterSpaceMatrix : public osg::RefMatrix
{
public:
    explicit OuterSpaceMatrix(const osg::Matrixd& m) : osg::RefMatrix(m) {}
};

// The point of an attribute's frame that the deformation's local map is taken at.
osg::Vec3d anchorOf(const osg::StateAttribute& attribute)
{
    if (const osg::Light* light = dynamic_cast<const osg::Light*>(&attribute))
    {
        const osg::Vec4& p = light->getPosition();
        if (p.w() != 0.0f)
            return osg::Vec3d(p.x(), p.y(), p.z()) / p.w();
    }
    return osg::Vec3d();
}

} // namespace

PositionalStateMark markPositionalState(osgUtil::CullVisitor& cv)
{
    PositionalStateMark mark;
    mark.stage = cv.getCurrentRenderStage();
    if (mark.stage)
        mark.first = mark.stage->getPositionalStateContainer()->getAttrMatrixList().size();
    return mark;
}

void deformPositionalState(const PositionalStateMark& mark, osgUtil::CullVisitor& cv,
                           const math::Grid& grid, bool outermost,
                           const osg::Matrixd& outerModelView, const osg::Vec3d& domainOrigin)
{
    if (!mark.stage || mark.stage != cv.getCurrentRenderStage())
        return; // a camera below started another stage; its state stays as it is
    osgUtil::PositionalStateContainer::AttrMatrixList& list =
        mark.stage->getPositionalStateContainer()->getAttrMatrixList();
    const osg::Matrixd fromOrigin = osg::Matrixd::translate(domainOrigin);
    for (std::size_t i = mark.first; i < list.size(); ++i)
    {
        osg::ref_ptr<osg::RefMatrix>& matrix = list[i].second;
        if (!matrix || !list[i].first)
            continue; // ABSOLUTE_RF: already in eye space
        const bool inOuterSpace = dynamic_cast<OuterSpaceMatrix*>(matrix.get()) != nullptr;
        if (inOuterSpace && !outermost)
            continue; // placed by a deeper nested deformation already
        // The node's local space: the cull pushed the translation to its domain origin.
        const osg::Matrixd local = inOuterSpace ? osg::Matrixd(*matrix) : *matrix * fromOrigin;
        const osg::Vec3d q = anchorOf(*list[i].first) * local;
        const osg::Matrixd placed = local * localAffineMap(grid, q);
        if (outermost)
            matrix = new osg::RefMatrix(placed * outerModelView);
        else
            matrix = new OuterSpaceMatrix(placed);
    }
}

namespace
{

bool reachingTexGen(const osgUtil::StateGraph* sg, unsigned int unit)
{
    for (; sg; sg = sg->_parent)
        if (sg->getStateSet() &&
            sg->getStateSet()->getTextureAttribute(unit, osg::StateAttribute::TEXGEN))
            return true;
    return false;
}

} // namespace

void defineTexGenNodeModes(osgUtil::CullVisitor& cv, const osgUtil::StateGraph* reaching,
                           osg::StateSet& stateSet)
{
    osgUtil::RenderStage* stage = cv.getCurrentRenderStage();
    if (!stage)
        return;
    const osgUtil::PositionalStateContainer::TexUnitAttrMatrixListMap& units =
        stage->getPositionalStateContainer()->getTexUnitAttrMatrixListMap();
    for (unsigned int u = 0; u < unsigned(FixedFunctionTextureUnits); ++u)
    {
        const osg::TexGen* texGen = nullptr;
        const auto it = units.find(u);
        if (it != units.end())
            for (const auto& entry : it->second)
                if (const osg::TexGen* t = dynamic_cast<const osg::TexGen*>(entry.first.get()))
                    texGen = t; // the last one applied wins
        const char* name = fixedFunctionDefineName(DEFINE_TEXGEN_MODE0 + int(u));
        const osg::StateSet::DefinePair* current = stateSet.getDefinePair(name);
        // (EYE_LINEAR is what the program takes where no mode is defined.)
        if (!texGen || texGen->getMode() == osg::TexGen::EYE_LINEAR || reachingTexGen(reaching, u))
        {
            if (current)
                stateSet.removeDefine(name);
            continue;
        }
        const std::string value = std::to_string(texGenModeIndex(*texGen));
        if (!current || current->first != value)
            stateSet.setDefine(name, value);
    }
}

} // namespace osgTrilinear
