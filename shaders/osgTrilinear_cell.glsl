#version 130
// SPDX-License-Identifier: MIT
// osgTrilinear: one cell of a grid stored in a float 3D texture (texel (i,j,k) = control point
// (i,j,k)), evaluated exactly (design contract, sections 1-3): eight texelFetch and the trilinear
// polynomial, extrapolating outside the domain with the boundary cell's polynomial. Both stages
// of a path use it: the outer grid (PRECISE mode) and a nested path's inner grid.

// s: lattice coordinates ((q - domain minimum) * cells per unit); scale: cells per unit.
// J receives the derivative with respect to the local point q.
vec3 osgTrilinear_evaluateCell(sampler3D grid, ivec3 resolution, vec3 s, vec3 scale, out mat3 J)
{
    // Clamp in float before the conversion: huge or NaN coordinates stay defined.
    vec3 f = clamp(floor(s), vec3(0.0), vec3(resolution - 1));
    ivec3 c = ivec3(f);
    vec3 t = s - f;

    vec3 p0 = texelFetch(grid, c, 0).xyz;
    vec3 p1 = texelFetch(grid, c + ivec3(1, 0, 0), 0).xyz;
    vec3 p2 = texelFetch(grid, c + ivec3(0, 1, 0), 0).xyz;
    vec3 p3 = texelFetch(grid, c + ivec3(1, 1, 0), 0).xyz;
    vec3 p4 = texelFetch(grid, c + ivec3(0, 0, 1), 0).xyz;
    vec3 p5 = texelFetch(grid, c + ivec3(1, 0, 1), 0).xyz;
    vec3 p6 = texelFetch(grid, c + ivec3(0, 1, 1), 0).xyz;
    vec3 p7 = texelFetch(grid, c + ivec3(1, 1, 1), 0).xyz;

    vec3 cx = p1 - p0;
    vec3 cy = p2 - p0;
    vec3 cz = p4 - p0;
    vec3 cxy = p3 - p2 - cx;
    vec3 cxz = p5 - p4 - cx;
    vec3 cyz = p6 - p4 - cy;
    vec3 cxyz = p7 - p6 - p5 + p4 - cxy;

    J = mat3((cx + cxy * t.y + cxz * t.z + cxyz * (t.y * t.z)) * scale.x,
             (cy + cxy * t.x + cyz * t.z + cxyz * (t.x * t.z)) * scale.y,
             (cz + cxz * t.x + cyz * t.y + cxyz * (t.x * t.y)) * scale.z);
    return p0 + cx * t.x + cy * t.y + cz * t.z + cxy * (t.x * t.y) + cxz * (t.x * t.z) +
           cyz * (t.y * t.z) + cxyz * (t.x * t.y * t.z);
}

// The four uniform cubic weights of a cell at t and their derivatives (design contract, section
// 3a): kind 1 Catmull-Rom, kind 2 cubic B-spline.
void osgTrilinear_cubicWeights(int kind, float t, out vec4 w, out vec4 d)
{
    float t2 = t * t;
    float t3 = t2 * t;
    if (kind == 1)
    {
        w = 0.5 * vec4(-t + 2.0 * t2 - t3, 2.0 - 5.0 * t2 + 3.0 * t3, t + 4.0 * t2 - 3.0 * t3,
                       t3 - t2);
        d = 0.5 * vec4(-1.0 + 4.0 * t - 3.0 * t2, -10.0 * t + 9.0 * t2, 1.0 + 8.0 * t - 9.0 * t2,
                       3.0 * t2 - 2.0 * t);
    }
    else
    {
        float s = 1.0 - t;
        w = vec4(s * s * s, 4.0 - 6.0 * t2 + 3.0 * t3, 1.0 + 3.0 * t + 3.0 * t2 - 3.0 * t3, t3) /
            6.0;
        d = vec4(-s * s, 3.0 * t2 - 4.0 * t, 1.0 + 2.0 * t - 3.0 * t2, t2) * 0.5;
    }
}

// One cell of a cubic grid stored with its ghost layer (texel c + a is tap a of cell c, a = 0..3
// per axis): the tensor product of 4x4x4 texelFetch, exact to float rounding, extrapolating with
// the boundary cell's cubic. Reduced along x first, the derivative sums beside the value ones.
vec3 osgTrilinear_evaluateCubicCell(sampler3D grid, ivec3 resolution, int kind, vec3 s, vec3 scale,
                                    out mat3 J)
{
    vec3 f = clamp(floor(s), vec3(0.0), vec3(resolution - 1));
    ivec3 c = ivec3(f);
    vec3 t = s - f;
    vec4 wx, wy, wz, dx, dy, dz;
    osgTrilinear_cubicWeights(kind, t.x, wx, dx);
    osgTrilinear_cubicWeights(kind, t.y, wy, dy);
    osgTrilinear_cubicWeights(kind, t.z, wz, dz);
    vec3 v = vec3(0.0), jx = vec3(0.0), jy = vec3(0.0), jz = vec3(0.0);
    for (int z = 0; z < 4; ++z)
    {
        vec3 pv = vec3(0.0), px = vec3(0.0), py = vec3(0.0);
        for (int y = 0; y < 4; ++y)
        {
            ivec3 b = c + ivec3(0, y, z);
            vec3 p0 = texelFetch(grid, b, 0).xyz;
            vec3 p1 = texelFetch(grid, b + ivec3(1, 0, 0), 0).xyz;
            vec3 p2 = texelFetch(grid, b + ivec3(2, 0, 0), 0).xyz;
            vec3 p3 = texelFetch(grid, b + ivec3(3, 0, 0), 0).xyz;
            vec3 a = wx.x * p0 + wx.y * p1 + wx.z * p2 + wx.w * p3;
            vec3 e = dx.x * p0 + dx.y * p1 + dx.z * p2 + dx.w * p3;
            pv += wy[y] * a;
            px += wy[y] * e;
            py += dy[y] * a;
        }
        v += wz[z] * pv;
        jx += wz[z] * px;
        jy += wz[z] * py;
        jz += dz[z] * pv;
    }
    J = mat3(jx * scale.x, jy * scale.y, jz * scale.z);
    return v;
}
