find_package(GTest REQUIRED)
include(GoogleTest)

# Pure tests (no GL context): one executable per library folder.
add_executable(osgTrilinearMathTest
    math/CuboidTest.cpp
)
target_link_libraries(osgTrilinearMathTest PRIVATE osgTrilinear::osgTrilinear GTest::gtest_main)
gtest_discover_tests(osgTrilinearMathTest DISCOVERY_TIMEOUT 60)
