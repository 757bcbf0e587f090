#version 130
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
