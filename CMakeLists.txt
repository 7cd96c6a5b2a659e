cmake_minimum_required(VERSION 3.21) # PROJECT_IS_TOP_LEVEL, presets v3

project(sectan
    VERSION 0.1.0
    DESCRIPTION "Guaranteed secant/tangent brackets for y' + R(y) = F(t)"
    LANGUAGES CXX)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")

# Everything beyond the library defaults to ON only when sectan is the top-level project, so a
# parent that uses add_subdirectory() gets just the targets. BUILD_TESTING is never redefined.
option(SECTAN_BUILD_TESTING "Build the sectan tests" ${PROJECT_IS_TOP_LEVEL})
option(SECTAN_BUILD_EXAMPLES "Build the sectan examples" ${PROJECT_IS_TOP_LEVEL})
option(SECTAN_BUILD_BENCHMARKS "Build the benchmarks (needs Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(SECTAN_BUILD_TOOLS "Build sectan::diagnosis and the CLI tools (needs Ceres, nlohmann-json, CLI11)"
    ${PROJECT_IS_TOP_LEVEL})
option(SECTAN_WITH_CVODE "Provide sectan::cvode when SUNDIALS is found" ON)
# sectan::diagnosis without the CLI tools (the Python package's diagnosis module asks for this).
option(SECTAN_WITH_DIAGNOSIS "Provide sectan::diagnosis when Ceres and nlohmann-json are found, even without SECTAN_BUILD_TOOLS" OFF)
option(SECTAN_INSTALL "Generate the install rules" ${PROJECT_IS_TOP_LEVEL})
option(SECTAN_HEADER_CHECK "With the tests: check that every public header compiles on its own" ON)
option(SECTAN_WERROR "Treat warnings in sectan's own tests, examples, benchmarks and tools as errors" OFF)

# --- the header-only core ---------------------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(sectan INTERFACE)
add_library(sectan::sectan ALIAS sectan)
target_compile_features(sectan INTERFACE cxx_std_20)
target_include_directories(sectan INTERFACE
    "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(sectan INTERFACE Eigen3::Eigen)

# --- optional components ----------------------------------------------------------------------
include(sectan_components)
sectan_add_cvode_component()
if(SECTAN_BUILD_TOOLS OR SECTAN_WITH_DIAGNOSIS)
    sectan_add_diagnosis_component()
endif()

# --- install / export -------------------------------------------------------------------------
if(SECTAN_INSTALL)
    include(sectan_install)
endif()

# --- everything else (only when asked for) ----------------------------------------------------
if(SECTAN_BUILD_TESTING OR SECTAN_BUILD_EXAMPLES OR SECTAN_BUILD_BENCHMARKS OR SECTAN_BUILD_TOOLS)
    # Warnings apply to the targets of the folders below, never to consumers of sectan::sectan.
    include(sectan_warnings)
    sectan_enable_warnings()
endif()

if(PROJECT_IS_TOP_LEVEL)
    include(CTest) # defines BUILD_TESTING (ON unless the user says otherwise)
endif()
set(SECTAN_TESTS_ENABLED OFF)
if(SECTAN_BUILD_TESTING AND BUILD_TESTING)
    set(SECTAN_TESTS_ENABLED ON)
endif()

# Google Benchmark is found here so that bench/ and tests/bench_smoke can both rely on it.
set(SECTAN_BENCHMARKS_ENABLED OFF)
if(SECTAN_BUILD_BENCHMARKS)
    find_package(benchmark QUIET)
    if(benchmark_FOUND)
        set(SECTAN_BENCHMARKS_ENABLED ON)
    else()
        message(WARNING "sectan: Google Benchmark not found (Debian: libbenchmark-dev); benchmarks skipped")
    endif()
endif()

# Order matters: examples, bench and tools come before tests so tests can ask `if(TARGET ...)`.
if(SECTAN_BUILD_EXAMPLES)
    add_subdirectory(examples)
endif()
if(SECTAN_BENCHMARKS_ENABLED AND EXISTS "${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt")
    add_subdirectory(bench)
endif()
if(SECTAN_BUILD_TOOLS AND EXISTS "${PROJECT_SOURCE_DIR}/tools/CMakeLists.txt")
    if(TARGET sectan_diagnosis AND TARGET CLI11::CLI11)
        add_subdirectory(tools)
    else()
        message(WARNING "sectan: tools skipped (they need sectan::diagnosis and CLI11; Debian: libcli11-dev)")
    endif()
endif()
if(SECTAN_TESTS_ENABLED)
    add_subdirectory(tests)
endif()
