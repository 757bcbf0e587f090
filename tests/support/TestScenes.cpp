// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include "support/TestScenes.h"

#include <cmath>

namespace testsupport
{

osg::ref_ptr<osg::Geometry> makeLatLongSphere(float radius, int slices, int stacks, double phi0,
                                              double phi1, bool colors)
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec2Array> t = new osg::Vec2Array;
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    for (int j = 0; j <= stacks; ++j)
        for (int i = 0; i <= slices; ++i)
        {
            const double phi = phi0 + (phi1 - phi0) * j / stacks;
            const double theta = 2.0 * osg::PI * i / slices;
            const osg::Vec3 d(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta),
                              std::cos(phi));
            v->push_back(d * radius);
            n->push_back(d);
            t->push_back(osg::Vec2(float(i) / slices, float(j) / stacks));
            c->push_back(
                osg::Vec4(0.5f + 0.5f * d.x(), 0.5f + 0.5f * d.y(), 0.5f - 0.4f * d.z(), 1));
        }
    osg::ref_ptr<osg::DrawElementsUInt> e = new osg::DrawElementsUInt(GL_TRIANGLES);
    for (int j = 0; j < stacks; ++j)
        for (int i = 0; i < slices; ++i)
        {
            const unsigned a = j * (slices + 1) + i, b = a + 1, cc = a + slices + 1, d = cc + 1;
            for (unsigned idx : {a, cc, b, b, cc, d})
                e->push_back(idx);
        }
    g->setVertexArray(v.get());
    g->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    g->setTexCoordArray(0, t.get(), osg::Array::BIND_PER_VERTEX);
    if (colors)
        g->setColorArray(c.get(), osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(e.get());
    return g;
}

osg::ref_ptr<osg::Geometry> makeSphere(const osg::Vec3& centre, float radius, unsigned int slices,
                                       unsigned int stacks)
{
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    for (unsigned int j = 0; j <= stacks; ++j)
        for (unsigned int i = 0; i <= slices; ++i)
        {
            const double phi = osg::PI * double(j) / double(stacks);
            const double theta = 2.0 * osg::PI * double(i) / double(slices);
            const osg::Vec3 d(float(std::sin(phi) * std::cos(theta)),
                              float(std::sin(phi) * std::sin(theta)), float(std::cos(phi)));
            v->push_back(centre + d * radius);
            n->push_back(d);
        }
    osg::ref_ptr<osg::DrawElementsUInt> e = new osg::DrawElementsUInt(GL_TRIANGLES);
    for (unsigned int j = 0; j < stacks; ++j)
        for (unsigned int i = 0; i < slices; ++i)
        {
            const unsigned a = j * (slices + 1) + i, b = a + 1, c = a + slices + 1, d = c + 1;
            for (unsigned idx : {a, c, b, b, c, d})
                e->push_back(idx);
        }
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    g->setVertexArray(v.get());
    g->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(e.get());
    return g;
}

osg::ref_ptr<osg::Geometry> makeFloor(float half, float z, int cells)
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec2Array> t = new osg::Vec2Array;
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    for (int j = 0; j <= cells; ++j)
        for (int i = 0; i <= cells; ++i)
        {
            const float x = -half + 2.0f * half * i / cells, y = -half + 2.0f * half * j / cells;
            v->push_back(osg::Vec3(x, y, z));
            n->push_back(osg::Vec3(0, 0, 1));
            t->push_back(osg::Vec2(float(i) / cells, float(j) / cells));
            c->push_back(osg::Vec4(0.9f, 0.5f + 0.4f * x / half, 0.5f + 0.4f * y / half, 1));
        }
    osg::ref_ptr<osg::DrawElementsUInt> e = new osg::DrawElementsUInt(GL_TRIANGLES);
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i)
        {
            const unsigned a = j * (cells + 1) + i, b = a + 1, cc = a + cells + 1, d = cc + 1;
            for (unsigned idx : {a, b, cc, b, d, cc})
                e->push_back(idx);
        }
    g->setVertexArray(v.get());
    g->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    g->setTexCoordArray(0, t.get(), osg::Array::BIND_PER_VERTEX);
    g->setColorArray(c.get(), osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(e.get());
    return g;
}

osg::ref_ptr<osg::Texture2D> makeCheckerTexture()
{
    osg::ref_ptr<osg::Image> image = new osg::Image;
    image->allocateImage(64, 64, 1, GL_RGBA, GL_UNSIGNED_BYTE);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
        {
            unsigned char* p = image->data(x, y);
            const bool dark = ((x / 8) + (y / 8)) % 2 != 0;
            p[0] = dark ? 200 : 255;
            p[1] = dark ? 40 : 255;
            p[2] = dark ? 30 : 220;
            p[3] = 255;
        }
    osg::ref_ptr<osg::Texture2D> t = new osg::Texture2D(image.get());
    t->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
    t->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    t->setWrap(osg::Texture::WRAP_S, osg::Texture::REPEAT);
    t->setWrap(osg::Texture::WRAP_T, osg::Texture::REPEAT);
    return t;
}

osg::ref_ptr<osgTrilinear::TrilinearTransform> bentCuboid(const osg::BoundingBoxd& box,
                                                          double amount, double taper)
{
    osg::ref_ptr<osgTrilinear::TrilinearTransform> t = new osgTrilinear::TrilinearTransform;
    t->setDomain(box);
    for (unsigned int i = 0; i < 8; ++i)
    {
        osg::Vec3d c((i & 1) ? box.xMax() : box.xMin(), (i & 2) ? box.yMax() : box.yMin(),
                     (i & 4) ? box.zMax() : box.zMin());
        if (taper > 0.0 && (i & 4))
            c = osg::Vec3d(c.x() * (1.0 - taper * amount), c.y() * (1.0 - taper * amount), c.z());
        if (i == 7)
            c += osg::Vec3d(0.2, -0.1, 0.15) * amount;
        t->setCorner(i, c);
    }
    return t;
}

} // namespace testsupport
