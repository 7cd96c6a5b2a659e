// Catch2 for the diagnosis tests. Ceres pulls in glog, whose CHECK(cond) macro would replace
// Catch's CHECK (aborting instead of reporting), so glog comes first and its CHECK is dropped.
#pragma once

#include <ceres/ceres.h>

#undef CHECK

#include "sectan_catch.hpp"

#include <sectan/error.hpp>

#include <string>

/// The message of the sectan::input_error that f() throws, or "<no input_error>".
template <class F>
std::string input_error_of(F f) {
    try {
        f();
    } catch (const sectan::input_error& e) {
        return e.what();
    }
    return "<no input_error>";
}
