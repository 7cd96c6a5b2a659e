# Driver of the package tests, run as `cmake -DMODE=... -P run_consumer.cmake`.
#   MODE=install : BUILD_DIR, PREFIX, CMAKEDIR, CONFIG. Installs BUILD_DIR into a fresh PREFIX.
#   MODE=consume : SOURCE_DIR, BINARY_DIR, GENERATOR, MAKE_PROGRAM, CXX_COMPILER, CXX_FLAGS,
#                  LINKER_FLAGS, CONFIG, and PREFIX or SECTAN_SOURCE_DIR; optionally
#                  DEPENDENCY_PREFIXES ("|"-separated, searched after PREFIX, before the system)
#                  and EXPECTED_SUNDIALS_VERSION (passed on as SECTAN_EXPECTED_SUNDIALS_VERSION).
#                  Configures SOURCE_DIR in a fresh BINARY_DIR, builds it and runs its ctest tests.
cmake_minimum_required(VERSION 3.21)

function(run)
    execute_process(COMMAND ${ARGN} COMMAND_ECHO STDOUT RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "command failed (${rc})")
    endif()
endfunction()

set(config_args "")
if(CONFIG)
    set(config_args --config "${CONFIG}")
endif()

if(MODE STREQUAL "install")
    file(REMOVE_RECURSE "${PREFIX}")
    run("${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}" ${config_args})
    foreach(file sectanConfig.cmake sectanConfigVersion.cmake sectanTargets.cmake)
        if(NOT EXISTS "${PREFIX}/${CMAKEDIR}/${file}")
            message(FATAL_ERROR "install did not produce ${CMAKEDIR}/${file}")
        endif()
    endforeach()
elseif(MODE STREQUAL "consume")
    file(REMOVE_RECURSE "${BINARY_DIR}")
    set(args -S "${SOURCE_DIR}" -B "${BINARY_DIR}" -G "${GENERATOR}"
        "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
        "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
        "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}"
        # Only the scratch prefix may provide sectan: no user/system package registry.
        -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
        -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
    if(MAKE_PROGRAM)
        list(APPEND args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
    endif()
    if(CONFIG)
        list(APPEND args "-DCMAKE_BUILD_TYPE=${CONFIG}")
    endif()
    if(PREFIX)
        list(APPEND args "-DCMAKE_PREFIX_PATH=${PREFIX}" "-DSECTAN_EXPECTED_PREFIX=${PREFIX}")
    endif()
    if(SECTAN_SOURCE_DIR)
        list(APPEND args "-DSECTAN_SOURCE_DIR=${SECTAN_SOURCE_DIR}")
    endif()
    if(EXPECTED_SUNDIALS_VERSION)
        list(APPEND args "-DSECTAN_EXPECTED_SUNDIALS_VERSION=${EXPECTED_SUNDIALS_VERSION}")
    endif()
    if(DEPENDENCY_PREFIXES)
        # The environment's CMAKE_PREFIX_PATH is searched after the variable (PREFIX) and before
        # the system prefixes; it uses the platform's path separator.
        if(CMAKE_HOST_WIN32)
            string(REPLACE "|" ";" _deps "${DEPENDENCY_PREFIXES}")
        else()
            string(REPLACE "|" ":" _deps "${DEPENDENCY_PREFIXES}")
        endif()
        if(DEFINED ENV{CMAKE_PREFIX_PATH} AND NOT "$ENV{CMAKE_PREFIX_PATH}" STREQUAL "")
            if(CMAKE_HOST_WIN32)
                string(APPEND _deps ";$ENV{CMAKE_PREFIX_PATH}")
            else()
                string(APPEND _deps ":$ENV{CMAKE_PREFIX_PATH}")
            endif()
        endif()
        set(ENV{CMAKE_PREFIX_PATH} "${_deps}")
    endif()
    run("${CMAKE_COMMAND}" ${args})
    run("${CMAKE_COMMAND}" --build "${BINARY_DIR}" ${config_args})
    run("${CMAKE_CTEST_COMMAND}" --test-dir "${BINARY_DIR}" --output-on-failure --no-tests=error ${config_args})
else()
    message(FATAL_ERROR "MODE must be install or consume, not '${MODE}'")
endif()
