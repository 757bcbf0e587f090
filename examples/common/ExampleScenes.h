// SPDX-License-Identifier: MIT
// What the examples' scene headers share (so do the tests that render those scenes): the key
// light and the material of their lit scenes, the linearization of a deformation for their
// linear variants, and the view for the headless renderer and the interactive viewer alike.
// ExampleSupport.h includes it.
#pragma once

#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <osg/LightSource>
#include <osg/Material>
#include <osg/Matrixd>
#include <osg/Vec3d>
#include <osg/Vec4>

#include <algorithm>
#include <cmath>

namespace examples
{

/** A camera's home: where it stands, what it looks at, which way is up. */
struct View
{
    osg::Vec3d eye, centre, up;

    osg::Matrixd matrix() const { return osg::Matrixd::lookAt(eye, centre, up); }
};

/** How the headless renderer shows a scene: width x height pixels, the vertical field of view
 *  fovy (degrees), the background and the view. */
inline osgTrilinear::RenderOptions renderOptions(int width, int height, double fovy,
                                                 const osg::Vec4& background, const View& view)
{
    osgTrilinear::RenderOptions options;
    options.width = width;
    options.height = height;
    options.fovy = fovy;
    options.clearColor = background;
    options.viewMatrix = view.matrix();
    return options;
}

/** An oblique view of a torus about z around the origin (z up), from elevation and azimuth
 *  (degrees), that frames it for the vertical field of view fovy (degrees) and aspect: outer is
 *  the torus's outer radius, tube how far its surface reaches above and below the z = 0 plane. */
inline View torusView(double outer, double tube, double elevationDegrees, double azimuthDegrees,
                      double fovy, double aspect)
{
    const double elevation = osg::DegreesToRadians(elevationDegrees),
                 azimuth = osg::DegreesToRadians(azimuthDegrees);
    const double halfV = std::tan(osg::DegreesToRadians(fovy) / 2.0), halfH = halfV * aspect;
    // The torus seen from this elevation: a disc of radius outer, its height foreshortened.
    const double extentH = outer,
                 extentV = outer * std::sin(elevation) + tube * std::cos(elevation);
    const double distance = 1.02 * std::max(extentH / halfH, extentV / halfV) + outer * 0.3;
    View view;
    view.centre = osg::Vec3d(0.0, 0.0, 0.0);
    view.eye = osg::Vec3d(std::cos(elevation) * std::cos(azimuth),
                          std::cos(elevation) * std::sin(azimuth), std::sin(elevation)) *
               distance;
    view.up = osg::Vec3d(0.0, 0.0, 1.0);
    return view;
}

/** The lit root of a scene: a key light (makeKeyLight()) whose StateSet has the vertex-colour
 *  material of setVertexColourMaterial(). */
inline osg::ref_ptr<osg::LightSource> makeLitRoot(const osg::Vec4& direction,
                                                  const osg::Vec4& diffuse, float specular,
                                                  float ambient, float materialSpecular,
                                                  float shininess);

/** A LightSource for light 1, a directional key light from direction (w = 0) with the given
 *  diffuse colour and grey specular and ambient levels, its modes on in its own StateSet. */
inline osg::ref_ptr<osg::LightSource>
makeKeyLight(const osg::Vec4& direction, const osg::Vec4& diffuse, float specular, float ambient)
{
    osg::ref_ptr<osg::Light> key = new osg::Light(1);
    key->setPosition(direction);
    key->setDiffuse(diffuse);
    key->setSpecular(osg::Vec4(specular, specular, specular, 1.0f));
    key->setAmbient(osg::Vec4(ambient, ambient, ambient, 1.0f));
    osg::ref_ptr<osg::LightSource> light = new osg::LightSource;
    light->setLight(key.get());
    light->setStateSetModes(*light->getOrCreateStateSet(), osg::StateAttribute::ON);
    return light;
}

/** Lit, coloured by the vertex colours (AMBIENT_AND_DIFFUSE), a grey specular highlight of the
 *  given level and shininess, normals renormalized after scaling (GL_NORMALIZE) and, with
 *  cullBackFaces, back faces culled. */
inline void setVertexColourMaterial(osg::StateSet& state, float specular, float shininess,
                                    bool cullBackFaces = true)
{
    osg::ref_ptr<osg::Material> material = new osg::Material;
    material->setColorMode(osg::Material::AMBIENT_AND_DIFFUSE);
    material->setSpecular(osg::Material::FRONT_AND_BACK,
                          osg::Vec4(specular, specular, specular, 1.0f));
    material->setShininess(osg::Material::FRONT_AND_BACK, shininess);
    state.setAttributeAndModes(material.get());
    state.setMode(GL_NORMALIZE, osg::StateAttribute::ON);
    if (cullBackFaces)
        state.setMode(GL_CULL_FACE, osg::StateAttribute::ON);
}

inline osg::ref_ptr<osg::LightSource> makeLitRoot(const osg::Vec4& direction,
                                                  const osg::Vec4& diffuse, float specular,
                                                  float ambient, float materialSpecular,
                                                  float shininess)
{
    osg::ref_ptr<osg::LightSource> light = makeKeyLight(direction, diffuse, specular, ambient);
    setVertexColourMaterial(*light->getOrCreateStateSet(), materialSpecular, shininess);
    return light;
}

/** The affine map closest to f at p (its first-order Taylor expansion), as an OSG matrix. */
inline osg::Matrixd linearize(const osgTrilinear::math::Function& f, const osg::Vec3d& p)
{
    using osgTrilinear::math::Vec3;
    const Vec3 q(p.x(), p.y(), p.z()), fq = f(q);
    const double e = 1e-5;
    Vec3 col[3];
    for (int a = 0; a < 3; ++a)
    {
        Vec3 d(0.0);
        d[a] = e;
        col[a] = (f(q + d) - f(q - d)) / (2.0 * e);
    }
    const Vec3 t = fq - (col[0] * q.x + col[1] * q.y + col[2] * q.z);
    return osg::Matrixd(col[0].x, col[0].y, col[0].z, 0.0, col[1].x, col[1].y, col[1].z, 0.0,
                        col[2].x, col[2].y, col[2].z, 0.0, t.x, t.y, t.z, 1.0);
}

} // namespace examples
