#version 130
// SPDX-License-Identifier: MIT
// One filtered fetch (the paper's way, the HARDWARE mode's): the texture unit's trilinear
// filter does the interpolation, inside the domain only.
uniform sampler3D bench_grid;
uniform ivec3 bench_resolution;
uniform vec3 bench_domainMin;
uniform vec3 bench_domainScale;
uniform mat4 bench_outerModelViewProjection;

void main()
{
    vec3 q = (gl_ModelViewMatrix * gl_Vertex).xyz;
    vec3 s = (q - bench_domainMin) * bench_domainScale;
    vec3 p = texture(bench_grid, (s + 0.5) / vec3(bench_resolution + 1)).xyz;
    gl_Position = bench_outerModelViewProjection * vec4(p, 1.0);
}
