# sectan_add_header_check(<test name>): every public header must compile on its own (what an
# installed consumer does when it includes just that header). One generated TU per header, in
# EXCLUDE_FROM_ALL object libraries, built by a ctest test so that a header that is not yet
# self-contained fails one test instead of everybody's build. Headers are grouped by the target
# they may use: sectan/diagnosis/* -> sectan::diagnosis, sectan/cvode.hpp and
# sectan/cvode/* -> sectan::cvode, everything else -> sectan::sectan only.
function(sectan_add_header_check test_name)
    set(_inc "${PROJECT_SOURCE_DIR}/include")
    file(GLOB_RECURSE _headers RELATIVE "${_inc}" CONFIGURE_DEPENDS "${_inc}/sectan/*.hpp")
    set(_targets "")
    foreach(_h IN LISTS _headers)
        if(_h MATCHES "^sectan/diagnosis/")
            set(_group diagnosis)
        elseif(_h MATCHES "^sectan/(cvode\\.hpp|cvode/|ship/cvode_)")
            set(_group cvode)
        else()
            set(_group sectan)
        endif()
        if(NOT _group STREQUAL "sectan" AND NOT TARGET sectan_${_group})
            continue()
        endif()
        string(MAKE_C_IDENTIFIER "${_h}" _id)
        set(_tu "${CMAKE_CURRENT_BINARY_DIR}/header_check/${_id}.cpp")
        file(CONFIGURE OUTPUT "${_tu}" CONTENT "#include <${_h}>\n")
        list(APPEND _sources_${_group} "${_tu}")
    endforeach()
    foreach(_group IN ITEMS sectan cvode diagnosis)
        if(_sources_${_group})
            add_library(sectan_header_check_${_group} OBJECT EXCLUDE_FROM_ALL ${_sources_${_group}})
            target_link_libraries(sectan_header_check_${_group} PRIVATE sectan::${_group})
            list(APPEND _targets sectan_header_check_${_group})
        endif()
    endforeach()
    if(_targets)
        set(_keep_going "")
        if(CMAKE_GENERATOR MATCHES "Ninja")
            set(_keep_going -- -k 0) # report every header that fails, not just the first
        endif()
        add_test(NAME ${test_name}
            COMMAND "${CMAKE_COMMAND}" --build "${PROJECT_BINARY_DIR}" --config $<CONFIG> --target ${_targets}
                ${_keep_going})
        set_tests_properties(${test_name} PROPERTIES LABELS static TIMEOUT 900)
    endif()
endfunction()
