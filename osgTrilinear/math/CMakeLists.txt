# SPDX-License-Identifier: MIT
# The math core (osgTrilinear::math): cuboids, grids, composition, bounds, inverse and the
# analytic deformations (and their text form, DeformSpec), in double precision, on GLM and the
# standard library only.

set(OSGTRILINEAR_MATH_HEADERS
    include/osgTrilinear/math/Export
    include/osgTrilinear/math/Types
    include/osgTrilinear/math/Cuboid
    include/osgTrilinear/math/Grid
    include/osgTrilinear/math/Cubic
    include/osgTrilinear/math/Compose
    include/osgTrilinear/math/Inverse
    include/osgTrilinear/math/Deformations
    include/osgTrilinear/math/Bounds
    include/osgTrilinear/math/DeformSpec
)
set(OSGTRILINEAR_MATH_SOURCES
    src/Types.cpp
    src/Cuboid.cpp
    src/Grid.cpp
    src/GridBatch.cpp
    src/GridBatch.h
    src/Cubic.cpp
    src/Compose.cpp
    src/Inverse.cpp
    src/Deformations.cpp
    src/Bounds.cpp
    src/DeformSpec.cpp
)
# The math core: GLM and the standard library only. Its library is linked with --no-undefined
# (a call into OpenSceneGraph fails the link), and an OpenSceneGraph include fails the configure.
foreach(file ${OSGTRILINEAR_MATH_HEADERS} ${OSGTRILINEAR_MATH_SOURCES})
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${file} osg_includes
        REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](osg|OpenThreads)[A-Za-z]*/")
    list(FILTER osg_includes EXCLUDE REGEX "osgTrilinear/math/")
    if(osg_includes)
        message(FATAL_ERROR "${file}: the math core must not include OpenSceneGraph or the nodes: "
            "${osg_includes}")
    endif()
endforeach()
osgtrilinear_part_library(osgTrilinearMath NAME math DEFINE OSGTRILINEAR_MATH_LIBRARY
    SOURCES ${OSGTRILINEAR_MATH_SOURCES} ${OSGTRILINEAR_MATH_HEADERS})
target_link_libraries(osgTrilinearMath PUBLIC glm::glm)
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    target_link_options(osgTrilinearMath PRIVATE "LINKER:--no-undefined")
endif()

