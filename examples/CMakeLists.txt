# Examples: each <name>.cpp of the list below that exists becomes the executable <name>
# (target sectan_example_<name>) and the ctest test example.<name> (label `example`), run in a
# scratch folder build-dir/examples/run/<name>. The test gets SECTAN_DATA_DIR (the shared data
# folder) in its environment; an example that cannot run here (data absent) prints why and
# returns 77, which ctest reports as skipped.
set(SECTAN_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the shared trial data (e.g. kvlcc2-hsva/) used by some examples")
cmake_path(NORMAL_PATH SECTAN_DATA_DIR OUTPUT_VARIABLE _data_dir)

set(SECTAN_EXAMPLES quickstart paper_example1 custom_resistance cvode_reference ship_acceleration
    embed_in_simulator diagnose_kvlcc2)
# The component each example needs beyond sectan::sectan.
set(_needs_cvode_reference sectan::cvode)
set(_needs_ship_acceleration sectan::cvode)
set(_needs_diagnose_kvlcc2 sectan::diagnosis)
# Arguments of an example's ctest run: the test checks that it works, so keep big runs small
# (embed_in_simulator [ships] [seconds]: 1,000 ships for 60 s instead of 10,000 for 600 s).
set(_test_args_embed_in_simulator 1000 60)
# diagnose_kvlcc2 reads the real data; its full run with --check is tests/diagnosis_real's
# diagnosis_real_kvlcc2, so the example test runs it on every 5th sample only.
set(_test_args_diagnose_kvlcc2 --decimate 5)
set(_labels_diagnose_kvlcc2 real-data)

add_custom_target(sectan_examples)
foreach(name IN LISTS SECTAN_EXAMPLES)
    if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp")
        continue()
    endif()
    set(_libs sectan::sectan ${_needs_${name}})
    set(_missing "")
    foreach(lib IN LISTS _libs)
        if(NOT TARGET ${lib})
            list(APPEND _missing ${lib})
        endif()
    endforeach()
    if(_missing)
        message(STATUS "sectan: example ${name} skipped (needs ${_missing})")
        continue()
    endif()

    add_executable(sectan_example_${name} ${name}.cpp)
    set_target_properties(sectan_example_${name} PROPERTIES OUTPUT_NAME ${name})
    target_link_libraries(sectan_example_${name} PRIVATE ${_libs})
    add_dependencies(sectan_examples sectan_example_${name})

    if(SECTAN_TESTS_ENABLED)
        set(_run "${CMAKE_CURRENT_BINARY_DIR}/run/${name}")
        file(MAKE_DIRECTORY "${_run}")
        add_test(NAME example.${name} COMMAND sectan_example_${name} ${_test_args_${name}}
            WORKING_DIRECTORY "${_run}")
        set(_labels example ${_labels_${name}})
        set_tests_properties(example.${name} PROPERTIES
            LABELS "${_labels}" TIMEOUT 300 SKIP_RETURN_CODE 77
            ENVIRONMENT "SECTAN_DATA_DIR=${_data_dir}")
    endif()
endforeach()

# A source here that is not in the list would silently not build: say so.
file(GLOB _sources RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(src IN LISTS _sources)
    string(REGEX REPLACE "\\.cpp$" "" name "${src}")
    if(NOT name IN_LIST SECTAN_EXAMPLES)
        message(AUTHOR_WARNING "examples/${src} is not in SECTAN_EXAMPLES (examples/CMakeLists.txt); not built")
    endif()
endforeach()
