#version 130
// osgTrilinear: the functions a vertex shader calls to deform its vertex. Link this with one of
// the evaluation files (precise or hardware). Drawables below a non-linear deformation are drawn
// with gl_ModelViewMatrix = the linear transforms below the innermost deformation (its "inner"
// matrix); osgTrilinear_outerModelView maps the composed grid's space to eye space.

uniform mat4 osgTrilinear_outerModelView;

vec3 osgTrilinear_evaluate(vec3 q, out mat3 J);

// Object coordinates -> eye coordinates through the whole deformed hierarchy. jacobian receives
// the Jacobian of that whole mapping (linear parts and domain scaling included).
vec4 osgTrilinear_deformVertex(vec4 vertex, out mat3 jacobian)
{
    vec4 inner = gl_ModelViewMatrix * vertex;
    mat3 J;
    vec3 p = osgTrilinear_evaluate(inner.xyz / inner.w, J);
    jacobian = mat3(osgTrilinear_outerModelView) * J * mat3(gl_ModelViewMatrix);
    return osgTrilinear_outerModelView * vec4(p, 1.0);
}

// The DIRECT normal method: the normal transformed as a vector by the Jacobian.
vec3 osgTrilinear_deformNormal(vec3 normal, mat3 jacobian)
{
    vec3 n = jacobian * normal;
    float len = length(n);
    return len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0);
}
