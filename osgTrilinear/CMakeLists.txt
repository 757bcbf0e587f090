set(OSGTRILINEAR_MATH_HEADERS
    include/osgTrilinear/math/Types
    include/osgTrilinear/math/Cuboid
    include/osgTrilinear/math/Grid
    include/osgTrilinear/math/Compose
    include/osgTrilinear/math/Inverse
    include/osgTrilinear/math/Deformations
)
set(OSGTRILINEAR_HEADERS
    include/osgTrilinear/Export
    include/osgTrilinear/Version
)
set(OSGTRILINEAR_SOURCES
    src/Version.cpp
    src/math/Types.cpp
    src/math/Cuboid.cpp
    src/math/Grid.cpp
    src/math/Compose.cpp
    src/math/Inverse.cpp
    src/math/Deformations.cpp
)

add_library(osgTrilinear SHARED ${OSGTRILINEAR_SOURCES} ${OSGTRILINEAR_HEADERS} ${OSGTRILINEAR_MATH_HEADERS})
add_library(osgTrilinear::osgTrilinear ALIAS osgTrilinear)
target_compile_definitions(osgTrilinear PRIVATE OSGTRILINEAR_LIBRARY
    OSGTRILINEAR_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(osgTrilinear PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(osgTrilinear PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(osgTrilinear SYSTEM PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(osgTrilinear PUBLIC glm::glm ${OPENSCENEGRAPH_LIBRARIES})

install(TARGETS osgTrilinear EXPORT osgTrilinearTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/osgTrilinear DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
