#version 130
// SPDX-License-Identifier: MIT
// osgTrilinear: the inner stage of a path nested below the outermost non-linear deformation: the
// local space of the innermost deformation mapped into the outermost one's local space.
// OSGTRILINEAR_INNER (set by the nodekit per path): 1 one trilinear transformation in uniforms
// (osgTrilinear_innerCuboid), 2 a grid in a texture of its own; undefined: no inner stage.
#pragma import_defines(OSGTRILINEAR_INNER)
#ifndef OSGTRILINEAR_INNER
#define OSGTRILINEAR_INNER 0
#endif

#if OSGTRILINEAR_INNER == 2
uniform sampler3D osgTrilinear_innerGrid;
uniform ivec3 osgTrilinear_inner_resolution;
uniform vec3 osgTrilinear_inner_domainMin;
uniform vec3 osgTrilinear_inner_domainScale;

vec3 osgTrilinear_evaluateCell(sampler3D grid, ivec3 resolution, vec3 s, vec3 scale, out mat3 J);

vec3 osgTrilinear_evaluateInner(vec3 x, out mat3 J)
{
    vec3 s = (x - osgTrilinear_inner_domainMin) * osgTrilinear_inner_domainScale;
    return osgTrilinear_evaluateCell(osgTrilinear_innerGrid, osgTrilinear_inner_resolution, s,
                                     osgTrilinear_inner_domainScale, J);
}
#else
// [0] domain minimum, [1] 1 / domain extent, [2..9] the polynomial's coefficients
// c_1, c_x, c_y, c_z, c_xy, c_xz, c_yz, c_xyz (design contract, section 1).
uniform vec3 osgTrilinear_innerCuboid[10];

vec3 osgTrilinear_evaluateInner(vec3 x, out mat3 J)
{
    vec3 scale = osgTrilinear_innerCuboid[1];
    vec3 u = (x - osgTrilinear_innerCuboid[0]) * scale;
    vec3 cx = osgTrilinear_innerCuboid[3], cy = osgTrilinear_innerCuboid[4];
    vec3 cz = osgTrilinear_innerCuboid[5], cxy = osgTrilinear_innerCuboid[6];
    vec3 cxz = osgTrilinear_innerCuboid[7], cyz = osgTrilinear_innerCuboid[8];
    vec3 cxyz = osgTrilinear_innerCuboid[9];
    J = mat3((cx + cxy * u.y + cxz * u.z + cxyz * (u.y * u.z)) * scale.x,
             (cy + cxy * u.x + cyz * u.z + cxyz * (u.x * u.z)) * scale.y,
             (cz + cxz * u.x + cyz * u.y + cxyz * (u.x * u.y)) * scale.z);
    return osgTrilinear_innerCuboid[2] + cx * u.x + cy * u.y + cz * u.z + cxy * (u.x * u.y) +
           cxz * (u.x * u.z) + cyz * (u.y * u.z) + cxyz * (u.x * u.y * u.z);
}
#endif
