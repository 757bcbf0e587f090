#version 130
// osgTrilinear: the default program's vertex shader, used where the scene has no program of
// its own: deform, then light like the fixed pipeline. The fixed-function fragment stage stays
// (texture environment, fog), since the program has no fragment shader.

vec4 osgTrilinear_deformVertex(vec4 vertex, out mat3 jacobian);
vec3 osgTrilinear_deformNormal(vec3 normal, mat3 jacobian);
vec4 osgTrilinear_frontColor(vec3 ecPos, vec3 n, vec4 color);
vec4 osgTrilinear_backColor(vec3 ecPos, vec3 n, vec4 color);

void main()
{
    mat3 jacobian;
    vec4 ec = osgTrilinear_deformVertex(gl_Vertex, jacobian);
    vec3 n = osgTrilinear_deformNormal(gl_Normal, jacobian);
    gl_Position = gl_ProjectionMatrix * ec;
    gl_ClipVertex = ec;
    gl_FogFragCoord = abs(ec.z);
    gl_TexCoord[0] = gl_TextureMatrix[0] * gl_MultiTexCoord0;
    vec3 p = ec.xyz / ec.w;
    gl_FrontColor = osgTrilinear_frontColor(p, n, gl_Color);
    gl_BackColor = osgTrilinear_backColor(p, n, gl_Color);
}
