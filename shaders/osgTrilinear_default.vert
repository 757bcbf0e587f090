#version 130
// osgTrilinear: the default program's vertex shader, used where the scene has no program of
// its own: deform, then do what the fixed pipeline's vertex stage does (normals, lighting,
// texture coordinates, fog coordinate, point size). The fixed-function fragment stage stays
// (texture environments, colour sum, fog), since the program has no fragment shader.

vec4 osgTrilinear_deformVertex(vec4 vertex, out mat3 jacobian);
vec3 osgTrilinear_deformNormal(vec3 normal, mat3 jacobian);
void osgTrilinear_light(vec3 ecPos, vec3 n, vec4 vertexColor, gl_MaterialParameters mp, out vec4 primary,
                        out vec4 secondary);
void osgTrilinear_texCoords(vec4 vertex, vec4 ec, vec3 n);

// OSGTRILINEAR_TWO_SIDED: osg::LightModel two-sided, light the back faces too.
// OSGTRILINEAR_NORMALIZE, OSGTRILINEAR_RESCALE_NORMAL: GL_NORMALIZE, GL_RESCALE_NORMAL on.
// OSGTRILINEAR_FOG_COORDINATE: osg::Fog takes the fog coordinate array (GL_FOG_COORDINATE).
// OSGTRILINEAR_POINT_ATTENUATION: osg::Point with distance attenuation (the nodekit enables
// GL_VERTEX_PROGRAM_POINT_SIZE with it).
#pragma import_defines(OSGTRILINEAR_TWO_SIDED, OSGTRILINEAR_NORMALIZE, OSGTRILINEAR_RESCALE_NORMAL, OSGTRILINEAR_FOG_COORDINATE, OSGTRILINEAR_POINT_ATTENUATION)

// The eye normal as the fixed pipeline has it: its direction by the node's normal method, its
// length that of the normal matrix (J^-T) applied to the normal, unless GL_NORMALIZE makes it
// unit or GL_RESCALE_NORMAL divides by the normal matrix's scale (OpenGL 2.1, section 2.11.3).
vec3 osgTrilinear_fixedNormal(vec3 normal, mat3 J)
{
    vec3 n = osgTrilinear_deformNormal(normal, J);
#ifndef OSGTRILINEAR_NORMALIZE
    // cof(J) = det(J) J^-T, by columns.
    vec3 c0 = cross(J[1], J[2]), c1 = cross(J[2], J[0]), c2 = cross(J[0], J[1]);
    float len = length(c0 * normal.x + c1 * normal.y + c2 * normal.z);
#ifdef OSGTRILINEAR_RESCALE_NORMAL
    // f = 1 / |third row of the inverse model-view| = |det J| / |c2|.
    float l2 = length(c2);
    n *= l2 > 0.0 ? len / l2 : 1.0;
#else
    float det = abs(dot(J[0], c0));
    n *= det > 0.0 ? len / det : 1.0;
#endif
#endif
    return n;
}

void main()
{
    mat3 jacobian;
    vec4 ec = osgTrilinear_deformVertex(gl_Vertex, jacobian);
    vec3 n = osgTrilinear_fixedNormal(gl_Normal, jacobian);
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
    float d = length(p);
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
