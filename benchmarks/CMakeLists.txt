# Benchmarks (Google Benchmark); not part of the tests. Build them in Release.
add_executable(osgtrilinear_bench_math osgtrilinear_bench_math.cpp)
target_link_libraries(osgtrilinear_bench_math PRIVATE osgTrilinear::osgTrilinear benchmark::benchmark)
