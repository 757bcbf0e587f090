// SPDX-License-Identifier: MIT
// A grid's control points as a float 3D texture, with the uniforms that place it (internal).
#pragma once

#include <osgTrilinear/math/Grid>

#include <osg/Image>
#include <osg/StateSet>
#include <osg/Texture3D>
#include <osg/Uniform>

#include <string>

namespace osgTrilinear
{

/**
 * One grid on the GPU: an RGBA32F Texture3D (texel (i,j,k) = control point (i,j,k)) and four
 * uniforms named <prefix>resolution (cells per axis), <prefix>domainMin, <prefix>domainScale
 * (cells per local unit) and <prefix>interpolation (math::Interpolation as an int). A cubic grid
 * is stored with its layer of ghost points (docs/DESIGN.md section 3a) around it: texel
 * (i+1, j+1, k+1) = control point (i, j, k), (n+3) texels per axis, so the shader's 4x4x4
 * neighbourhood of cell c is texels c .. c+3 everywhere, extrapolation included. The texture object
 * stays the same while the resolution does, so a StateSet that holds it needs no change when the
 * points move.
 */
class GridTexture
{
public:
    explicit GridTexture(const std::string& prefix);

    /** Writes the grid's points into the image (uploaded at the next draw) and sets the
     *  uniforms; linear filtering is the HARDWARE evaluation's, nearest the texelFetch one's.
     *  What reaches the GPU is relative, so that it stays small far from the origin: the points
     *  less pointOrigin, the domain less domainOrigin (both chosen and kept in double). */
    void update(const math::Grid& grid, bool linearFilter, const math::Vec3& domainOrigin,
                const math::Vec3& pointOrigin);

    /** Puts the texture on a unit and the uniforms into a StateSet. */
    void addTo(osg::StateSet& stateSet, unsigned int unit) const;

    /** Grows each time the texture object is replaced (a StateSet holding it must take it anew). */
    unsigned int getGeneration() const { return _generation; }

    osg::Texture3D* getTexture() const { return _texture.get(); }

    /** The origin of the points on the GPU, as of the last update(). */
    const math::Vec3& getPointOrigin() const { return _pointOrigin; }
    bool valid() const { return _texture.valid(); }

private:
    std::string _prefix;
    osg::ref_ptr<osg::Image> _image;
    osg::ref_ptr<osg::Texture3D> _texture;
    osg::ref_ptr<osg::Uniform> _resolution, _domainMin, _domainScale, _interpolation;
    unsigned int _generation = 0;
    math::Vec3 _pointOrigin{0.0};
};

} // namespace osgTrilinear
