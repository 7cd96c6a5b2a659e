// A deliberate violation for static.layers_rejects: ship/ reaching into the core's internals.
#pragma once
#include <sectan/fleet/detail/pass.hpp>
inline double f(double x) { return sectan::detail::abs_of(x); }
