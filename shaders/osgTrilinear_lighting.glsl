#version 130
// SPDX-License-Identifier: MIT
// osgTrilinear: OpenGL's fixed-function vertex lighting (compatibility profile built-ins), for
// deformed drawables whose vertex shader replaces the fixed pipeline. The lighting state the
// shader cannot query (which lights are enabled, colour material, the light model's options)
// comes in shader defines that the nodekit sets during cull from the state reaching a
// deformation, and mirrors into the StateSets below it (defines inherit like modes): OSG builds
// one program per combination, so disabled lights cost nothing.
#pragma import_defines(OSGTRILINEAR_LIGHTING, OSGTRILINEAR_LIGHT0, OSGTRILINEAR_LIGHT1, OSGTRILINEAR_LIGHT2, OSGTRILINEAR_LIGHT3, OSGTRILINEAR_LIGHT4, OSGTRILINEAR_LIGHT5, OSGTRILINEAR_LIGHT6, OSGTRILINEAR_LIGHT7, OSGTRILINEAR_COLOR_MODE, OSGTRILINEAR_LOCAL_VIEWER, OSGTRILINEAR_SEPARATE_SPECULAR, OSGTRILINEAR_CONSTANT_COLOR)

// OSGTRILINEAR_COLOR_MODE: 1 ambient+diffuse, 2 ambient, 3 diffuse, 4 emission, 5 specular.
#ifndef OSGTRILINEAR_COLOR_MODE
#define OSGTRILINEAR_COLOR_MODE 0
#endif

// The material with colour material applied.
struct osgTrilinear_Material
{
    vec4 ambient, diffuse, specular, emission;
    float shininess;
};

// OSGTRILINEAR_CONSTANT_COLOR: the drawable has no per-vertex colour array (set on its StateSet by
// the nodekit). Its colour is then GL's current colour, which GL itself tracks into the material
// state (glColorMaterial): gl_FrontMaterial already holds what the fixed pipeline lights with
// (Mesa, for one, keeps the ambient of osg::StateSet::setGlobalDefaults()' Material untracked).
osgTrilinear_Material osgTrilinear_material(gl_MaterialParameters m, vec4 color)
{
    osgTrilinear_Material r = osgTrilinear_Material(m.ambient, m.diffuse, m.specular, m.emission, m.shininess);
#ifdef OSGTRILINEAR_CONSTANT_COLOR
#elif OSGTRILINEAR_COLOR_MODE == 1
    r.ambient = color;
    r.diffuse = color;
#elif OSGTRILINEAR_COLOR_MODE == 2
    r.ambient = color;
#elif OSGTRILINEAR_COLOR_MODE == 3
    r.diffuse = color;
#elif OSGTRILINEAR_COLOR_MODE == 4
    r.emission = color;
#elif OSGTRILINEAR_COLOR_MODE == 5
    r.specular = color;
#endif
    return r;
}

// One light's contribution; called with a constant light index (dynamic indexing of
// gl_LightSource is slow on some implementations).
void osgTrilinear_addLight(gl_LightSourceParameters light, osgTrilinear_Material m, vec3 ecPos, vec3 n, vec3 eye,
                           inout vec4 color, inout vec4 specularSum)
{
    vec3 L;
    float attenuation = 1.0;
    if (light.position.w != 0.0)
    {
        vec3 d = light.position.xyz / light.position.w - ecPos;
        float dist = length(d);
        L = d / dist;
        attenuation = 1.0 / (light.constantAttenuation + light.linearAttenuation * dist +
                             light.quadraticAttenuation * dist * dist);
        if (light.spotCutoff != 180.0)
        {
            float spot = dot(-L, normalize(light.spotDirection));
            attenuation *= spot < light.spotCosCutoff ? 0.0 : pow(max(spot, 0.0), light.spotExponent);
        }
    }
    else
        L = normalize(light.position.xyz);
    float nDotL = max(dot(n, L), 0.0);
    color += attenuation * (m.ambient * light.ambient + nDotL * m.diffuse * light.diffuse);
    if (nDotL > 0.0)
    {
        float nDotH = max(dot(n, normalize(L + eye)), 0.0);
        specularSum += attenuation * (m.shininess > 0.0 ? pow(nDotH, m.shininess) : 1.0) * m.specular * light.specular;
    }
}

// The lit colour of one side: primary receives everything but, with a separate specular
// colour, the specular part, which goes to secondary.
void osgTrilinear_light(vec3 ecPos, vec3 n, vec4 vertexColor, gl_MaterialParameters mp, out vec4 primary,
                        out vec4 secondary)
{
#ifndef OSGTRILINEAR_LIGHTING
    // Unlit, the fixed pipeline passes both colours through (glSecondaryColor arrays).
    primary = vertexColor;
    secondary = gl_SecondaryColor;
#else
    secondary = vec4(0.0, 0.0, 0.0, 1.0);
    osgTrilinear_Material m = osgTrilinear_material(mp, vertexColor);
#ifdef OSGTRILINEAR_LOCAL_VIEWER
    vec3 eye = -normalize(ecPos);
#else
    vec3 eye = vec3(0.0, 0.0, 1.0);
#endif
    vec4 color = m.emission + m.ambient * gl_LightModel.ambient;
    vec4 spec = vec4(0.0);
#ifdef OSGTRILINEAR_LIGHT0
    osgTrilinear_addLight(gl_LightSource[0], m, ecPos, n, eye, color, spec);
#endif
#ifdef OSGTRILINEAR_LIGHT1
    osgTrilinear_addLight(gl_LightSource[1], m, ecPos, n, eye, color, spec);
#endif
#ifdef OSGTRILINEAR_LIGHT2
    osgTrilinear_addLight(gl_LightSource[2], m, ecPos, n, eye, color, spec);
#endif
#ifdef OSGTRILINEAR_LIGHT3
    osgTrilinear_addLight(gl_LightSource[3], m, ecPos, n, eye, color, spec);
#endif
#ifdef OSGTRILINEAR_LIGHT4
    osgTrilinear_addLight(gl_LightSource[4], m, ecPos, n, eye, color, spec);
#endif
#ifdef OSGTRILINEAR_LIGHT5
    osgTrilinear_addLight(gl_LightSource[5], m, ecPos, n, eye, color, spec);
#endif
#ifdef OSGTRILINEAR_LIGHT6
    osgTrilinear_addLight(gl_LightSource[6], m, ecPos, n, eye, color, spec);
#endif
#ifdef OSGTRILINEAR_LIGHT7
    osgTrilinear_addLight(gl_LightSource[7], m, ecPos, n, eye, color, spec);
#endif
#ifdef OSGTRILINEAR_SEPARATE_SPECULAR
    secondary = vec4(clamp(spec.rgb, 0.0, 1.0), 1.0);
#else
    color += spec;
#endif
    primary = vec4(clamp(color.rgb, 0.0, 1.0), clamp(m.diffuse.a, 0.0, 1.0));
#endif
}

// The front and back colours with the fixed pipeline's conventions (the back side lit with the
// reversed normal and the back material).
vec4 osgTrilinear_frontColor(vec3 ecPos, vec3 n, vec4 color)
{
    vec4 primary, secondary;
    osgTrilinear_light(ecPos, n, color, gl_FrontMaterial, primary, secondary);
    return primary + vec4(secondary.rgb, 0.0);
}

vec4 osgTrilinear_backColor(vec3 ecPos, vec3 n, vec4 color)
{
    vec4 primary, secondary;
    osgTrilinear_light(ecPos, -n, color, gl_BackMaterial, primary, secondary);
    return primary + vec4(secondary.rgb, 0.0);
}
