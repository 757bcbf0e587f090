# A tiny outside project: what a user of the installed nodekit writes.
cmake_minimum_required(VERSION 3.25)
project(osgTrilinearInstallCheck LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(osgTrilinear REQUIRED)
find_package(osgTrilinear REQUIRED) # a second find must be harmless

add_executable(osgtrilinear_install_check main.cpp)
target_link_libraries(osgtrilinear_install_check PRIVATE osgTrilinear::osgTrilinear)
# The package's version file must agree with the library it installed.
target_compile_definitions(osgtrilinear_install_check PRIVATE
    EXPECTED_VERSION="${osgTrilinear_VERSION}")
