# Tests of the CVODE backend (sectan::cvode) and the containment campaign that uses it.

sectan_add_test(test_cvode_accuracy SOURCES test_cvode_accuracy.cpp LIBRARIES sectan::cvode LABELS cvode)
sectan_add_test(test_cvode_errors SOURCES test_cvode_errors.cpp LIBRARIES sectan::cvode LABELS cvode)
sectan_add_test(test_cvode_solver SOURCES test_cvode_solver.cpp LIBRARIES sectan::cvode LABELS cvode)
sectan_add_test(test_containment_regressions SOURCES test_containment_regressions.cpp
    LIBRARIES sectan::cvode LABELS cvode property)

# The campaign: SECTAN_CONTAINMENT_COUNT problems (seeded, reproducible) in one ctest test.
set(SECTAN_CONTAINMENT_COUNT 10000 CACHE STRING "Problems in the containment campaign test (label property)")
set(SECTAN_CONTAINMENT_SEED 20261214 CACHE STRING "Seed of the containment campaign")
sectan_add_test(test_cvode_containment SOURCES test_containment.cpp LIBRARIES sectan::cvode
    LABELS cvode property TIMEOUT 900)
set_property(TEST test_cvode_containment PROPERTY ENVIRONMENT
    "SECTAN_CONTAINMENT_COUNT=${SECTAN_CONTAINMENT_COUNT}" "SECTAN_CONTAINMENT_SEED=${SECTAN_CONTAINMENT_SEED}")

# The same campaign's piecewise-constant problems under bracket_order::riccati.
sectan_add_test(test_cvode_containment_riccati SOURCES test_containment_riccati.cpp LIBRARIES sectan::cvode
    LABELS cvode property TIMEOUT 900)
set_property(TEST test_cvode_containment_riccati PROPERTY ENVIRONMENT
    "SECTAN_CONTAINMENT_COUNT=${SECTAN_CONTAINMENT_COUNT}" "SECTAN_CONTAINMENT_SEED=${SECTAN_CONTAINMENT_SEED}")

# Opt-in: 1,000,000 problems (ctest -L property-long after configuring with -DSECTAN_CONTAINMENT_LONG=ON).
option(SECTAN_CONTAINMENT_LONG "Register the 1,000,000-problem containment campaign (label property-long)" OFF)
if(SECTAN_CONTAINMENT_LONG)
    add_test(NAME test_cvode_containment_long COMMAND test_cvode_containment)
    set_tests_properties(test_cvode_containment_long PROPERTIES LABELS "property-long" TIMEOUT 86400
        ENVIRONMENT "SECTAN_CONTAINMENT_COUNT=1000000;SECTAN_CONTAINMENT_PROGRESS=10000;SECTAN_CONTAINMENT_SEED=${SECTAN_CONTAINMENT_SEED}")
endif()
