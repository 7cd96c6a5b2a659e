# The layers of include/sectan, checked (ctest static.layers, cmake -P this file with
# -DINCLUDE_DIR=<include>): every #include <sectan/...> points to the same or a lower layer, a
# component's detail/ folder is included only by that component, and ship/ and diagnosis/ use
# the public API only (no engine/ header, no sectan::detail name).
#
#   0 error.hpp
#   1 numeric/                     interval type, kernels, rounding pads, root finders
#   2 models                       concepts, options, resistance, forcing, sampled_forcing,
#                                  lines, segment
#   3 engine/                      partition, cell, tracker, crossing search, width, make_engine
#   4 front ends                   solution, solve, stepper, fleet (+ fleet/detail), sectan.hpp
#   5 backends                     cvode.hpp (+ cvode/detail)
#   6 ship/
#   7 diagnosis/, diagnosis.hpp
if(NOT INCLUDE_DIR)
    message(FATAL_ERROR "sectan_layer_check: pass -DINCLUDE_DIR=<the include folder>")
endif()

function(_sectan_layer_of header out)
    if(header MATCHES "^sectan/error\\.hpp$")
        set(_l 0)
    elseif(header MATCHES "^sectan/numeric/")
        set(_l 1)
    elseif(header MATCHES "^sectan/(concepts|options|resistance|forcing|sampled_forcing|lines|segment)\\.hpp$")
        set(_l 2)
    elseif(header MATCHES "^sectan/engine/")
        set(_l 3)
    elseif(header MATCHES "^sectan/(solution|solve|stepper|fleet|local_models|sectan)\\.hpp$" OR header MATCHES "^sectan/fleet/")
        set(_l 4)
    elseif(header MATCHES "^sectan/cvode(\\.hpp$|/)")
        set(_l 5)
    elseif(header MATCHES "^sectan/ship/")
        set(_l 6)
    elseif(header MATCHES "^sectan/diagnosis(\\.hpp$|/)")
        set(_l 7)
    else()
        set(_l -1)
    endif()
    set(${out} ${_l} PARENT_SCOPE)
endfunction()

file(GLOB_RECURSE _headers RELATIVE "${INCLUDE_DIR}" "${INCLUDE_DIR}/sectan/*.hpp")
set(_errors "")
foreach(_h IN LISTS _headers)
    _sectan_layer_of("${_h}" _own)
    if(_own EQUAL -1)
        string(APPEND _errors "  ${_h}: in no layer (add it to cmake/sectan_layer_check.cmake)\n")
        continue()
    endif()
    file(STRINGS "${INCLUDE_DIR}/${_h}" _includes REGEX "^[ \t]*#[ \t]*include[ \t]*<sectan/")
    foreach(_line IN LISTS _includes)
        string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*<([^>]+)>.*$" "\\1" _target "${_line}")
        _sectan_layer_of("${_target}" _to)
        if(_to GREATER _own)
            string(APPEND _errors "  ${_h} (layer ${_own}) includes ${_target} (layer ${_to}): arrows run downwards only\n")
        endif()
        # A component's detail/ belongs to it: sectan/X/detail/ only from sectan/X.hpp or sectan/X/.
        if(_target MATCHES "^sectan/([a-z_]+)/detail/")
            set(_owner "${CMAKE_MATCH_1}")
            if(NOT _h MATCHES "^sectan/${_owner}(\\.hpp$|/)")
                string(APPEND _errors "  ${_h} includes ${_target}: the internals of ${_owner}\n")
            endif()
        endif()
        if(_own GREATER_EQUAL 6 AND _target MATCHES "^sectan/engine/")
            string(APPEND _errors "  ${_h} includes ${_target}: ship/ and diagnosis/ use the public API only\n")
        endif()
    endforeach()
    if(_own GREATER_EQUAL 6)
        file(STRINGS "${INCLUDE_DIR}/${_h}" _uses REGEX "sectan::detail::")
        if(_h MATCHES "^sectan/ship/")
            file(STRINGS "${INCLUDE_DIR}/${_h}" _uses REGEX "(^|[^A-Za-z0-9_])detail::")
        endif()
        foreach(_use IN LISTS _uses)
            string(STRIP "${_use}" _use)
            string(APPEND _errors "  ${_h} uses a core internal: ${_use}\n")
        endforeach()
    endif()
endforeach()
list(LENGTH _headers _n)
if(_errors)
    message(FATAL_ERROR "sectan layers: violations in ${_n} headers:\n${_errors}")
endif()
message(STATUS "sectan layers: ${_n} headers, every include points downwards")
