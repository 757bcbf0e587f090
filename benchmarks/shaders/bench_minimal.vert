#version 130
// SPDX-License-Identifier: MIT
// Eight texelFetch and the trilinear polynomial, position only: nothing else.
uniform sampler3D bench_grid;
uniform ivec3 bench_resolution;
uniform vec3 bench_domainMin;
uniform vec3 bench_domainScale;
uniform mat4 bench_outerModelViewProjection;

void main()
{
    vec3 q = (gl_ModelViewMatrix * gl_Vertex).xyz;
    vec3 s = (q - bench_domainMin) * bench_domainScale;
    vec3 f = clamp(floor(s), vec3(0.0), vec3(bench_resolution - 1));
    ivec3 c = ivec3(f);
    vec3 t = s - f;
    vec3 p0 = texelFetch(bench_grid, c, 0).xyz;
    vec3 p1 = texelFetch(bench_grid, c + ivec3(1, 0, 0), 0).xyz;
    vec3 p2 = texelFetch(bench_grid, c + ivec3(0, 1, 0), 0).xyz;
    vec3 p3 = texelFetch(bench_grid, c + ivec3(1, 1, 0), 0).xyz;
    vec3 p4 = texelFetch(bench_grid, c + ivec3(0, 0, 1), 0).xyz;
    vec3 p5 = texelFetch(bench_grid, c + ivec3(1, 0, 1), 0).xyz;
    vec3 p6 = texelFetch(bench_grid, c + ivec3(0, 1, 1), 0).xyz;
    vec3 p7 = texelFetch(bench_grid, c + ivec3(1, 1, 1), 0).xyz;
    vec3 cx = p1 - p0;
    vec3 cy = p2 - p0;
    vec3 cz = p4 - p0;
    vec3 cxy = p3 - p2 - cx;
    vec3 cxz = p5 - p4 - cx;
    vec3 cyz = p6 - p4 - cy;
    vec3 cxyz = p7 - p6 - p5 + p4 - cxy;
    vec3 p = p0 + cx * t.x + cy * t.y + cz * t.z + cxy * (t.x * t.y) + cxz * (t.x * t.z) +
             cyz * (t.y * t.z) + cxyz * (t.x * t.y * t.z);
    gl_Position = bench_outerModelViewProjection * vec4(p, 1.0);
}
