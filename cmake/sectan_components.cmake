# The optional, header-only components. Each is created only when its dependencies are found;
# otherwise a warning says what is missing and the core still configures.

# SUNDIALS (6.x and 7.x) targets that the CVODE backend uses. SUNDIALS 6 aliases these names to
# the *_shared libraries; SUNDIALS 7 defines them directly (plus SUNDIALS::core, linked by cvode).
set(SECTAN_SUNDIALS_TARGETS SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
    SUNDIALS::sunlinsoldense)

# sectan::cvode: CVODE reference solutions (header <sectan/cvode.hpp>).
macro(sectan_add_cvode_component)
    if(SECTAN_WITH_CVODE)
        find_package(SUNDIALS CONFIG QUIET)
        if(NOT SUNDIALS_FOUND)
            message(WARNING "sectan: SUNDIALS not found (Debian: libsundials-dev); sectan::cvode skipped")
        elseif(SUNDIALS_VERSION VERSION_LESS 6)
            message(WARNING "sectan: SUNDIALS ${SUNDIALS_VERSION} is older than 6 (SUNContext); sectan::cvode skipped")
        else()
            set(_sectan_missing "")
            foreach(_t IN LISTS SECTAN_SUNDIALS_TARGETS)
                if(NOT TARGET ${_t})
                    list(APPEND _sectan_missing ${_t})
                endif()
            endforeach()
            if(_sectan_missing)
                message(WARNING "sectan: SUNDIALS lacks ${_sectan_missing}; sectan::cvode skipped")
            else()
                add_library(sectan_cvode INTERFACE)
                add_library(sectan::cvode ALIAS sectan_cvode)
                set_target_properties(sectan_cvode PROPERTIES EXPORT_NAME cvode)
                target_link_libraries(sectan_cvode INTERFACE sectan::sectan ${SECTAN_SUNDIALS_TARGETS})
                message(STATUS "sectan: sectan::cvode enabled (SUNDIALS ${SUNDIALS_VERSION})")
            endif()
            unset(_sectan_missing)
        endif()
    endif()
endmacro()

# sectan::diagnosis: the sim-to-real gap diagnosis (fits with Ceres, reports with nlohmann-json).
macro(sectan_add_diagnosis_component)
    find_package(Ceres 2 QUIET)
    find_package(nlohmann_json 3 QUIET)
    find_package(CLI11 QUIET) # for tools/ only; found here so the top level can check it
    # libcsv (Debian libcsv-dev) splits the trial CSV; it ships no CMake config.
    find_path(SECTAN_LIBCSV_INCLUDE_DIR csv.h)
    find_library(SECTAN_LIBCSV_LIBRARY NAMES csv)
    find_package(muparser QUIET) # --derive expressions (Debian libmuparser-dev)
    if(NOT TARGET sectan_cvode)
        message(WARNING "sectan: sectan::diagnosis needs sectan::cvode (SUNDIALS); skipped")
    elseif(NOT Ceres_FOUND)
        message(WARNING "sectan: Ceres not found (Debian: libceres-dev); sectan::diagnosis skipped")
    elseif(NOT nlohmann_json_FOUND)
        message(WARNING "sectan: nlohmann_json not found (Debian: nlohmann-json3-dev); sectan::diagnosis skipped")
    elseif(NOT SECTAN_LIBCSV_INCLUDE_DIR OR NOT SECTAN_LIBCSV_LIBRARY)
        message(WARNING "sectan: libcsv not found (Debian: libcsv-dev); sectan::diagnosis skipped")
    elseif(NOT TARGET muparser::muparser)
        message(WARNING "sectan: muparser not found (Debian: libmuparser-dev); sectan::diagnosis skipped")
    else()
        add_library(sectan_diagnosis INTERFACE)
        add_library(sectan::diagnosis ALIAS sectan_diagnosis)
        set_target_properties(sectan_diagnosis PROPERTIES EXPORT_NAME diagnosis)
        target_link_libraries(sectan_diagnosis INTERFACE
            sectan::sectan sectan::cvode Ceres::ceres nlohmann_json::nlohmann_json muparser::muparser
            $<BUILD_INTERFACE:${SECTAN_LIBCSV_LIBRARY}> $<INSTALL_INTERFACE:csv>)
        target_include_directories(sectan_diagnosis SYSTEM INTERFACE $<BUILD_INTERFACE:${SECTAN_LIBCSV_INCLUDE_DIR}>)
        message(STATUS "sectan: sectan::diagnosis enabled (Ceres ${Ceres_VERSION})")
    endif()
endmacro()
