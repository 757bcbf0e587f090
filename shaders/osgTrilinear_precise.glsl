#version 130
// SPDX-License-Identifier: MIT
// osgTrilinear: PRECISE evaluation of the outer stage (the outermost non-linear deformation's
// grid): exact to float rounding, extrapolating outside the domain (osgTrilinear_cell.glsl).
// A cubic grid (osgTrilinear_interpolation 1 or 2) takes its 4x4x4 neighbourhood.

uniform sampler3D osgTrilinear_grid;      // control points, texel (i,j,k) = point (i,j,k)
uniform ivec3 osgTrilinear_resolution;    // cells per axis
uniform vec3 osgTrilinear_domainMin;      // domain box minimum (grid-local space)
uniform vec3 osgTrilinear_domainScale;    // cells per local unit: resolution / domain extent
uniform int osgTrilinear_interpolation;   // 0 trilinear, 1 Catmull-Rom, 2 cubic B-spline

// OSGTRILINEAR_INTERPOLATION: the same value as a define, set by the nodekit beside the grid's
// uniforms, so that a program draws only its grid's interpolation: a branch on a uniform costs
// both sides where the shader runs as SIMD lanes under masks (llvmpipe: the 64 texelFetch of the
// cubic cell for every trilinear vertex). Without it the uniform chooses.
#pragma import_defines(OSGTRILINEAR_INTERPOLATION)
#ifdef OSGTRILINEAR_INTERPOLATION
#define osgTrilinear_kind OSGTRILINEAR_INTERPOLATION
#else
#define osgTrilinear_kind osgTrilinear_interpolation
#endif

vec3 osgTrilinear_evaluateCell(sampler3D grid, ivec3 resolution, vec3 s, vec3 scale, out mat3 J);
vec3 osgTrilinear_evaluateCubicCell(sampler3D grid, ivec3 resolution, int kind, vec3 s, vec3 scale,
                                    out mat3 J);

// The grid at local point q; J receives d(result)/dq.
vec3 osgTrilinear_evaluate(vec3 q, out mat3 J)
{
    vec3 s = (q - osgTrilinear_domainMin) * osgTrilinear_domainScale;
    if (osgTrilinear_kind != 0)
        return osgTrilinear_evaluateCubicCell(osgTrilinear_grid, osgTrilinear_resolution,
                                              osgTrilinear_kind, s, osgTrilinear_domainScale, J);
    return osgTrilinear_evaluateCell(osgTrilinear_grid, osgTrilinear_resolution, s,
                                     osgTrilinear_domainScale, J);
}
