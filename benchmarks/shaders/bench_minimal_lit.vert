#version 130
// SPDX-License-Identifier: MIT
// The least a lit trilinear deformation can do for this scene (the frame benchmark's one
// directional light, one material, non-local viewer): eight texelFetch, the polynomial and its
// Jacobian, the normal J n, one light's ambient, diffuse and specular terms. What the default
// program's lit variant is measured against.
uniform sampler3D bench_grid;
uniform ivec3 bench_resolution;
uniform vec3 bench_domainMin;
uniform vec3 bench_domainScale;
uniform mat4 bench_outerModelViewProjection;
uniform mat4 bench_outerModelView;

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
    mat3 J = mat3((cx + cxy * t.y + cxz * t.z + cxyz * (t.y * t.z)) * bench_domainScale.x,
                  (cy + cxy * t.x + cyz * t.z + cxyz * (t.x * t.z)) * bench_domainScale.y,
                  (cz + cxz * t.x + cyz * t.y + cxyz * (t.x * t.y)) * bench_domainScale.z);
    gl_Position = bench_outerModelViewProjection * vec4(p, 1.0);

    vec3 n = normalize(mat3(bench_outerModelView) * (J * (mat3(gl_ModelViewMatrix) * gl_Normal)));
    vec3 L = normalize(gl_LightSource[0].position.xyz);
    float nDotL = max(dot(n, L), 0.0);
    vec4 color = gl_FrontMaterial.emission + gl_FrontMaterial.ambient * gl_LightModel.ambient +
                 gl_FrontMaterial.ambient * gl_LightSource[0].ambient +
                 nDotL * gl_FrontMaterial.diffuse * gl_LightSource[0].diffuse;
    if (nDotL > 0.0)
        color += pow(max(dot(n, normalize(L + vec3(0.0, 0.0, 1.0))), 0.0), gl_FrontMaterial.shininess) *
                 gl_FrontMaterial.specular * gl_LightSource[0].specular;
    gl_FrontColor = vec4(clamp(color.rgb, 0.0, 1.0), gl_FrontMaterial.diffuse.a);
}
