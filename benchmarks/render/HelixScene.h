// SPDX-License-Identifier: MIT
// The helix of small spheres the cull experiments draw (CullExperiment.cpp,
// TwoCamerasExperiment.cpp): the variants as the children of one osg::Switch.
#pragma once

#include "RenderBenchmark.h"

#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/headless/Headless>

#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osg/Switch>

#include <vector>

namespace renderbench
{

const double HelixRadius = 15.0, HelixHeight = 30.0, Turns = 10.0, SphereRadius = 0.5;

// The variants: child i of the switch is variant i.
enum HelixVariant
{
    PlainM = 0,
    PlainMU = 1,
    GridM = 2,
    GridL = 3,
    GridN = 4,
    VariantCount = 5
};

struct HelixScene
{
    osg::ref_ptr<osg::Geometry> sphere;
    std::vector<osg::Vec3d> centres;
    osg::ref_ptr<osg::Group> plain; ///< variant M, also the scene the view homes on
    osg::ref_ptr<osg::Switch> sw;
    std::vector<osg::ref_ptr<osgTrilinear::TrilinearTransform>> nonLinearNodes; ///< of GN

    /** perObjectUniform: each MatrixTransform gets a StateSet with a vec3[10] uniform of its
     *  own (what an application does for per-object parameters in plain OSG). */
    void addMatrixHelix(osg::Group* g, bool perObjectUniform = false) const
    {
        const double r = SphereRadius;
        for (const osg::Vec3d& c : centres)
        {
            osg::ref_ptr<osg::MatrixTransform> mt =
                new osg::MatrixTransform(osg::Matrixd::scale(r, r, r) * osg::Matrixd::translate(c));
            if (perObjectUniform)
            {
                osg::ref_ptr<osg::Uniform> u =
                    new osg::Uniform(osg::Uniform::FLOAT_VEC3, "bench_objectParameters", 10);
                for (unsigned int i = 0; i < 10; ++i)
                    u->setElement(i, osg::Vec3f(c) * float(i));
                mt->getOrCreateStateSet()->addUniform(u.get());
            }
            mt->addChild(sphere.get());
            g->addChild(mt.get());
        }
    }

    // Each sphere under a TrilinearTransform on its bounding cube; non-linear: corner 7 moved
    // by 0.1 of the sphere radius.
    void addTrilinearHelix(osg::Group* g, bool nonLinear)
    {
        const osg::BoundingBoxd unitBox(-1, -1, -1, 1, 1, 1);
        const double r = SphereRadius;
        for (const osg::Vec3d& c : centres)
        {
            osg::ref_ptr<osgTrilinear::TrilinearTransform> tt =
                new osgTrilinear::TrilinearTransform;
            tt->setDomain(unitBox);
            for (unsigned int k = 0; k < 8; ++k)
            {
                osg::Vec3d corner = c + unitBox.corner(k) * r;
                if (nonLinear && k == 7)
                    corner += osg::Vec3d(0.1, 0.1, 0.1) * r; // a little non-linear
                tt->setCorner(k, corner);
            }
            tt->addChild(sphere.get());
            g->addChild(tt.get());
            if (nonLinear)
                nonLinearNodes.push_back(tt);
        }
    }
};

/** The helix of cfg.helixCount spheres in every variant, below the global twist grid where the
 *  variant says so. */
HelixScene buildHelix(const Config& cfg);

/** A headless viewer of the cull experiments (cfg's cull size, no read-back, camera stats on) in
 *  a threading model, its view homed on the undeformed helix (the twist keeps it in the same
 *  cylinder) and kept; null (said) when no context could be made. Its scene is then the
 *  caller's. */
osg::ref_ptr<osgTrilinear::HeadlessViewer>
makeHelixViewer(const Config& cfg, const HelixScene& scene,
                osgViewer::ViewerBase::ThreadingModel model);

} // namespace renderbench
