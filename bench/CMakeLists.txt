# sectan benchmarks (issue 4): Google Benchmark, sectan against CVODE. Built when
# SECTAN_BUILD_BENCHMARKS=ON (the top level finds `benchmark`); run everything with bench/run.sh.
#
# One executable, one suite per source file. A new suite is a new .cpp file here that ends with
# SECTAN_BENCH_SUITE("name", fn) (see harness.hpp); bench/analyze.py tabulates it by the first
# component of its benchmark names (bench_stepper.cpp: the stepper and fleet benchmarks of
# issue 5, item 6, with the explicit-Euler floor measured in the same run).
find_package(benchmark REQUIRED)

set(SECTAN_BENCH_SOURCES
    bench_main.cpp
    example1.cpp
    ship.cpp
    tanker.cpp
    sampled.cpp
    evaluation.cpp
    scaling.cpp
    bench_stepper.cpp
    bench_mixed.cpp
    riccati.cpp
)

if(TARGET sectan::cvode)
    add_executable(sectan_bench ${SECTAN_BENCH_SOURCES})
    target_link_libraries(sectan_bench PRIVATE sectan::sectan sectan::cvode benchmark::benchmark)
    target_compile_features(sectan_bench PRIVATE cxx_std_20)
    # Benchmarks are meaningless unoptimised: default to -O2 when no build type is given.
    if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
        target_compile_options(sectan_bench PRIVATE -O2 -DNDEBUG)
    endif()
    # A fixed workload for callgrind instruction counts (docs/benchmarks.md, "Where the time goes").
    add_executable(sectan_profile_solve profile_solve.cpp)
    target_link_libraries(sectan_profile_solve PRIVATE sectan::sectan)
    target_compile_features(sectan_profile_solve PRIVATE cxx_std_20)
else()
    message(WARNING "sectan: the benchmarks compare against CVODE and need sectan::cvode (SUNDIALS); skipped")
endif()
