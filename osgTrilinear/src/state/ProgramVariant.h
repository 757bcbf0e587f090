// SPDX-License-Identifier: MIT
// The draw-time half of the nodekit's programs (the default programs and the programs derived
// from the application's): applying one again only when the defines select another of its
// variants.
#pragma once

#include <osg/Program>
#include <osg/State>

namespace osgTrilinear
{

/**
 * Whether the State's program object already is program's variant for the defines now in
 * effect (linked, nothing to link again): applying program again would select the same object.
 *
 * OSG 3.6's State::apply(StateSet) applies the current program again whenever its define map is
 * marked changed, and that mark stays once set (DefineMap::updateCurrentDefines() does not clear
 * it; the first context's GL_VENDOR define sets it at once); a StateSet with a define of its own
 * on a leaf (the nodekit's constant-colour define on a Geometry, an application's per-object
 * define) sets it again for each leaf. Each such apply rebuilds the current defines and the
 * program's define string, with allocations: per drawable, the greater part of the host's draw
 * cost below a deformation.
 *
 * The check reads the per-define marks a push or pop sets when it changes a define
 * (State::DefineStack::changed, which OSG itself never reads) and clears them: a marked define
 * the program imports must have the value the applied variant was built with. Where it is not
 * the current variant, apply it with applyVariant(), so that the marks count from there.
 */
bool isCurrentVariant(const osg::Program& program, osg::State& state);

/** Applies program as osg::Program::apply() does, with the State's current defines brought up to
 *  date and its changed mark cleared first (a later push or pop that changes a define marks it
 *  again), and the per-define marks isCurrentVariant() reads cleared after. */
void applyVariant(const osg::Program& program, osg::State& state);

} // namespace osgTrilinear
