#version 130
// osgTrilinear: PRECISE evaluation of the composed grid (DESIGN.md sections 1-3).
// Eight texelFetch of the cell's control points and the trilinear polynomial: exact to float
// rounding, extrapolating outside the domain with the boundary cell's polynomial.

uniform sampler3D osgTrilinear_grid;      // control points, texel (i,j,k) = point (i,j,k)
uniform ivec3 osgTrilinear_resolution;    // cells per axis
uniform vec3 osgTrilinear_domainMin;      // domain box minimum (grid-local space)
uniform vec3 osgTrilinear_domainScale;    // cells per local unit: resolution / domain extent

// The grid at local point q; J receives d(result)/dq.
vec3 osgTrilinear_evaluate(vec3 q, out mat3 J)
{
    vec3 s = (q - osgTrilinear_domainMin) * osgTrilinear_domainScale;
    // Clamp in float before the conversion: huge or NaN coordinates stay defined.
    vec3 f = clamp(floor(s), vec3(0.0), vec3(osgTrilinear_resolution - 1));
    ivec3 c = ivec3(f);
    vec3 t = s - f;

    vec3 p0 = texelFetch(osgTrilinear_grid, c, 0).xyz;
    vec3 p1 = texelFetch(osgTrilinear_grid, c + ivec3(1, 0, 0), 0).xyz;
    vec3 p2 = texelFetch(osgTrilinear_grid, c + ivec3(0, 1, 0), 0).xyz;
    vec3 p3 = texelFetch(osgTrilinear_grid, c + ivec3(1, 1, 0), 0).xyz;
    vec3 p4 = texelFetch(osgTrilinear_grid, c + ivec3(0, 0, 1), 0).xyz;
    vec3 p5 = texelFetch(osgTrilinear_grid, c + ivec3(1, 0, 1), 0).xyz;
    vec3 p6 = texelFetch(osgTrilinear_grid, c + ivec3(0, 1, 1), 0).xyz;
    vec3 p7 = texelFetch(osgTrilinear_grid, c + ivec3(1, 1, 1), 0).xyz;

    vec3 cx = p1 - p0;
    vec3 cy = p2 - p0;
    vec3 cz = p4 - p0;
    vec3 cxy = p3 - p2 - cx;
    vec3 cxz = p5 - p4 - cx;
    vec3 cyz = p6 - p4 - cy;
    vec3 cxyz = p7 - p6 - p5 + p4 - cxy;

    J = mat3((cx + cxy * t.y + cxz * t.z + cxyz * (t.y * t.z)) * osgTrilinear_domainScale.x,
             (cy + cxy * t.x + cyz * t.z + cxyz * (t.x * t.z)) * osgTrilinear_domainScale.y,
             (cz + cxz * t.x + cyz * t.y + cxyz * (t.x * t.y)) * osgTrilinear_domainScale.z);
    return p0 + cx * t.x + cy * t.y + cz * t.z + cxy * (t.x * t.y) + cxz * (t.x * t.z) +
           cyz * (t.y * t.z) + cxyz * (t.x * t.y * t.z);
}
