#version 130
// SPDX-License-Identifier: MIT
// osgTrilinear: the fixed pipeline's texture coordinates for the default program, on units 0-7:
// osg::TexGen (per coordinate, all five modes) and the texture matrix. The nodekit tells which
// units have a texture enabled (only those are computed) and the TexGen modes and enables in
// defines mirrored from the StateSets, as for lighting; the planes come from GL's own state
// (gl_ObjectPlaneS..., gl_EyePlaneS..., already in eye space as glTexGen stored them).
#pragma import_defines(OSGTRILINEAR_TEXUNIT0, OSGTRILINEAR_TEXUNIT1, OSGTRILINEAR_TEXUNIT2, OSGTRILINEAR_TEXUNIT3, OSGTRILINEAR_TEXUNIT4, OSGTRILINEAR_TEXUNIT5, OSGTRILINEAR_TEXUNIT6, OSGTRILINEAR_TEXUNIT7)
// OSGTRILINEAR_TEXGEN_MODEi: 1 OBJECT_LINEAR, 2 EYE_LINEAR, 3 SPHERE_MAP, 4 REFLECTION_MAP,
// 5 NORMAL_MAP (absent: GL's initial EYE_LINEAR). OSGTRILINEAR_TEXGEN_COORDSi: bit 0..3 for
// GL_TEXTURE_GEN_S..Q enabled.
#pragma import_defines(OSGTRILINEAR_TEXGEN_MODE0, OSGTRILINEAR_TEXGEN_MODE1, OSGTRILINEAR_TEXGEN_MODE2, OSGTRILINEAR_TEXGEN_MODE3, OSGTRILINEAR_TEXGEN_MODE4, OSGTRILINEAR_TEXGEN_MODE5, OSGTRILINEAR_TEXGEN_MODE6, OSGTRILINEAR_TEXGEN_MODE7)
#pragma import_defines(OSGTRILINEAR_TEXGEN_COORDS0, OSGTRILINEAR_TEXGEN_COORDS1, OSGTRILINEAR_TEXGEN_COORDS2, OSGTRILINEAR_TEXGEN_COORDS3, OSGTRILINEAR_TEXGEN_COORDS4, OSGTRILINEAR_TEXGEN_COORDS5, OSGTRILINEAR_TEXGEN_COORDS6, OSGTRILINEAR_TEXGEN_COORDS7)

#ifndef OSGTRILINEAR_TEXGEN_MODE0
#define OSGTRILINEAR_TEXGEN_MODE0 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_MODE1
#define OSGTRILINEAR_TEXGEN_MODE1 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_MODE2
#define OSGTRILINEAR_TEXGEN_MODE2 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_MODE3
#define OSGTRILINEAR_TEXGEN_MODE3 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_MODE4
#define OSGTRILINEAR_TEXGEN_MODE4 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_MODE5
#define OSGTRILINEAR_TEXGEN_MODE5 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_MODE6
#define OSGTRILINEAR_TEXGEN_MODE6 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_MODE7
#define OSGTRILINEAR_TEXGEN_MODE7 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_COORDS0
#define OSGTRILINEAR_TEXGEN_COORDS0 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_COORDS1
#define OSGTRILINEAR_TEXGEN_COORDS1 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_COORDS2
#define OSGTRILINEAR_TEXGEN_COORDS2 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_COORDS3
#define OSGTRILINEAR_TEXGEN_COORDS3 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_COORDS4
#define OSGTRILINEAR_TEXGEN_COORDS4 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_COORDS5
#define OSGTRILINEAR_TEXGEN_COORDS5 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_COORDS6
#define OSGTRILINEAR_TEXGEN_COORDS6 0
#endif
#ifndef OSGTRILINEAR_TEXGEN_COORDS7
#define OSGTRILINEAR_TEXGEN_COORDS7 0
#endif

// One unit's coordinates before its texture matrix. mode and coords are constants after the
// defines, so the compiler keeps only what the unit uses. vertex: the undeformed object
// coordinates (OBJECT_LINEAR sticks to the surface); ec, n: the deformed eye position and the
// eye normal as the fixed pipeline has it (normalised only where GL_NORMALIZE says so).
//
// EYE_LINEAR: GL keeps the eye planes multiplied by the inverse model-view matrix current when
// the TexGen was applied. An osg::TexGen in a StateSet is applied after the drawable's
// model-view matrix (osgUtil::RenderLeaf), which below a deformation is its inner matrix: the
// plane is then taken with the inner eye position, as plain OSG pairs it with the drawable's
// eye position. Without a TexGen in the StateSets (mode 0: an osg::TexGenNode, positional
// state applied with its own model-view matrix, or GL's initial EYE_LINEAR) the planes are in
// eye space and take the deformed eye position.
vec4 osgTrilinear_texGen(int unit, int mode, int coords, vec4 tc, vec4 vertex, vec4 ec, vec3 n)
{
    if (coords == 0)
        return tc;
    vec4 e = mode == 2 ? gl_ModelViewMatrix * vertex : ec;
    vec4 eyeLinear = vec4(dot(e, gl_EyePlaneS[unit]), dot(e, gl_EyePlaneT[unit]), dot(e, gl_EyePlaneR[unit]),
                          dot(e, gl_EyePlaneQ[unit]));
    vec4 g = eyeLinear;
    if (mode == 1)
        g = vec4(dot(vertex, gl_ObjectPlaneS[unit]), dot(vertex, gl_ObjectPlaneT[unit]),
                 dot(vertex, gl_ObjectPlaneR[unit]), dot(vertex, gl_ObjectPlaneQ[unit]));
    else if (mode >= 3)
    {
        vec3 u = normalize(ec.xyz);
        vec3 r = reflect(u, n); // u - 2 n (n . u)
        if (mode == 3)
        {
            // osg::TexGen sets only S and T for SPHERE_MAP; R and Q keep GL's initial EYE_LINEAR.
            float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));
            g.xy = r.xy / m + 0.5;
        }
        else
            g.xyz = mode == 4 ? r : n; // Q keeps EYE_LINEAR
    }
    if ((coords & 1) != 0)
        tc.s = g.s;
    if ((coords & 2) != 0)
        tc.t = g.t;
    if ((coords & 4) != 0 && mode != 3)
        tc.p = g.p;
    if ((coords & 8) != 0 && mode < 3)
        tc.q = g.q;
    return tc;
}

// gl_TexCoord[i] of every unit with a texture enabled.
void osgTrilinear_texCoords(vec4 vertex, vec4 ec, vec3 n)
{
#ifdef OSGTRILINEAR_TEXUNIT0
    gl_TexCoord[0] = gl_TextureMatrix[0] * osgTrilinear_texGen(0, OSGTRILINEAR_TEXGEN_MODE0, OSGTRILINEAR_TEXGEN_COORDS0, gl_MultiTexCoord0, vertex, ec, n);
#endif
#ifdef OSGTRILINEAR_TEXUNIT1
    gl_TexCoord[1] = gl_TextureMatrix[1] * osgTrilinear_texGen(1, OSGTRILINEAR_TEXGEN_MODE1, OSGTRILINEAR_TEXGEN_COORDS1, gl_MultiTexCoord1, vertex, ec, n);
#endif
#ifdef OSGTRILINEAR_TEXUNIT2
    gl_TexCoord[2] = gl_TextureMatrix[2] * osgTrilinear_texGen(2, OSGTRILINEAR_TEXGEN_MODE2, OSGTRILINEAR_TEXGEN_COORDS2, gl_MultiTexCoord2, vertex, ec, n);
#endif
#ifdef OSGTRILINEAR_TEXUNIT3
    gl_TexCoord[3] = gl_TextureMatrix[3] * osgTrilinear_texGen(3, OSGTRILINEAR_TEXGEN_MODE3, OSGTRILINEAR_TEXGEN_COORDS3, gl_MultiTexCoord3, vertex, ec, n);
#endif
#ifdef OSGTRILINEAR_TEXUNIT4
    gl_TexCoord[4] = gl_TextureMatrix[4] * osgTrilinear_texGen(4, OSGTRILINEAR_TEXGEN_MODE4, OSGTRILINEAR_TEXGEN_COORDS4, gl_MultiTexCoord4, vertex, ec, n);
#endif
#ifdef OSGTRILINEAR_TEXUNIT5
    gl_TexCoord[5] = gl_TextureMatrix[5] * osgTrilinear_texGen(5, OSGTRILINEAR_TEXGEN_MODE5, OSGTRILINEAR_TEXGEN_COORDS5, gl_MultiTexCoord5, vertex, ec, n);
#endif
#ifdef OSGTRILINEAR_TEXUNIT6
    gl_TexCoord[6] = gl_TextureMatrix[6] * osgTrilinear_texGen(6, OSGTRILINEAR_TEXGEN_MODE6, OSGTRILINEAR_TEXGEN_COORDS6, gl_MultiTexCoord6, vertex, ec, n);
#endif
#ifdef OSGTRILINEAR_TEXUNIT7
    gl_TexCoord[7] = gl_TextureMatrix[7] * osgTrilinear_texGen(7, OSGTRILINEAR_TEXGEN_MODE7, OSGTRILINEAR_TEXGEN_COORDS7, gl_MultiTexCoord7, vertex, ec, n);
#endif
}
