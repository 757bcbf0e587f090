# SPDX-License-Identifier: MIT
# The lattice (osgTrilinear::Lattice): the cage that draws a deformation's control points, the
# interactive editor (osgGA) and keyframed lattices (osgAnimation). A library of its own, so that
# the nodes depend on osg, osgUtil and osgDB only.
set(OSGTRILINEAR_LATTICE_HEADERS
    include/osgTrilinear/lattice/Export
    include/osgTrilinear/lattice/LatticeCage
    include/osgTrilinear/lattice/LatticeEditor
    include/osgTrilinear/lattice/UpdateLattice
)
set(OSGTRILINEAR_LATTICE_SOURCES
    src/LatticeCage.cpp
    src/LatticeEditor.cpp
    src/UpdateLattice.cpp
)
osgtrilinear_part_library(osgTrilinearLattice NAME Lattice DEFINE OSGTRILINEAR_LATTICE_LIBRARY
    SOURCES ${OSGTRILINEAR_LATTICE_SOURCES} ${OSGTRILINEAR_LATTICE_HEADERS})
target_link_libraries(osgTrilinearLattice PUBLIC osgTrilinear
    "$<BUILD_INTERFACE:${OSGGA_LIBRARIES};${OSGVIEWER_LIBRARIES};${OSGANIMATION_LIBRARIES}>")
