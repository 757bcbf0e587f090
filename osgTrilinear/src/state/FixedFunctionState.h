// SPDX-License-Identifier: MIT
// The fixed-function vertex state that the default program cannot query (enables, colour
// material, light model, normal rescaling, texture units and TexGen, fog coordinates, point
// attenuation), as shader defines (internal).
#pragma once

#include <osg/Group>
#include <osg/Node>
#include <osg/StateSet>
#include <osg/TexGen>

#include <array>
#include <cstddef>

namespace osgTrilinear
{

/** The defines the default program imports, by index (the names are in FixedFunctionState.cpp).
 */
enum FixedFunctionDefine
{
    DEFINE_LIGHTING,
    DEFINE_LIGHT0, // ... DEFINE_LIGHT0 + 7
    DEFINE_COLOR_MODE = DEFINE_LIGHT0 + 8,
    DEFINE_LOCAL_VIEWER,
    DEFINE_TWO_SIDED,
    DEFINE_SEPARATE_SPECULAR,
    DEFINE_NORMALIZE,
    DEFINE_RESCALE_NORMAL,
    DEFINE_FOG_COORDINATE,
    DEFINE_POINT_ATTENUATION,
    DEFINE_TEXUNIT0,                                 // ... + 7: a texture target enabled on unit i
    DEFINE_TEXGEN_MODE0 = DEFINE_TEXUNIT0 + 8,       // ... + 7: TexGen mode 1..5 of unit i
    DEFINE_TEXGEN_COORDS0 = DEFINE_TEXGEN_MODE0 + 8, // ... + 7: GL_TEXTURE_GEN_S..Q bits
    FIXED_FUNCTION_DEFINE_COUNT = DEFINE_TEXGEN_COORDS0 + 8
};

/** Texture units whose coordinates the default program computes (the fixed pipeline's 0..7). */
const int FixedFunctionTextureUnits = 8;

/** One define: set or not by a StateSet, its value (0 is OFF) and OVERRIDE/PROTECTED bits. */
struct DefineValue
{
    bool set = false;
    int value = 0;
    unsigned int flags = 0;

    bool operator==(const DefineValue& o) const
    {
        return set == o.set && value == o.value && flags == o.flags;
    }
};

using FixedFunctionDefines = std::array<DefineValue, FIXED_FUNCTION_DEFINE_COUNT>;

/** The default program's number of a TexGen mode (1 OBJECT_LINEAR ... 5 NORMAL_MAP). */
int texGenModeIndex(const osg::TexGen& texGen);

/** The name of a define ("OSGTRILINEAR_LIGHT0", ...). */
const char* fixedFunctionDefineName(int index);

/** The defines that one StateSet's own modes and attributes imply (entries it leaves alone are
 *  not set). */
FixedFunctionDefines collectFixedFunctionDefines(const osg::StateSet& stateSet);

/** Folds a StateSet's defines below the resolved ones, with osg::State's OVERRIDE/PROTECTED
 *  rules. */
void inheritFixedFunctionDefines(FixedFunctionDefines& resolved, const FixedFunctionDefines& below);

/** Writes the defines on a StateSet (set ones ON with their value or OFF, others removed), with
 *  the GL modes that go with them (GL_VERTEX_PROGRAM_TWO_SIDE, GL_COLOR_SUM,
 *  GL_VERTEX_PROGRAM_POINT_SIZE) where the StateSet does not set those itself. */
void writeFixedFunctionDefines(osg::StateSet& stateSet, const FixedFunctionDefines& defines);

/** A cheap hash of the fixed-function state of every StateSet of a subgraph (modes, attributes
 *  and the attribute fields the defines depend on), to notice changes without a notification. */
std::size_t fixedFunctionStateSignature(osg::Node& subgraph);

/** As above; placed is set when the subgraph holds an osg::LOD, osg::Billboard or
 *  osg::AutoTransform (nodes placed during cull from the model-view matrix). */
std::size_t fixedFunctionStateSignature(osg::Node& subgraph, bool& placed);

/**
 * Keeps the defines of a deformation's subgraph in step with its StateSets: a signature of
 * their state is taken at every cull (a walk over the subgraph's nodes and StateSets, no GL), and
 * the defines are written again when it changes.
 */
class SubgraphStateWatch
{
public:
    using StateSetTest = bool (*)(const osg::StateSet&);

    /** concerns: what mayHoldPrograms() looks for in the subgraph's StateSets (none: it stays
     *  true). */
    explicit SubgraphStateWatch(StateSetTest concerns = nullptr) : _concerns(concerns) {}

    /** Mirrors the children's state when it changed since the last call (or after invalidate());
     *  returns whether it did. */
    bool update(osg::Group& deformationNode);

    /** Mirrors again at the next update(), whatever the signature says. */
    void invalidate() { _valid = false; }

    /** Whether the subgraph held, at the last update(), a node placed from the model-view
     *  matrix during cull (LOD, Billboard, AutoTransform). */
    bool hasPlacedNodes() const { return _placed; }

    /** Whether the subgraph held, at the last update(), a transform whose matrix follows the
     *  camera (an osg::AutoTransform, or a transform class of another library than osg's and
     *  the nodekit's, whose matrix may): below one, a nested deformation's inputs differ per
     *  view. */
    bool hasViewDependentTransforms() const { return _turning; }

    /** Whether the state graph the subgraph's cull makes may hold a StateSet that passes the
     *  concerns test (ProgramBinding::concerns(): what its walk after the cull looks for), as
     *  of the last update(): a StateSet of the subgraph passes it, or a node may push StateSets
     *  of its own during cull (a cull callback, an osg::Camera, a node class of another library
     *  than osg's and the nodekit's, e.g. an osgFX effect's passes). False: the walk would find
     *  nothing. */
    bool mayHoldPrograms() const { return _programs || !_concerns; }

private:
    StateSetTest _concerns;
    std::size_t _signature = 0;
    bool _valid = false;
    bool _placed = false;
    bool _turning = false;
    bool _programs = true;
};

} // namespace osgTrilinear
