#version 130
// SPDX-License-Identifier: MIT
// osgTrilinear: the default program's vertex shader, used where the scene has no program of
// its own: deform, then do what the fixed pipeline's vertex stage does (normals, lighting,
// texture coordinates, fog coordinate, point size). The fixed-function fragment stage stays
// (texture environments, colour sum, fog), since the program has no fragment shader.

vec4 osgTrilinear_deformVertexStages(vec4 vertex, out mat3 stages);
vec3 osgTrilinear_deformNormal(vec3 normal, mat3 jacobian);
void osgTrilinear_light(vec3 ecPos, vec3 n, vec4 vertexColor, gl_MaterialParameters mp, out vec4 primary,
                        out vec4 secondary);
void osgTrilinear_texCoords(vec4 vertex, vec4 ec, vec3 n);

// OSGTRILINEAR_TWO_SIDED: osg::LightModel two-sided, light the back faces too.
// OSGTRILINEAR_NORMALIZE, OSGTRILINEAR_RESCALE_NORMAL: GL_NORMALIZE, GL_RESCALE_NORMAL on.
// OSGTRILINEAR_FOG_COORDINATE: osg::Fog takes the fog coordinate array (GL_FOG_COORDINATE).
// OSGTRILINEAR_POINT_ATTENUATION: osg::Point with distance attenuation (the nodekit enables
// GL_VERTEX_PROGRAM_POINT_SIZE with it).
#pragma import_defines(OSGTRILINEAR_TWO_SIDED, OSGTRILINEAR_NORMALIZE, OSGTRILINEAR_RESCALE_NORMAL, OSGTRILINEAR_FOG_COORDINATE, OSGTRILINEAR_POINT_ATTENUATION, OSGTRILINEAR_NORMAL_METHOD, OSGTRILINEAR_DEFORM)

// The model-view matrix of the outermost deformation (osgTrilinear_deform.glsl).
uniform mat4 osgTrilinear_outerModelView;

// The linear parts of the mapping: A, the model-view matrix above the outermost deformation,
// and B, the inner model-view matrix (gl_NormalMatrix = B^-T); the grid's Jacobian G sits between
// them, J = A G B. cof(M) = det(M) M^-T, by columns.
mat3 osgTrilinear_cofactor(mat3 m)
{
    return mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
}

// The eye normal as the fixed pipeline has it. Its direction follows the node's normal method,
// with the linear parts treated as the fixed pipeline's normal matrix treats them, by their
// inverse transposes (non-uniformly scaled parts of a robot): for DIRECT, A^-T G B^-T n, which is
// A^-T A^-1 J B^-1 B^-T n ~ cof(A) cof(A)^T J (N^T N n) with N = gl_NormalMatrix = B^-T (the
// scale does not matter before a normalisation); TANGENT_SPACE (cof(J) = cof(A) cof(G) cof(B))
// and no deformation agree with the normal matrix already. Its length is that of the linear parts'
// normal matrix (AB)^-T applied to the normal (the deformation itself keeps normals unit, DESIGN
// section 5), unless GL_NORMALIZE makes it unit or GL_RESCALE_NORMAL divides by the normal
// matrix's scale (OpenGL 2.1, section 2.11.3).
//
// G: the grid stages' Jacobian (J = A G B). Deformed with DIRECT, A^-T G B^-T n is
// cof(A) G (N n) / det(A), three matrix-vector products as the fixed pipeline's one; the other
// cases take the whole J.
vec3 osgTrilinear_fixedNormal(vec3 normal, mat3 G)
{
    mat3 A = mat3(osgTrilinear_outerModelView);
    mat3 cofA = osgTrilinear_cofactor(A);
    vec3 Nn = gl_NormalMatrix * normal;
#if defined(OSGTRILINEAR_DEFORM) && (!defined(OSGTRILINEAR_NORMAL_METHOD) || OSGTRILINEAR_NORMAL_METHOD == 1)
    vec3 m = cofA * (G * Nn);
    float lm = length(m);
    // A degenerate G gives the direction of a zero vector as deformNormal() does, (0, 0, 1).
    vec3 n = lm > 0.0 ? m * ((dot(A[0], cofA[0]) < 0.0 ? -1.0 : 1.0) / lm)
                      : normalize(cofA * (vec3(0.0, 0.0, 1.0) * cofA));
#else
#ifdef OSGTRILINEAR_DEFORM
    mat3 J = A * G * mat3(gl_ModelViewMatrix);
#else
    mat3 J = mat3(gl_ModelViewMatrix);
#endif
#if !defined(OSGTRILINEAR_NORMAL_METHOD) || OSGTRILINEAR_NORMAL_METHOD == 1
    vec3 n = osgTrilinear_deformNormal(transpose(gl_NormalMatrix) * Nn, J);
    n = normalize(cofA * (n * cofA)); // v * M = M^T v
#else
    vec3 n = osgTrilinear_deformNormal(normal, J);
#endif
#endif
#ifndef OSGTRILINEAR_NORMALIZE
    // (AB)^-T n = cof(A) N n / det(A).
    float len = length(cofA * Nn);
#ifdef OSGTRILINEAR_RESCALE_NORMAL
    // f = 1 / |third row of (AB)^-1| = |det A| / |cof(A) N e3|.
    float l2 = length(cofA * gl_NormalMatrix[2]);
    n *= l2 > 0.0 ? len / l2 : 1.0;
#else
    float det = abs(dot(A[0], cofA[0]));
    n *= det > 0.0 ? len / det : 1.0;
#endif
#endif
    return n;
}

void main()
{
    mat3 stages;
    vec4 ec = osgTrilinear_deformVertexStages(gl_Vertex, stages);
    vec3 n = osgTrilinear_fixedNormal(gl_Normal, stages);
    gl_Position = gl_ProjectionMatrix * ec;
    gl_ClipVertex = ec;
#ifdef OSGTRILINEAR_FOG_COORDINATE
    gl_FogFragCoord = gl_FogCoord;
#else
    gl_FogFragCoord = abs(ec.z);
#endif
    osgTrilinear_texCoords(gl_Vertex, ec, n);
    vec3 p = ec.xyz / ec.w;
#ifdef OSGTRILINEAR_POINT_ATTENUATION
    float d = abs(p.z); // the eye distance as Mesa's fixed pipeline takes it
    gl_PointSize = clamp(gl_Point.size * inversesqrt(gl_Point.distanceConstantAttenuation +
                                                     d * (gl_Point.distanceLinearAttenuation +
                                                          d * gl_Point.distanceQuadraticAttenuation)),
                         gl_Point.sizeMin, gl_Point.sizeMax);
#endif
    osgTrilinear_light(p, n, gl_Color, gl_FrontMaterial, gl_FrontColor, gl_FrontSecondaryColor);
#ifdef OSGTRILINEAR_TWO_SIDED
    osgTrilinear_light(p, -n, gl_Color, gl_BackMaterial, gl_BackColor, gl_BackSecondaryColor);
#else
    gl_BackColor = gl_FrontColor;
    gl_BackSecondaryColor = gl_FrontSecondaryColor;
#endif
}
