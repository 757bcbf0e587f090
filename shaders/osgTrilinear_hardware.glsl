#version 130
// osgTrilinear: HARDWARE evaluation of the composed grid, as in the paper: one filtered fetch
// of the control-point texture (LINEAR filtering). Real GPUs interpolate with few bits of
// weight precision, and the texture clamps outside the domain (no extrapolation). The Jacobian
// comes from three more fetches, a quarter of a cell apart.

uniform sampler3D osgTrilinear_grid;
uniform ivec3 osgTrilinear_resolution;
uniform vec3 osgTrilinear_domainMin;
uniform vec3 osgTrilinear_domainScale;

vec3 osgTrilinear_fetch(vec3 s)
{
    // Lattice coordinate s hits texel centres at (s + 0.5) / (n + 1).
    vec3 size = vec3(osgTrilinear_resolution + 1);
    return texture(osgTrilinear_grid, (s + 0.5) / size).xyz;
}

vec3 osgTrilinear_evaluate(vec3 q, out mat3 J)
{
    vec3 s = (q - osgTrilinear_domainMin) * osgTrilinear_domainScale;
    vec3 p = osgTrilinear_fetch(s);
    const float h = 0.25;
    vec3 hi = vec3(osgTrilinear_resolution);
    // One-sided differences that stay inside the lattice.
    vec3 dir = vec3(s.x + h <= hi.x ? h : -h, s.y + h <= hi.y ? h : -h, s.z + h <= hi.z ? h : -h);
    J = mat3((osgTrilinear_fetch(s + vec3(dir.x, 0.0, 0.0)) - p) / dir.x * osgTrilinear_domainScale.x,
             (osgTrilinear_fetch(s + vec3(0.0, dir.y, 0.0)) - p) / dir.y * osgTrilinear_domainScale.y,
             (osgTrilinear_fetch(s + vec3(0.0, 0.0, dir.z)) - p) / dir.z * osgTrilinear_domainScale.z);
    return p;
}
