#version 130
// osgTrilinear: the default program's vertex shader, used where the scene has no program of
// its own: deform, then light like the fixed pipeline. The fixed-function fragment stage stays
// (texture environment, colour sum, fog), since the program has no fragment shader.

vec4 osgTrilinear_deformVertex(vec4 vertex, out mat3 jacobian);
vec3 osgTrilinear_deformNormal(vec3 normal, mat3 jacobian);
void osgTrilinear_light(vec3 ecPos, vec3 n, vec4 vertexColor, gl_MaterialParameters mp, out vec4 primary,
                        out vec4 secondary);

// OSGTRILINEAR_TWO_SIDED: osg::LightModel two-sided, light the back faces too.
#pragma import_defines(OSGTRILINEAR_TWO_SIDED)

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
    osgTrilinear_light(p, n, gl_Color, gl_FrontMaterial, gl_FrontColor, gl_FrontSecondaryColor);
#ifdef OSGTRILINEAR_TWO_SIDED
    osgTrilinear_light(p, -n, gl_Color, gl_BackMaterial, gl_BackColor, gl_BackSecondaryColor);
#else
    gl_BackColor = gl_FrontColor;
    gl_BackSecondaryColor = gl_FrontSecondaryColor;
#endif
}
