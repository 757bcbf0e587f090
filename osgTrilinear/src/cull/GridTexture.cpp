// SPDX-License-Identifier: MIT
#include "cull/GridTexture.h"

#include <osgTrilinear/Convert>

#include "cull/Counters.h"

namespace osgTrilinear
{

using namespace convert;

GridTexture::GridTexture(const std::string& prefix) : _prefix(prefix)
{
    _resolution = new osg::Uniform(osg::Uniform::INT_VEC3, prefix + "resolution");
    _domainMin = new osg::Uniform((prefix + "domainMin").c_str(), osg::Vec3f());
    _domainScale = new osg::Uniform((prefix + "domainScale").c_str(), osg::Vec3f());
    _interpolation = new osg::Uniform((prefix + "interpolation").c_str(), 0);
    for (osg::Uniform* u :
         {_resolution.get(), _domainMin.get(), _domainScale.get(), _interpolation.get()})
        u->setDataVariance(osg::Object::DYNAMIC);
}

void GridTexture::update(const math::Grid& grid, bool linearFilter, const math::Vec3& domainOrigin,
                         const math::Vec3& pointOrigin)
{
    const math::IVec3 n = grid.resolution();
    const int ghosts = grid.isCubic() ? 2 : 0;
    const int s = n.x + 1 + ghosts, t = n.y + 1 + ghosts, r = n.z + 1 + ghosts;
    if (!_image || _image->s() != s || _image->t() != t || _image->r() != r)
    {
        _image = new osg::Image;
        _image->allocateImage(s, t, r, GL_RGBA, GL_FLOAT);
        _image->setInternalTextureFormat(GL_RGBA32F_ARB);
        _image->setDataVariance(osg::Object::DYNAMIC);
        if (!_texture)
        {
            _texture = new osg::Texture3D;
            _texture->setDataVariance(osg::Object::DYNAMIC);
            _texture->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
            _texture->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
            _texture->setWrap(osg::Texture::WRAP_R, osg::Texture::CLAMP_TO_EDGE);
            _texture->setResizeNonPowerOfTwoHint(false);
            _texture->setUseHardwareMipMapGeneration(false);
            _texture->setUnRefImageDataAfterApply(false);
            _texture->setInternalFormat(GL_RGBA32F_ARB);
            _texture->setSourceFormat(GL_RGBA);
            _texture->setSourceType(GL_FLOAT);
            ++_generation;
        }
        _texture->setImage(_image.get());
    }
    const osg::Texture::FilterMode filter =
        linearFilter ? osg::Texture::LINEAR : osg::Texture::NEAREST;
    if (_texture->getFilter(osg::Texture::MIN_FILTER) != filter)
        _texture->setFilter(osg::Texture::MIN_FILTER, filter);
    if (_texture->getFilter(osg::Texture::MAG_FILTER) != filter)
        _texture->setFilter(osg::Texture::MAG_FILTER, filter);

    _pointOrigin = pointOrigin;
    float* data = reinterpret_cast<float*>(_image->data());
    auto store = [&](const math::Vec3& point)
    {
        const math::Vec3 p = point - pointOrigin;
        *data++ = float(p.x);
        *data++ = float(p.y);
        *data++ = float(p.z);
        *data++ = 1.0f;
    };
    if (grid.isCubic())
    {
        for (int k = -1; k <= n.z + 1; ++k)
            for (int j = -1; j <= n.y + 1; ++j)
                for (int i = -1; i <= n.x + 1; ++i)
                    store(grid.extendedPoint(i, j, k));
    }
    else
        for (const math::Vec3& point : grid.points())
            store(point);
    _image->dirty();
    counters::countUpload();

    _resolution->set(n.x, n.y, n.z);
    _domainMin->set(osg::Vec3f(toOsg(grid.domain().min - domainOrigin)));
    _domainScale->set(osg::Vec3f(toOsg(math::Vec3(n) / grid.domain().size())));
    _interpolation->set(int(grid.interpolation()));
}

void GridTexture::addTo(osg::StateSet& stateSet, unsigned int unit) const
{
    if (!_texture)
        return;
    stateSet.setTextureAttribute(unit, _texture.get());
    for (osg::Uniform* u :
         {_resolution.get(), _domainMin.get(), _domainScale.get(), _interpolation.get()})
        stateSet.addUniform(u);
}

} // namespace osgTrilinear
