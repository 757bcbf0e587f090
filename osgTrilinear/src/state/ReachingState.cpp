// SPDX-License-Identifier: MIT
#include "state/ReachingState.h"

#include <algorithm>
#include <string>
#include <vector>

namespace osgTrilinear
{

namespace
{

const unsigned int OverrideBits = osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED;

bool overrides(unsigned int current, unsigned int incoming)
{
    return !((current & osg::StateAttribute::OVERRIDE) &&
             !(incoming & osg::StateAttribute::PROTECTED));
}

} // namespace

ReachingState resolveReachingState(const osgUtil::StateGraph* sg)
{
    thread_local std::vector<const osg::StateSet*> chain;
    chain.clear();
    for (; sg; sg = sg->_parent)
        if (sg->_stateset)
            chain.push_back(sg->_stateset);
    std::reverse(chain.begin(), chain.end());

    ReachingState l;
    unsigned int programValue = osg::StateAttribute::OFF;
    for (const osg::StateSet* ss : chain)
    {
        inheritFixedFunctionDefines(l.defines, collectFixedFunctionDefines(*ss));
        if (const osg::StateSet::RefAttributePair* p =
                ss->getAttributePair(osg::StateAttribute::PROGRAM))
            if (overrides(programValue, p->second))
            {
                l.program = true; // a StateSet keeps only an attribute's OVERRIDE/PROTECTED bits
                programValue = p->second;
            }
    }
    // Everything explicit on the StateSet pushed at the deformation: what the chain leaves unset
    // is the GL default (off).
    for (DefineValue& d : l.defines)
        d.set = true;
    return l;
}

void setDefineValue(osg::StateSet& ss, const char* name, int value, unsigned int flags)
{
    flags &= OverrideBits;
    if (value)
        ss.setDefine(name, std::to_string(value), osg::StateAttribute::ON | flags);
    else
        ss.setDefine(name, osg::StateAttribute::OFF | flags);
}

void applyReachingStateDefines(osg::StateSet& ss, const ReachingState& state)
{
    writeFixedFunctionDefines(ss, state.defines);
}

} // namespace osgTrilinear
