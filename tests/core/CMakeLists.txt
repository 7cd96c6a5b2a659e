# Tests of the core (include/sectan/): lines, the paper's Example 1, the engine, forcing closed
# forms, errors, and a randomized property test against an integrator written in the test
# (label `property`; SECTAN_PROPERTY_COUNT/SEED/FIRST in the environment run other campaigns).
sectan_add_test(test_core_lines SOURCES test_lines.cpp LABELS core)
sectan_add_test(test_core_example1 SOURCES test_example1.cpp LABELS core)
sectan_add_test(test_core_engine SOURCES test_engine.cpp LABELS core)
sectan_add_test(test_core_forcing SOURCES test_forcing.cpp LABELS core)
sectan_add_test(test_core_forcing_derivative SOURCES test_forcing_derivative.cpp LABELS core)
sectan_add_test(test_core_kernels SOURCES test_kernels.cpp LABELS core)
sectan_add_test(test_core_evenly SOURCES test_evenly.cpp LABELS core)
sectan_add_test(test_core_evenly_linear SOURCES test_evenly_linear.cpp LABELS core TIMEOUT 900)
sectan_add_test(test_core_errors SOURCES test_errors.cpp LABELS core)
# The Riccati order; its flow is checked against quad precision (GCC's libquadmath, part of
# build-essential on Debian).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    sectan_add_test(test_core_riccati SOURCES test_riccati.cpp LIBRARIES quadmath LABELS core)
    sectan_add_test(test_core_evenly_riccati SOURCES test_evenly_riccati.cpp LIBRARIES quadmath LABELS core)
endif()
sectan_add_test(test_core_local_models SOURCES test_local_models.cpp LABELS core)
sectan_add_test(test_core_property SOURCES test_property.cpp LABELS core property TIMEOUT 600)
# Autodiff scalars through solve and stepper (ceres::Jet, header-only use of Ceres).
if(TARGET Ceres::ceres)
    sectan_add_test(test_core_jet SOURCES test_jet.cpp LIBRARIES Ceres::ceres LABELS core)
endif()
# The corrected order (defect correction for smooth forcing): Example 1, a containment campaign
# against reference.hpp, fallbacks, the step exponent.
sectan_add_test(test_core_corrected SOURCES test_corrected.cpp LABELS core)
