#version 130
// SPDX-License-Identifier: MIT
// osgTrilinear: the functions a vertex shader calls to deform its vertex. Link this with one of
// the outer evaluation files (precise or hardware), osgTrilinear_cell.glsl and
// osgTrilinear_inner.glsl (addDeformationShaders() adds them all).
//
// A path is evaluated in at most two stages: gl_ModelViewMatrix holds the linear transforms
// below the innermost non-linear deformation; the inner stage (nested paths only) maps that
// deformation's local space into the outermost non-linear deformation's local space; the outer
// stage is the outermost deformation's own grid; osgTrilinear_outerModelView maps its parent
// space (the camera and the linear transforms above it) to eye space.
// Outside a deformation (OSGTRILINEAR_DEFORM unset: only the deformation's StateSet sets it) the
// functions are the plain transform, so one program serves deformed and undeformed parts.

uniform mat4 osgTrilinear_outerModelView;
// OSGTRILINEAR_NORMAL_METHOD: 1 DIRECT (default), 2 TANGENT_SPACE, 3 none (linear parts only);
// set by the nodekit per path from the deformation nodes' normal methods.
#pragma import_defines(OSGTRILINEAR_NORMAL_METHOD, OSGTRILINEAR_INNER, OSGTRILINEAR_DEFORM)
#ifndef OSGTRILINEAR_NORMAL_METHOD
#define OSGTRILINEAR_NORMAL_METHOD 1
#endif
#ifndef OSGTRILINEAR_INNER
#define OSGTRILINEAR_INNER 0
#endif

vec3 osgTrilinear_evaluate(vec3 q, out mat3 J);
vec3 osgTrilinear_evaluateInner(vec3 x, out mat3 J);

// Object coordinates -> eye coordinates through the whole deformed hierarchy. stages receives
// the Jacobian of the grid stages alone (inner and outer, between the inner model-view matrix B
// and the outer one A; the identity outside a deformation), so that a caller that needs the
// Jacobian only applied to a vector spends matrix-vector products, not A G B.
vec4 osgTrilinear_deformVertexStages(vec4 vertex, out mat3 stages)
{
#ifndef OSGTRILINEAR_DEFORM
    stages = mat3(1.0);
    return gl_ModelViewMatrix * vertex;
#else
    vec4 local = gl_ModelViewMatrix * vertex;
    vec3 q = local.xyz / local.w;
    mat3 J;
#if OSGTRILINEAR_INNER != 0
    mat3 Ji;
    q = osgTrilinear_evaluateInner(q, Ji);
    vec3 p = osgTrilinear_evaluate(q, J);
    stages = J * Ji;
#else
    vec3 p = osgTrilinear_evaluate(q, J);
    stages = J;
#endif
    return osgTrilinear_outerModelView * vec4(p, 1.0);
#endif
}

// The same; jacobian receives the Jacobian of the whole mapping (linear parts and domain
// scaling included), A G B.
vec4 osgTrilinear_deformVertex(vec4 vertex, out mat3 jacobian)
{
    mat3 stages;
    vec4 ec = osgTrilinear_deformVertexStages(vertex, stages);
#ifndef OSGTRILINEAR_DEFORM
    jacobian = mat3(gl_ModelViewMatrix);
#else
    jacobian = mat3(osgTrilinear_outerModelView) * stages * mat3(gl_ModelViewMatrix);
#endif
    return ec;
}

// The deformed normal in eye space by the node's normal method (design contract, section 5):
// DIRECT transforms the normal as a vector, J n; TANGENT_SPACE takes the normal of the transformed
// tangent frame, cof(J) n = det(J) J^-T n (the columns of cof(J) are cross products of J's).
vec3 osgTrilinear_deformNormal(vec3 normal, mat3 jacobian)
{
#ifndef OSGTRILINEAR_DEFORM
    // The fixed pipeline's normal matrix (the inverse transpose of jacobian).
    return normalize(gl_NormalMatrix * normal);
#else
#if OSGTRILINEAR_NORMAL_METHOD == 2
    mat3 J = jacobian;
#elif OSGTRILINEAR_NORMAL_METHOD == 3
    // Without deformation the normal follows the linear parts, as the fixed pipeline's normal
    // matrix does (the cofactor is its scaled inverse transpose).
    mat3 J = mat3(osgTrilinear_outerModelView) * mat3(gl_ModelViewMatrix);
#endif
#if OSGTRILINEAR_NORMAL_METHOD == 2 || OSGTRILINEAR_NORMAL_METHOD == 3
    vec3 n = cross(J[1], J[2]) * normal.x + cross(J[2], J[0]) * normal.y + cross(J[0], J[1]) * normal.z;
#else
    vec3 n = jacobian * normal;
#endif
    float len = length(n);
    return len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0);
#endif
}
