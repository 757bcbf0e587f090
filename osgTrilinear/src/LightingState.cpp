#include "LightingState.h"

#include <osg/Drawable>
#include <osg/LightModel>
#include <osg/Material>
#include <osg/NodeVisitor>
#include <osg/Program>

#include <algorithm>
#include <string>
#include <vector>

namespace osgTrilinear
{

namespace
{

const char* const LightDefines[8] = {
    "OSGTRILINEAR_LIGHT0", "OSGTRILINEAR_LIGHT1", "OSGTRILINEAR_LIGHT2", "OSGTRILINEAR_LIGHT3",
    "OSGTRILINEAR_LIGHT4", "OSGTRILINEAR_LIGHT5", "OSGTRILINEAR_LIGHT6", "OSGTRILINEAR_LIGHT7"};

const unsigned int OverrideBits = osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED;

// OSG leaves a define that is OFF out of the shader, and inherits defines like modes.
void setDefineFlag(osg::StateSet& ss, const char* name, bool on, unsigned int flags = 0)
{
    ss.setDefine(name, (on ? osg::StateAttribute::ON : osg::StateAttribute::OFF) |
                           (flags & OverrideBits));
}

int colorModeIndex(const osg::Material* material)
{
    if (!material)
        return 0;
    switch (material->getColorMode())
    {
    case osg::Material::AMBIENT_AND_DIFFUSE:
        return 1;
    case osg::Material::AMBIENT:
        return 2;
    case osg::Material::DIFFUSE:
        return 3;
    case osg::Material::EMISSION:
        return 4;
    case osg::Material::SPECULAR:
        return 5;
    default:
        return 0;
    }
}

bool overrides(unsigned int current, unsigned int incoming)
{
    return !((current & osg::StateAttribute::OVERRIDE) &&
             !(incoming & osg::StateAttribute::PROTECTED));
}

} // namespace

LightingState resolveLighting(const osgUtil::StateGraph* sg)
{
    thread_local std::vector<const osg::StateSet*> chain;
    chain.clear();
    for (; sg; sg = sg->_parent)
        if (sg->_stateset)
            chain.push_back(sg->_stateset);
    std::reverse(chain.begin(), chain.end());

    const osg::StateAttribute::GLMode modes[9] = {GL_LIGHTING, GL_LIGHT0, GL_LIGHT1,
                                                  GL_LIGHT2,   GL_LIGHT3, GL_LIGHT4,
                                                  GL_LIGHT5,   GL_LIGHT6, GL_LIGHT7};
    unsigned int values[9];
    std::fill(values, values + 9, osg::StateAttribute::OFF);
    const osg::Material* material = nullptr;
    unsigned int materialValue = osg::StateAttribute::OFF;
    const osg::LightModel* lightModel = nullptr;
    unsigned int lightModelValue = osg::StateAttribute::OFF;
    bool program = false;
    unsigned int programValue = osg::StateAttribute::OFF;
    for (const osg::StateSet* ss : chain)
    {
        for (int m = 0; m < 9; ++m)
        {
            const unsigned int v = ss->getMode(modes[m]);
            if (!(v & osg::StateAttribute::INHERIT) && overrides(values[m], v))
                values[m] = v;
        }
        if (const osg::StateSet::RefAttributePair* p =
                ss->getAttributePair(osg::StateAttribute::MATERIAL))
            if (overrides(materialValue, p->second))
            {
                material = static_cast<const osg::Material*>(p->first.get());
                materialValue = p->second;
            }
        if (const osg::StateSet::RefAttributePair* p =
                ss->getAttributePair(osg::StateAttribute::PROGRAM))
            if (overrides(programValue, p->second))
            {
                program = true; // a StateSet keeps only an attribute's OVERRIDE/PROTECTED bits
                programValue = p->second;
            }
        if (const osg::StateSet::RefAttributePair* p =
                ss->getAttributePair(osg::StateAttribute::LIGHTMODEL))
            if (overrides(lightModelValue, p->second))
            {
                lightModel = static_cast<const osg::LightModel*>(p->first.get());
                lightModelValue = p->second;
            }
    }
    LightingState l;
    l.enabled = (values[0] & osg::StateAttribute::ON) != 0;
    for (int i = 0; i < 8; ++i)
        if (values[i + 1] & osg::StateAttribute::ON)
            l.mask |= 1 << i;
    l.colorMode = colorModeIndex(material);
    l.program = program;
    if (lightModel)
    {
        l.localViewer = lightModel->getLocalViewer();
        l.twoSided = lightModel->getTwoSided();
        l.separateSpecular =
            lightModel->getColorControl() == osg::LightModel::SEPARATE_SPECULAR_COLOR;
    }
    return l;
}

namespace
{

class MirrorVisitor : public osg::NodeVisitor
{
public:
    MirrorVisitor() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}

    void apply(osg::Node& node) override
    {
        if (node.getStateSet())
            mirror(*node.getStateSet());
        traverse(node);
    }

    void apply(osg::Drawable& drawable) override
    {
        if (drawable.getStateSet())
            mirror(*drawable.getStateSet());
    }

private:
    static void mirror(osg::StateSet& ss)
    {
        const unsigned int lighting = ss.getMode(GL_LIGHTING);
        if (!(lighting & osg::StateAttribute::INHERIT))
            setDefineFlag(ss, "OSGTRILINEAR_LIGHTING", (lighting & osg::StateAttribute::ON) != 0,
                          lighting);
        for (int i = 0; i < 8; ++i)
        {
            const unsigned int v = ss.getMode(GL_LIGHT0 + i);
            if (!(v & osg::StateAttribute::INHERIT))
                setDefineFlag(ss, LightDefines[i], (v & osg::StateAttribute::ON) != 0, v);
        }
        if (const osg::StateSet::RefAttributePair* p =
                ss.getAttributePair(osg::StateAttribute::MATERIAL))
            setDefineValue(ss, "OSGTRILINEAR_COLOR_MODE",
                           colorModeIndex(static_cast<const osg::Material*>(p->first.get())),
                           p->second);
        if (const osg::StateSet::RefAttributePair* p =
                ss.getAttributePair(osg::StateAttribute::LIGHTMODEL))
        {
            const osg::LightModel* model = static_cast<const osg::LightModel*>(p->first.get());
            const bool separate =
                model->getColorControl() == osg::LightModel::SEPARATE_SPECULAR_COLOR;
            setDefineFlag(ss, "OSGTRILINEAR_LOCAL_VIEWER", model->getLocalViewer(), p->second);
            setDefineFlag(ss, "OSGTRILINEAR_TWO_SIDED", model->getTwoSided(), p->second);
            setDefineFlag(ss, "OSGTRILINEAR_SEPARATE_SPECULAR", separate, p->second);
            const unsigned int flags = p->second & OverrideBits;
            if (ss.getMode(GL_VERTEX_PROGRAM_TWO_SIDE) & osg::StateAttribute::INHERIT)
                ss.setMode(
                    GL_VERTEX_PROGRAM_TWO_SIDE,
                    (model->getTwoSided() ? osg::StateAttribute::ON : osg::StateAttribute::OFF) |
                        flags);
            if (ss.getMode(GL_COLOR_SUM) & osg::StateAttribute::INHERIT)
                ss.setMode(GL_COLOR_SUM,
                           (separate ? osg::StateAttribute::ON : osg::StateAttribute::OFF) | flags);
        }
    }
};

} // namespace

void setDefineValue(osg::StateSet& ss, const char* name, int value, unsigned int flags)
{
    flags &= OverrideBits;
    if (value)
        ss.setDefine(name, std::to_string(value), osg::StateAttribute::ON | flags);
    else
        ss.setDefine(name, osg::StateAttribute::OFF | flags);
}

void applyLightingDefines(osg::StateSet& ss, const LightingState& lighting)
{
    setDefineFlag(ss, "OSGTRILINEAR_LIGHTING", lighting.enabled);
    for (int i = 0; i < 8; ++i)
        setDefineFlag(ss, LightDefines[i], (lighting.mask & (1 << i)) != 0);
    setDefineValue(ss, "OSGTRILINEAR_COLOR_MODE", lighting.colorMode);
    setDefineFlag(ss, "OSGTRILINEAR_LOCAL_VIEWER", lighting.localViewer);
    setDefineFlag(ss, "OSGTRILINEAR_TWO_SIDED", lighting.twoSided);
    setDefineFlag(ss, "OSGTRILINEAR_SEPARATE_SPECULAR", lighting.separateSpecular);
    ss.setMode(GL_VERTEX_PROGRAM_TWO_SIDE,
               lighting.twoSided ? osg::StateAttribute::ON : osg::StateAttribute::OFF);
    ss.setMode(GL_COLOR_SUM,
               lighting.separateSpecular ? osg::StateAttribute::ON : osg::StateAttribute::OFF);
}

void mirrorLightingState(osg::Node& subgraph)
{
    MirrorVisitor visitor;
    subgraph.accept(visitor);
}

} // namespace osgTrilinear
