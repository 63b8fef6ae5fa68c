# Micro-benchmarks (Google Benchmark). Run: make bench, or
# build/release/bench/shakedem_bench --benchmark_filter=Column
add_executable(shakedem_bench bench_engine.cpp)
target_link_libraries(shakedem_bench PRIVATE shakedem benchmark::benchmark benchmark::benchmark_main shakedem_warnings)

# The 3D vibrated bed, timed (issue 6): one JSON line; bench/compare-lammps-bed.sh runs it next to LAMMPS.
add_executable(bench_bed bench_bed.cpp)
target_link_libraries(bench_bed PRIVATE shakedem shakedem_warnings)

# What a second thread can give on this machine at all (compute, streaming, barrier cost): bench/RESULTS.md.
add_executable(two_core_check two_core_check.cpp)
target_link_libraries(two_core_check PRIVATE shakedem shakedem_warnings)
