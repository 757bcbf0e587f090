#version 130
// SPDX-License-Identifier: MIT
// osgTrilinear: HARDWARE evaluation of the composed grid, as in the paper: one filtered fetch
// of the control-point texture (LINEAR filtering). Real GPUs interpolate with few bits of
// weight precision, and the texture clamps outside the domain (no extrapolation). The Jacobian
// comes from three more fetches, a quarter of a cell apart.
// A cubic B-spline grid (osgTrilinear_interpolation 2, stored with its ghost layer) is evaluated
// with eight filtered fetches (third-order texture filtering, Sigg and Hadwiger, GPU Gems 2
// ch. 20): along each axis the four positive weights pair up, w0 + w1 and w2 + w3, and one
// linear fetch placed between the two texels of a pair returns their weighted sum. Its Jacobian
// uses the same trick on the derivative weights (d0, d1 <= 0 <= d2, d3 on [0, 1]), eight fetches
// per axis. Outside the domain the lattice coordinate is clamped, as for trilinear grids here.
// Catmull-Rom has weights of both signs and takes the exact texelFetch path.

uniform sampler3D osgTrilinear_grid;
uniform ivec3 osgTrilinear_resolution;
uniform vec3 osgTrilinear_domainMin;
uniform vec3 osgTrilinear_domainScale;
uniform int osgTrilinear_interpolation; // 0 trilinear, 1 Catmull-Rom, 2 cubic B-spline

// OSGTRILINEAR_INTERPOLATION: the same as a define (osgTrilinear_precise.glsl says why).
#pragma import_defines(OSGTRILINEAR_INTERPOLATION)
#ifdef OSGTRILINEAR_INTERPOLATION
#define osgTrilinear_kind OSGTRILINEAR_INTERPOLATION
#else
#define osgTrilinear_kind osgTrilinear_interpolation
#endif

void osgTrilinear_cubicWeights(int kind, float t, out vec4 w, out vec4 d);
vec3 osgTrilinear_evaluateCubicCell(sampler3D grid, ivec3 resolution, int kind, vec3 s, vec3 scale,
                                    out mat3 J);

vec3 osgTrilinear_fetch(vec3 s)
{
    // Lattice coordinate s hits texel centres at (s + 0.5) / (n + 1).
    vec3 size = vec3(osgTrilinear_resolution + 1);
    return texture(osgTrilinear_grid, (s + 0.5) / size).xyz;
}

// Sum over the eight corners of (g.x or g.y per axis) * the filtered fetch at (h per axis); h in
// texel units of the ghost-extended texture (texel centres at integers).
vec3 osgTrilinear_fetch8(vec2 gx, vec2 hx, vec2 gy, vec2 hy, vec2 gz, vec2 hz)
{
    vec3 size = vec3(osgTrilinear_resolution + 3);
    vec3 r = vec3(0.0);
    for (int c = 0; c < 2; ++c)
        for (int b = 0; b < 2; ++b)
        {
            vec3 row = gx.x * texture(osgTrilinear_grid, (vec3(hx.x, hy[b], hz[c]) + 0.5) / size).xyz +
                       gx.y * texture(osgTrilinear_grid, (vec3(hx.y, hy[b], hz[c]) + 0.5) / size).xyz;
            r += gy[b] * gz[c] * row;
        }
    return r;
}

// Per axis: the pair weights and fetch positions of the values (g, h) and the derivatives
// (gd, hd) of cell c at t.
void osgTrilinear_pairs(float c, float t, out vec2 g, out vec2 h, out vec2 gd, out vec2 hd)
{
    vec4 w, d;
    osgTrilinear_cubicWeights(2, t, w, d);
    g = vec2(w.x + w.y, w.z + w.w);
    h = vec2(c + w.y / g.x, c + 2.0 + w.w / g.y);
    gd = vec2(d.x + d.y, d.z + d.w); // never zero on [0, 1]
    hd = vec2(c + d.y / gd.x, c + 2.0 + d.w / gd.y);
}

vec3 osgTrilinear_evaluateBSpline(vec3 s, out mat3 J)
{
    vec3 n = vec3(osgTrilinear_resolution);
    s = clamp(s, vec3(0.0), n);
    vec3 f = min(floor(s), n - 1.0);
    vec3 t = s - f;
    vec2 gx, hx, gdx, hdx, gy, hy, gdy, hdy, gz, hz, gdz, hdz;
    osgTrilinear_pairs(f.x, t.x, gx, hx, gdx, hdx);
    osgTrilinear_pairs(f.y, t.y, gy, hy, gdy, hdy);
    osgTrilinear_pairs(f.z, t.z, gz, hz, gdz, hdz);
    vec3 scale = osgTrilinear_domainScale;
    J = mat3(osgTrilinear_fetch8(gdx, hdx, gy, hy, gz, hz) * scale.x,
             osgTrilinear_fetch8(gx, hx, gdy, hdy, gz, hz) * scale.y,
             osgTrilinear_fetch8(gx, hx, gy, hy, gdz, hdz) * scale.z);
    return osgTrilinear_fetch8(gx, hx, gy, hy, gz, hz);
}

vec3 osgTrilinear_evaluate(vec3 q, out mat3 J)
{
    vec3 s = (q - osgTrilinear_domainMin) * osgTrilinear_domainScale;
    if (osgTrilinear_kind == 2)
        return osgTrilinear_evaluateBSpline(s, J);
    if (osgTrilinear_kind == 1)
        return osgTrilinear_evaluateCubicCell(osgTrilinear_grid, osgTrilinear_resolution, 1, s,
                                              osgTrilinear_domainScale, J);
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
