# Microbenchmarks (Google Benchmark from Debian): built with the project, never run by the tests.
find_package(benchmark REQUIRED CONFIG)
add_executable(rbc_bench bench_energy.cpp)
target_link_libraries(rbc_bench PRIVATE rbc_solver benchmark::benchmark rbc_warnings)
