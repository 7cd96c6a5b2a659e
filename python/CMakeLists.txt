# The Python package's extension modules (built by scikit-build-core from ../pyproject.toml):
#   sectan._core       solve, solution, stepper, fleet, local models (needs Eigen only)
#   sectan._diagnosis  run_diagnosis and the JSON report (built when Ceres and nlohmann-json are
#                      found; SECTAN_PYTHON_DIAGNOSIS=OFF skips it, ON makes its absence an error)
cmake_minimum_required(VERSION 3.21)
project(sectan_python LANGUAGES CXX)

set(SECTAN_PYTHON_DIAGNOSIS "AUTO" CACHE STRING "Build sectan._diagnosis: AUTO, ON or OFF")

# The library itself: as a subproject its tests, examples, benchmarks, tools and install rules
# default to OFF. SECTAN_WITH_DIAGNOSIS asks for the sectan::diagnosis target without the tools.
if(NOT SECTAN_PYTHON_DIAGNOSIS STREQUAL "OFF")
    set(SECTAN_WITH_DIAGNOSIS ON CACHE BOOL "" FORCE)
endif()
add_subdirectory(.. sectan EXCLUDE_FROM_ALL)

# SKBUILD_SABI_COMPONENT is Development.SABIModule when the wheel is abi3 (wheel.py-api), else
# empty: without it a STABLE_ABI module would be built against the full API and mislabelled.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module ${SKBUILD_SABI_COMPONENT})
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
    OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)

# NOMINSIZE: nanobind_add_module defaults to -Os, which makes solves 2.3-2.5x slower.
nanobind_add_module(_core NOMINSIZE STABLE_ABI src/core.cpp)
target_link_libraries(_core PRIVATE sectan::sectan)
install(TARGETS _core LIBRARY DESTINATION sectan)

if(NOT SECTAN_PYTHON_DIAGNOSIS STREQUAL "OFF")
    if(TARGET sectan::diagnosis)
        nanobind_add_module(_diagnosis NOMINSIZE STABLE_ABI src/diagnosis.cpp)
        target_link_libraries(_diagnosis PRIVATE sectan::diagnosis)
        install(TARGETS _diagnosis LIBRARY DESTINATION sectan)
    elseif(SECTAN_PYTHON_DIAGNOSIS STREQUAL "ON")
        message(FATAL_ERROR "sectan python: SECTAN_PYTHON_DIAGNOSIS=ON but sectan::diagnosis is missing (Ceres, nlohmann-json, SUNDIALS)")
    else()
        message(WARNING "sectan python: sectan::diagnosis not available; sectan.diagnosis will not be built")
    endif()
endif()
