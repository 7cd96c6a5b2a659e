# Tests of the stepping API (sectan::stepper, sectan::fleet) and the ship models
# (sectan::ship, issue 5). Label `stepper`; the CVODE containment test needs sectan::cvode.

foreach(_t test_stepper_solve test_stepper_state test_stepper_alloc test_stepper_fleet test_stepper_compact
        test_ship_resistance_table test_ship_surge_model)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${_t}.cpp")
        sectan_add_test(${_t} SOURCES ${_t}.cpp LABELS stepper)
    endif()
endforeach()
if(TARGET sectan::cvode)
    # The mixed-hull fleet against the Riccati closed form (l = 2) and CVODE (l = 2.2).
    sectan_add_test(test_fleet_mixed SOURCES test_fleet_mixed.cpp LIBRARIES sectan::cvode LABELS stepper cvode)
endif()
if(TARGET sectan::cvode)
    # The Riccati order in stepper and fleet: containment against CVODE, y^2 at rounding level.
    sectan_add_test(test_stepper_riccati SOURCES test_stepper_riccati.cpp LIBRARIES sectan::cvode LABELS stepper cvode)
endif()
if(TARGET sectan::cvode AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/test_stepper_containment.cpp")
    sectan_add_test(test_stepper_containment SOURCES test_stepper_containment.cpp
        LIBRARIES sectan::cvode LABELS stepper cvode)
endif()
