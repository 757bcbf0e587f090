// SPDX-License-Identifier: MIT
#include "BenchSupport.h"

#include <malloc.h>

#include <algorithm>
#include <cmath>

namespace benchsupport
{

double elapsedMs(Clock::time_point a, Clock::time_point b)
{
    return std::chrono::duration<double, std::milli>(b - a).count();
}

void applyMallocSettings()
{
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 64 << 20);
}

const char* const MallocSettingsNote =
    "M_MMAP_THRESHOLD 32 MiB, M_TRIM_THRESHOLD 1 GiB, M_TOP_PAD 64 MiB";

double median(std::vector<double> v)
{
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double> v, double q)
{
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    const double pos = q * double(v.size() - 1);
    const std::size_t i = std::size_t(pos);
    const double f = pos - double(i);
    return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

osg::ref_ptr<osg::Geometry> makeSphere(int rings, int segments, Poles poles)
{
    osg::ref_ptr<osg::Vec3Array> vertices = new osg::Vec3Array;
    for (int r = 0; r <= rings; ++r)
    {
        const double theta = osg::PI * double(r) / double(rings);
        for (int s = 0; s <= segments; ++s)
        {
            const double phi = 2.0 * osg::PI * double(s) / double(segments);
            vertices->push_back(osg::Vec3(float(std::sin(theta) * std::cos(phi)),
                                          float(std::sin(theta) * std::sin(phi)),
                                          float(std::cos(theta))));
        }
    }
    osg::ref_ptr<osg::DrawElementsUInt> triangles = new osg::DrawElementsUInt(GL_TRIANGLES);
    const unsigned int row = unsigned(segments) + 1;
    const bool all = poles == Poles::Degenerate;
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s)
        {
            const unsigned int a = unsigned(r) * row + unsigned(s), b = a + 1, c = a + row,
                               d = c + 1;
            if (all || r != 0)
                for (unsigned int k : {a, c, b})
                    triangles->push_back(k);
            if (all || r != rings - 1)
                for (unsigned int k : {b, c, d})
                    triangles->push_back(k);
        }
    osg::ref_ptr<osg::Geometry> geometry = new osg::Geometry;
    geometry->setVertexArray(vertices.get());
    geometry->setNormalArray(vertices.get(), osg::Array::BIND_PER_VERTEX); // the unit normals
    geometry->addPrimitiveSet(triangles.get());
    geometry->setUseDisplayList(false);
    geometry->setUseVertexBufferObjects(true);
    return geometry;
}

unsigned int triangleCount(const osg::Geometry& g)
{
    return g.getPrimitiveSet(0)->getNumIndices() / 3;
}

osg::ref_ptr<osg::Material> makeMaterial()
{
    osg::ref_ptr<osg::Material> m = new osg::Material;
    m->setAmbient(osg::Material::FRONT_AND_BACK, osg::Vec4(0.2f, 0.2f, 0.2f, 1.0f));
    m->setDiffuse(osg::Material::FRONT_AND_BACK, osg::Vec4(0.8f, 0.6f, 0.3f, 1.0f));
    m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.5f, 0.5f, 0.5f, 1.0f));
    m->setShininess(osg::Material::FRONT_AND_BACK, 32.0f);
    return m;
}

osgTrilinear::math::Box toMath(const osg::BoundingBox& b)
{
    return osgTrilinear::math::Box(osgTrilinear::math::Vec3(b.xMin(), b.yMin(), b.zMin()),
                                   osgTrilinear::math::Vec3(b.xMax(), b.yMax(), b.zMax()));
}

} // namespace benchsupport
