// SPDX-License-Identifier: MIT
// Whether a lattice folds over (internal): reported once per node, counted in the statistics.
#pragma once

#include <osgTrilinear/math/Grid>

namespace osgTrilinear
{

/** The first control cell (x fastest) at one of whose corners the Jacobian determinant of the
 *  control lattice is zero or of the other sign than at corner 0 of cell (0, 0, 0); false when
 *  there is none. A lattice mirrored as a whole (every determinant negative) does not fold.
 *  For a trilinear grid these are the Jacobians of the mapping at the lattice points; for a
 *  cubic grid, those of its control net. */
bool findFold(const math::Grid& grid, math::IVec3& cell);

} // namespace osgTrilinear
