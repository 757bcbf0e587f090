#version 130
// osgTrilinear: PRECISE evaluation of the outer stage (the outermost non-linear deformation's
// grid): exact to float rounding, extrapolating outside the domain (osgTrilinear_cell.glsl).

uniform sampler3D osgTrilinear_grid;      // control points, texel (i,j,k) = point (i,j,k)
uniform ivec3 osgTrilinear_resolution;    // cells per axis
uniform vec3 osgTrilinear_domainMin;      // domain box minimum (grid-local space)
uniform vec3 osgTrilinear_domainScale;    // cells per local unit: resolution / domain extent

vec3 osgTrilinear_evaluateCell(sampler3D grid, ivec3 resolution, vec3 s, vec3 scale, out mat3 J);

// The grid at local point q; J receives d(result)/dq.
vec3 osgTrilinear_evaluate(vec3 q, out mat3 J)
{
    vec3 s = (q - osgTrilinear_domainMin) * osgTrilinear_domainScale;
    return osgTrilinear_evaluateCell(osgTrilinear_grid, osgTrilinear_resolution, s,
                                     osgTrilinear_domainScale, J);
}
