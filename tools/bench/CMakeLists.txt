# Microbenchmarks (Google Benchmark from Debian): built with the project, never run by the tests.
find_package(benchmark REQUIRED CONFIG)
add_executable(rbc_bench bench_energy.cpp bench_memory.cpp)
target_link_libraries(rbc_bench PRIVATE rbc_solver benchmark::benchmark rbc_warnings)

# The stability certificate's eigen-solver against Spectra's Lanczos (header-only, optional).
add_executable(rbc_bench_stability bench_stability.cpp)
target_link_libraries(rbc_bench_stability PRIVATE rbc_config rbc_solver rbc_warnings)
