# Compile-time checks (label `static`): the concepts accept what they should and reject what they
# should. test_static_concepts passes by compiling (its static_asserts) and then runs as a trivial
# Catch2 test. static.rejects_* compile a source that MUST NOT compile (-fsyntax-only, outside the
# build tree) and pass only when the diagnostic names the violated concept. Their positive
# controls, the same sources with SECTAN_STATIC_CONTROL defined, are part of the normal build, so
# a broken include or a typo cannot make a rejection test pass.
sectan_add_test(test_static_concepts SOURCES concepts.cpp LABELS static)

set(_rejections solve_without_derivative Resistance solve_with_bad_forcing Forcing)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    while(_rejections)
        list(POP_FRONT _rejections check concept)
        add_library(static_${check}_control OBJECT ${check}.cpp)
        target_link_libraries(static_${check}_control PRIVATE sectan::sectan)
        target_compile_definitions(static_${check}_control PRIVATE SECTAN_STATIC_CONTROL)
        set(_includes "$<TARGET_PROPERTY:sectan::sectan,INTERFACE_INCLUDE_DIRECTORIES>"
                      "$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>")
        add_test(NAME static.rejects_${check}
            COMMAND "${CMAKE_CXX_COMPILER}" -std=c++20 -fsyntax-only "-I$<JOIN:${_includes},;-I>"
                    "${CMAKE_CURRENT_SOURCE_DIR}/${check}.cpp"
            COMMAND_EXPAND_LISTS)
        # Pass = the compiler rejected the call AND said which concept failed.
        set_tests_properties(static.rejects_${check} PROPERTIES
            LABELS static TIMEOUT 300 PASS_REGULAR_EXPRESSION
            "satisfaction of [^A-Za-z]*${concept}<|does not satisfy '${concept}'")
    endwhile()
endif()

# The layers of include/sectan (numeric -> models -> engine -> front ends -> backends -> ship ->
# diagnosis): every include points downwards, detail/ folders stay private to their component,
# ship/ and diagnosis/ use the public API only. cmake/sectan_layer_check.cmake says which header
# is in which layer.
add_test(NAME static.layers
    COMMAND "${CMAKE_COMMAND}" "-DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include" -P "${PROJECT_SOURCE_DIR}/cmake/sectan_layer_check.cmake")
set_tests_properties(static.layers PROPERTIES LABELS static)
# Its control: a tree with an upward include, another component's detail/ and a core internal
# used from ship/ must be rejected, each by name.
add_test(NAME static.layers_rejects
    COMMAND "${CMAKE_COMMAND}" "-DINCLUDE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/layers_violation" -P "${PROJECT_SOURCE_DIR}/cmake/sectan_layer_check.cmake")
set_tests_properties(static.layers_rejects PROPERTIES LABELS static
    PASS_REGULAR_EXPRESSION "numeric/upward.hpp \\(layer 1\\) includes sectan/engine/engine.hpp.*ship/internal.hpp includes sectan/fleet/detail/pass.hpp: the internals of fleet.*ship/internal.hpp uses a core internal")

# The presets: a test a test preset runs by name is built by its build preset (the fma preset
# once named test_core_corrected without building it). Its control: a copy missing one target.
add_test(NAME static.presets
    COMMAND "${CMAKE_COMMAND}" "-DPRESETS=${PROJECT_SOURCE_DIR}/CMakePresets.json" -P "${PROJECT_SOURCE_DIR}/cmake/sectan_presets_check.cmake")
set_tests_properties(static.presets PROPERTIES LABELS static)
add_test(NAME static.presets_rejects
    COMMAND "${CMAKE_COMMAND}" "-DPRESETS=${CMAKE_CURRENT_SOURCE_DIR}/presets_violation.json" -P "${PROJECT_SOURCE_DIR}/cmake/sectan_presets_check.cmake")
set_tests_properties(static.presets_rejects PROPERTIES LABELS static
    PASS_REGULAR_EXPRESSION "test preset 'fma' runs 'test_b', which build preset of 'fma' does not build")
