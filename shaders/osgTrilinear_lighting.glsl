#version 130
// osgTrilinear: OpenGL's fixed-function vertex lighting (compatibility profile built-ins), for
// deformed drawables whose vertex shader replaces the fixed pipeline. The lighting state the
// shader cannot query (which lights are enabled, colour material) comes in uniforms that the
// nodekit resolves during cull, and that StateSets below a deformation override (the nodekit
// mirrors their lighting modes and colour material into these uniforms).

uniform bool osgTrilinear_lightingEnabled;
uniform bool osgTrilinear_light0, osgTrilinear_light1, osgTrilinear_light2, osgTrilinear_light3,
    osgTrilinear_light4, osgTrilinear_light5, osgTrilinear_light6, osgTrilinear_light7; // GL_LIGHTi on
uniform int osgTrilinear_colorMode;      // 0 off, 1 ambient+diffuse, 2 ambient, 3 diffuse, 4 emission, 5 specular
uniform bool osgTrilinear_localViewer;

vec4 osgTrilinear_shade(vec3 ecPos, vec3 n, vec4 color, gl_MaterialParameters m, vec4 sceneAmbient)
{
    vec4 ambient = m.ambient, diffuse = m.diffuse, specular = m.specular, emission = m.emission;
    if (osgTrilinear_colorMode == 1) { ambient = color; diffuse = color; }
    else if (osgTrilinear_colorMode == 2) ambient = color;
    else if (osgTrilinear_colorMode == 3) diffuse = color;
    else if (osgTrilinear_colorMode == 4) emission = color;
    else if (osgTrilinear_colorMode == 5) specular = color;

    vec3 eye = osgTrilinear_localViewer ? -normalize(ecPos) : vec3(0.0, 0.0, 1.0);
    vec4 result = emission + ambient * sceneAmbient;
    bool enabled[8] = bool[8](osgTrilinear_light0, osgTrilinear_light1, osgTrilinear_light2, osgTrilinear_light3,
                              osgTrilinear_light4, osgTrilinear_light5, osgTrilinear_light6, osgTrilinear_light7);
    for (int i = 0; i < 8; ++i)
    {
        if (!enabled[i]) continue;
        vec4 lp = gl_LightSource[i].position;
        vec3 L;
        float attenuation = 1.0;
        if (lp.w != 0.0)
        {
            vec3 d = lp.xyz / lp.w - ecPos;
            float dist = length(d);
            L = d / dist;
            attenuation = 1.0 / (gl_LightSource[i].constantAttenuation +
                                 gl_LightSource[i].linearAttenuation * dist +
                                 gl_LightSource[i].quadraticAttenuation * dist * dist);
            if (gl_LightSource[i].spotCutoff != 180.0)
            {
                float spot = dot(-L, normalize(gl_LightSource[i].spotDirection));
                attenuation *= spot < gl_LightSource[i].spotCosCutoff ? 0.0 : pow(max(spot, 0.0), gl_LightSource[i].spotExponent);
            }
        }
        else
            L = normalize(lp.xyz);
        float nDotL = max(dot(n, L), 0.0);
        vec4 term = ambient * gl_LightSource[i].ambient + nDotL * diffuse * gl_LightSource[i].diffuse;
        if (nDotL > 0.0)
        {
            float nDotH = max(dot(n, normalize(L + eye)), 0.0);
            term += (m.shininess > 0.0 ? pow(nDotH, m.shininess) : 1.0) * specular * gl_LightSource[i].specular;
        }
        result += attenuation * term;
    }
    result.a = diffuse.a;
    return clamp(result, 0.0, 1.0);
}

vec4 osgTrilinear_frontColor(vec3 ecPos, vec3 n, vec4 color)
{
    if (!osgTrilinear_lightingEnabled) return color;
    return osgTrilinear_shade(ecPos, n, color, gl_FrontMaterial, gl_LightModel.ambient);
}

vec4 osgTrilinear_backColor(vec3 ecPos, vec3 n, vec4 color)
{
    if (!osgTrilinear_lightingEnabled) return color;
    return osgTrilinear_shade(ecPos, -n, color, gl_BackMaterial, gl_LightModel.ambient);
}
