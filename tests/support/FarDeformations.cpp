// SPDX-License-Identifier: MIT
#include "support/FarDeformations.h"

#include <osg/Math>

#include <cmath>

namespace testsupport
{

namespace m = osgTrilinear::math;

m::Box domainOf(const osg::BoundingBox& b)
{
    return m::Box(m::Vec3(b.xMin(), b.yMin(), b.zMin()), m::Vec3(b.xMax(), b.yMax(), b.zMax()));
}

m::Function bendUp(double angle)
{
    const double length = BarBox.xMax() - BarBox.xMin();
    const double radius = length / angle;
    const double zc = BarBox.center().z();
    const double x0 = BarBox.xMin();
    return [=](const m::Vec3& p)
    {
        const double a = (p.x - x0) / radius;
        const double r = radius - (p.z - zc);
        return m::Vec3(x0 + r * std::sin(a), p.y, zc + radius - r * std::cos(a));
    };
}

m::Vec3 helix(const m::Vec3& p)
{
    const double t = (p.x - BarBox.xMin()) / (BarBox.xMax() - BarBox.xMin());
    const double a = 1.5 * osg::PI * t, twist = 0.5 * osg::PI * t;
    const double y = p.y, z = p.z - BarBox.center().z();
    const double ty = y * std::cos(twist) - z * std::sin(twist);
    const double tz = y * std::sin(twist) + z * std::cos(twist);
    const double r = 3.0 + ty;
    return m::Vec3(r * std::cos(a), r * std::sin(a), BarBox.center().z() + 3.0 * t + tz);
}

m::Vec3 lift(const m::Vec3& p)
{
    const double u = p.x / 5.0;
    return m::Vec3(p.x, p.y, p.z + 2.5 + u * u);
}

m::Vec3 twist(const m::Vec3& p)
{
    const double t = (p.x - BarBox.xMin()) / (BarBox.xMax() - BarBox.xMin());
    const double a = 0.5 * osg::PI * t;
    const double y = p.y, z = p.z - BarBox.center().z();
    return m::Vec3(p.x, y * std::cos(a) - z * std::sin(a),
                   BarBox.center().z() + y * std::sin(a) + z * std::cos(a));
}

osg::ref_ptr<osgTrilinear::DeformationGrid> sampledGrid(const m::IVec3& cells, const m::Function& f,
                                                        m::Interpolation kind)
{
    m::Grid grid;
    if (!m::Grid::sample(cells, domainOf(BarBox), f, kind, grid).ok())
        return nullptr;
    osg::ref_ptr<osgTrilinear::DeformationGrid> node = new osgTrilinear::DeformationGrid;
    node->setGrid(grid);
    return node;
}

osg::ref_ptr<osg::Geometry> makeBar()
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    const int segments = 100;
    // Four long sides, each a strip of quads along x, then the two ends.
    const osg::Vec3 normals[4] = {osg::Vec3(0, -1, 0), osg::Vec3(0, 0, 1), osg::Vec3(0, 1, 0),
                                  osg::Vec3(0, 0, -1)};
    const osg::Vec2 corners[5] = {osg::Vec2(-0.5f, 0.5f), osg::Vec2(-0.5f, 1.5f),
                                  osg::Vec2(0.5f, 1.5f), osg::Vec2(0.5f, 0.5f),
                                  osg::Vec2(-0.5f, 0.5f)};
    osg::ref_ptr<osg::DrawElementsUInt> e = new osg::DrawElementsUInt(GL_TRIANGLES);
    for (int side = 0; side < 4; ++side)
    {
        const unsigned int base = v->size();
        for (int i = 0; i <= segments; ++i)
        {
            const float x = BarBox.xMin() + (BarBox.xMax() - BarBox.xMin()) * i / segments;
            for (int c = 0; c < 2; ++c)
            {
                const osg::Vec2 yz = corners[side + c];
                v->push_back(osg::Vec3(x, yz.x(), yz.y()));
                n->push_back(normals[side]);
            }
        }
        for (int i = 0; i < segments; ++i)
        {
            const unsigned int a = base + 2 * i, b = a + 1, c = a + 2, d = a + 3;
            for (unsigned int idx : {a, c, b, b, c, d})
                e->push_back(idx);
        }
    }
    for (int end = 0; end < 2; ++end)
    {
        const unsigned int base = v->size();
        const float x = end == 0 ? BarBox.xMin() : BarBox.xMax();
        for (int c = 0; c < 4; ++c)
        {
            v->push_back(osg::Vec3(x, corners[c].x(), corners[c].y()));
            n->push_back(osg::Vec3(end == 0 ? -1.0f : 1.0f, 0, 0));
        }
        for (unsigned int idx : {0u, 1u, 2u, 0u, 2u, 3u})
            e->push_back(base + idx);
    }
    g->setVertexArray(v.get());
    g->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(e.get());
    return g;
}

} // namespace testsupport
