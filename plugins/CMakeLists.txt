# SPDX-License-Identifier: MIT
# The osgDB plugins: the serializers of the nodes (osgdb_serializers_osgtrilinear, for .osgt,
# .osgb and .osgx) and the .deform pseudo-loader (osgdb_deform).
#
# In the build tree they land in <build>/lib/osgPlugins-<OSG version>/, where
# OSG_LIBRARY_PATH=<build>/lib finds them; their RUNPATH finds the nodekit in <build>/lib.
# cmake --install puts them in OSGTRILINEAR_PLUGIN_INSTALL_DIR, by default
# <libdir>/osgPlugins-<OSG version> of the prefix: OpenSceneGraph's own plugin folder when the
# prefix is OpenSceneGraph's (/usr on Debian), otherwise a folder for OSG_LIBRARY_PATH=<prefix>/<libdir>.

set(OSGTRILINEAR_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/${OSGTRILINEAR_OSG_PLUGIN_DIR})

# The serializers, as an object library: the plugin and the fuzzer link the same objects.
add_library(osgTrilinearSerializers OBJECT
    serializers/osgTrilinear/SerializerUtil.h
    serializers/osgTrilinear/AnchorValues.h
    serializers/osgTrilinear/AttachmentProperties.h
    serializers/osgTrilinear/DeformationNode.cpp
    serializers/osgTrilinear/TrilinearTransform.cpp
    serializers/osgTrilinear/DeformationGrid.cpp
    serializers/osgTrilinear/Anchor.cpp
    serializers/osgTrilinear/AnchorArray.cpp
    serializers/osgTrilinear/Attachment.cpp
    serializers/osgTrilinear/UpdateAttachment.cpp
    serializers/osgTrilinear/LateHostCheck.cpp
    serializers/osgTrilinear/UpdateLattice.cpp
    serializers/osgTrilinear/PlayingAnimationManager.cpp
    serializers/osgTrilinear/LibraryWrapper.cpp
)
set_target_properties(osgTrilinearSerializers PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(osgTrilinearSerializers PUBLIC osgTrilinear::osgTrilinear osgTrilinear::Attachment
    osgTrilinear::Lattice)

function(osgtrilinear_add_plugin target)
    add_library(${target} MODULE ${ARGN})
    target_link_libraries(${target} PRIVATE osgTrilinear::osgTrilinear osgTrilinear::Attachment
        osgTrilinear::Lattice)
    set_target_properties(${target} PROPERTIES
        PREFIX ""
        LIBRARY_OUTPUT_DIRECTORY ${OSGTRILINEAR_PLUGIN_OUTPUT_DIR}
        CXX_VISIBILITY_PRESET hidden
        VISIBILITY_INLINES_HIDDEN ON
        BUILD_RPATH "${CMAKE_BINARY_DIR}/lib"
        INSTALL_RPATH "$ORIGIN/..")
    install(TARGETS ${target} LIBRARY DESTINATION ${OSGTRILINEAR_PLUGIN_INSTALL_DIR})
endfunction()

osgtrilinear_add_plugin(osgdb_serializers_osgtrilinear
    $<TARGET_OBJECTS:osgTrilinearSerializers>)
# The wrappers register themselves from static constructors: every object must be linked.
add_dependencies(osgdb_serializers_osgtrilinear osgTrilinearSerializers)

# Its specifications ("twist(90,y)") are the math core's (<osgTrilinear/math/DeformSpec>).
osgtrilinear_add_plugin(osgdb_deform
    deform/ReaderWriterDeform.cpp
)

# libFuzzer target (clang only; configure a separate build with
# -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined).
option(OSGTRILINEAR_BUILD_FUZZERS "Build the libFuzzer target of the serializers (clang)" OFF)
if(OSGTRILINEAR_BUILD_FUZZERS)
    add_subdirectory(fuzz)
endif()
