#version 130
// SPDX-License-Identifier: MIT
// osgTrilinear: the matrices an application's vertex shader sees below a non-linear deformation
// when the nodekit derives a program from it (the shader never calls osgTrilinear_deformVertex).
// The derived shader runs the application's main() twice per vertex:
//  1. the probe: every matrix is the identity, so gl_Position receives the object point the
//     shader transforms (skinned, morphed or displaced as the shader computes it);
//  2. the real pass: the model-view matrix is the whole deformation's local affine map at that
//     point (osgTrilinear_deformVertex() and its Jacobian), so that gl_ModelViewMatrix * v is
//     exactly the deformed eye point, with the projection and the normal matrix to match.
//     gl_Vertex is untouched (shaders use it as object coordinates for shading).
// The compiler drops what the probe computes beyond gl_Position (the second pass overwrites it).

uniform mat4 osgTrilinear_outerModelView;
// OSGTRILINEAR_NORMAL_METHOD: 1 DIRECT (default), 2 TANGENT_SPACE, 3 none (linear parts only).
#pragma import_defines(OSGTRILINEAR_NORMAL_METHOD)
#ifndef OSGTRILINEAR_NORMAL_METHOD
#define OSGTRILINEAR_NORMAL_METHOD 1
#endif

vec4 osgTrilinear_deformVertex(vec4 vertex, out mat3 jacobian);

// The probe: identity matrices, so that gl_Position is the object point the shader transforms.
void osgTrilinear_probeMatrices(out mat4 modelView, out mat4 projection, out mat4 modelViewProjection,
                                out mat3 normalMatrix)
{
    modelView = mat4(1.0);
    projection = mat4(1.0);
    modelViewProjection = mat4(1.0);
    normalMatrix = mat3(1.0);
}

// The cofactor matrix of J (det(J) J^-T): its columns are cross products of J's columns.
mat3 osgTrilinear_cofactor(mat3 J)
{
    return mat3(cross(J[1], J[2]), cross(J[2], J[0]), cross(J[0], J[1]));
}

void osgTrilinear_deformedMatrices(vec4 probe, out mat4 modelView, out mat4 projection,
                                   out mat4 modelViewProjection, out mat3 normalMatrix)
{
    vec4 v = vec4(probe.xyz / probe.w, 1.0);
    mat3 J;
    vec4 e = osgTrilinear_deformVertex(v, J);
    // The whole mapping's affine map at v: x -> e + J (x - v).
    modelView = mat4(vec4(J[0], 0.0), vec4(J[1], 0.0), vec4(J[2], 0.0), vec4(e.xyz / e.w - J * v.xyz, 1.0));
    projection = gl_ProjectionMatrix;
    modelViewProjection = gl_ProjectionMatrix * modelView;
    // Scaled so that without deformation (a rotation and a uniform scale) each method gives what
    // OpenGL's normal matrix (the inverse transpose) gives.
#if OSGTRILINEAR_NORMAL_METHOD == 2
    normalMatrix = osgTrilinear_cofactor(J) / determinant(J);
#elif OSGTRILINEAR_NORMAL_METHOD == 3
    mat3 L = mat3(osgTrilinear_outerModelView) * mat3(gl_ModelViewMatrix);
    normalMatrix = osgTrilinear_cofactor(L) / determinant(L);
#else
    normalMatrix = J / pow(abs(determinant(J)), 2.0 / 3.0);
#endif
}
