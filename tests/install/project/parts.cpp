// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Built against osgTrilinear::Lattice and osgTrilinear::Attachment alone: a cage around a grid
// and an anchor, each library reached through its own target (the OpenSceneGraph libraries
// each one needs come with it).
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/attachment/Anchor>
#include <osgTrilinear/lattice/LatticeCage>

#include <cstdio>
#include <string>

int main()
{
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
    osg::ref_ptr<osgTrilinear::LatticeCage> cage = new osgTrilinear::LatticeCage(grid.get());
    osg::ref_ptr<osgTrilinear::Anchor> anchor = new osgTrilinear::Anchor;
    const bool ok =
        cage->getDeformation() == grid.get() && std::string(anchor->className()) == "Anchor";
    std::printf("%s: the lattice and attachment libraries link on their own\n",
                ok ? "OK" : "FAILED");
    return ok ? 0 : 1;
}
