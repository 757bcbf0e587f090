#version 130
// osgTrilinear: the matrices an application's vertex shader sees below a non-linear deformation
// when the nodekit derives a program from it (the shader never calls osgTrilinear_deformVertex).
// The derived shader runs the application's main() twice per vertex:
//  1. the probe: gl_ModelViewMatrix is the inner matrix (the linear transforms below the innermost
//     deformation), the projection the identity, so gl_Position receives the point the shader
//     transforms (skinned, morphed or displaced as the shader computes it) in the grid's space;
//  2. the real pass: every matrix is the deformation's local affine map at that point, so that
//     gl_ModelViewMatrix * v is exactly the deformed eye point, with the projection and the normal
//     matrix to match. gl_Vertex is untouched (shaders use it as object coordinates for shading).
// The compiler drops what the probe computes beyond gl_Position (the second pass overwrites it).

uniform mat4 osgTrilinear_outerModelView;
// OSGTRILINEAR_NORMAL_METHOD: 1 DIRECT (default), 2 TANGENT_SPACE, 3 none (linear parts only).
#pragma import_defines(OSGTRILINEAR_NORMAL_METHOD)
#ifndef OSGTRILINEAR_NORMAL_METHOD
#define OSGTRILINEAR_NORMAL_METHOD 1
#endif

vec3 osgTrilinear_evaluate(vec3 q, out mat3 J);

void osgTrilinear_probeMatrices(out mat4 modelView, out mat4 projection, out mat4 modelViewProjection,
                                out mat3 normalMatrix)
{
    modelView = gl_ModelViewMatrix;
    projection = mat4(1.0);
    modelViewProjection = gl_ModelViewMatrix;
    normalMatrix = gl_NormalMatrix;
}

// The cofactor matrix of J (det(J) J^-T): its columns are cross products of J's columns.
mat3 osgTrilinear_cofactor(mat3 J)
{
    return mat3(cross(J[1], J[2]), cross(J[2], J[0]), cross(J[0], J[1]));
}

void osgTrilinear_deformedMatrices(vec4 probe, out mat4 modelView, out mat4 projection,
                                   out mat4 modelViewProjection, out mat3 normalMatrix)
{
    vec3 q = probe.xyz / probe.w;
    mat3 Jg;
    vec3 g = osgTrilinear_evaluate(q, Jg);
    // The grid's affine map at q: x -> g + Jg (x - q).
    mat4 local = mat4(vec4(Jg[0], 0.0), vec4(Jg[1], 0.0), vec4(Jg[2], 0.0), vec4(g - Jg * q, 1.0));
    modelView = osgTrilinear_outerModelView * local * gl_ModelViewMatrix;
    projection = gl_ProjectionMatrix;
    modelViewProjection = gl_ProjectionMatrix * modelView;
    // Scaled so that without deformation (a rotation and a uniform scale) each method gives what
    // OpenGL's normal matrix (the inverse transpose) gives.
#if OSGTRILINEAR_NORMAL_METHOD == 2
    mat3 J = mat3(modelView);
    normalMatrix = osgTrilinear_cofactor(J) / determinant(J);
#elif OSGTRILINEAR_NORMAL_METHOD == 3
    mat3 L = mat3(osgTrilinear_outerModelView) * mat3(gl_ModelViewMatrix);
    normalMatrix = osgTrilinear_cofactor(L) / determinant(L);
#else
    mat3 J = mat3(modelView);
    normalMatrix = J / pow(abs(determinant(J)), 2.0 / 3.0);
#endif
}
