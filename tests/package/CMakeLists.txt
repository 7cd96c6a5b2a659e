# Package tests (label `package`): sectan as consumers see it.
#   package.install            installs this build tree into a scratch prefix (fixture setup)
#   package.find_package       find_package(sectan CONFIG REQUIRED), build and run the quickstart
#   package.find_package_cvode find_package(sectan CONFIG REQUIRED COMPONENTS cvode), if built
#   package.find_package_diagnosis  the same with COMPONENTS diagnosis, if built
#   package.add_subdirectory   add_subdirectory(<sectan source>) with the options at their defaults
# Consumers are configured from scratch with this build's generator, compiler, flags and config.
set(_work "${CMAKE_CURRENT_BINARY_DIR}/work")
set(_prefix "${_work}/prefix")
set(_driver "${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake")
# The dependencies (Eigen, SUNDIALS, ...) are found where this build found them: its
# CMAKE_PREFIX_PATH goes to the consumers ("|"-separated), so e.g. a build against a SUNDIALS 7
# prefix is consumed with that SUNDIALS, not with the system's.
string(REPLACE ";" "|" _dependency_prefixes "${CMAKE_PREFIX_PATH}")
set(_common
    "-DDEPENDENCY_PREFIXES=${_dependency_prefixes}"
    "-DGENERATOR=${CMAKE_GENERATOR}"
    "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
    "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    "-DCONFIG=$<CONFIG>")

# sectan_package_test(<name> <consumer folder> <driver args>...)
function(sectan_package_test name folder)
    add_test(NAME package.${name}
        COMMAND "${CMAKE_COMMAND}" -DMODE=consume ${_common}
            "-DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/${folder}" "-DBINARY_DIR=${_work}/${folder}"
            ${ARGN} -P "${_driver}")
    set_tests_properties(package.${name} PROPERTIES LABELS package TIMEOUT 600)
endfunction()

if(SECTAN_INSTALL)
    add_test(NAME package.install
        COMMAND "${CMAKE_COMMAND}" -DMODE=install "-DBUILD_DIR=${PROJECT_BINARY_DIR}"
            "-DPREFIX=${_prefix}" "-DCMAKEDIR=${SECTAN_INSTALL_CMAKEDIR}" -DCONFIG=$<CONFIG>
            -P "${_driver}")
    set_tests_properties(package.install PROPERTIES
        LABELS package TIMEOUT 600 FIXTURES_SETUP sectan_installed)

    sectan_package_test(find_package find_package "-DPREFIX=${_prefix}")
    set_tests_properties(package.find_package PROPERTIES FIXTURES_REQUIRED sectan_installed)
    if(TARGET sectan_cvode)
        # The consumer must find the SUNDIALS this build was configured with.
        sectan_package_test(find_package_cvode find_package_cvode "-DPREFIX=${_prefix}"
            "-DEXPECTED_SUNDIALS_VERSION=${SUNDIALS_VERSION}")
        set_tests_properties(package.find_package_cvode PROPERTIES FIXTURES_REQUIRED sectan_installed)
    endif()
    if(TARGET sectan_diagnosis)
        sectan_package_test(find_package_diagnosis find_package_diagnosis "-DPREFIX=${_prefix}")
        set_tests_properties(package.find_package_diagnosis PROPERTIES FIXTURES_REQUIRED sectan_installed)
    endif()
endif()

sectan_package_test(add_subdirectory add_subdirectory "-DSECTAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
