# The lattice (osgTrilinear::Lattice): the cage that draws a deformation's control points, the
# interactive editor (osgGA) and keyframed lattices (osgAnimation). A library of its own, so that
# the nodes depend on osg, osgUtil and osgDB only.
set(OSGTRILINEAR_LATTICE_HEADERS
    include/osgTrilinear/LatticeExport
    include/osgTrilinear/LatticeCage
    include/osgTrilinear/LatticeEditor
    include/osgTrilinear/UpdateLattice
)
set(OSGTRILINEAR_LATTICE_SOURCES
    src/LatticeCage.cpp
    src/LatticeEditor.cpp
    src/UpdateLattice.cpp
)
add_library(osgTrilinearLattice SHARED ${OSGTRILINEAR_LATTICE_SOURCES}
    ${OSGTRILINEAR_LATTICE_HEADERS})
add_library(osgTrilinear::Lattice ALIAS osgTrilinearLattice)
set_target_properties(osgTrilinearLattice PROPERTIES EXPORT_NAME Lattice)
target_compile_definitions(osgTrilinearLattice PRIVATE OSGTRILINEAR_LATTICE_LIBRARY)
osgtrilinear_library_properties(osgTrilinearLattice)
target_include_directories(osgTrilinearLattice PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(osgTrilinearLattice PUBLIC osgTrilinear)
install(TARGETS osgTrilinearLattice EXPORT osgTrilinearTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/osgTrilinear DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
