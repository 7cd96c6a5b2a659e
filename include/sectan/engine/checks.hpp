// sectan::detail: every check of user input the front ends (solve, stepper, fleet) make, in one
// place, each naming the parameter and its value. The checks that run per step are an inline
// test and an out-of-line throw (cold: it builds a message), so a step pays two compares.
#pragma once

#include <sectan/error.hpp>
#include <sectan/numeric/range.hpp>
#include <sectan/numeric/scalar.hpp>
#include <sectan/options.hpp>

#include <cmath>

namespace sectan::detail {

template <class T, class Name>
[[noreturn, gnu::noinline, gnu::cold]] void throw_not_finite(T v, const Name& name) {
    throw invalid_argument(message(name, " = ", v, " must be finite"));
}
template <class T, class Name>
inline void require_finite_arg(T v, const Name& name) {
    if (!is_finite(v)) [[unlikely]]
        throw_not_finite(v, name);
}

/// A start value (y0, a ship's y0(i), a bound after a change of resistance): finite, and where
/// the resistance is defined.
template <class T, class Name>
void require_in_domain(T y, T domain_min, const Name& name) {
    require_finite_arg(y, name);
    if (y < domain_min)
        throw invalid_argument(message(name, " = ", y, " is outside the resistance's domain y >= ", domain_min,
                                       " (a non-integer exponent needs y >= 0; use signed_power_law astern)"));
}

template <class T>
void require_time_span(T t0, T t_end) {
    require_finite_arg(t0, "t0");
    require_finite_arg(t_end, "t_end");
    if (!(t_end > t0)) throw invalid_argument(message("t_end = ", t_end, " must be > t0 = ", t0));
}

template <class T>
[[noreturn, gnu::noinline, gnu::cold]] void throw_bad_step(T dt) {
    throw invalid_argument(message("dt = ", dt, " must be finite and > 0"));
}
template <class T>
inline void require_step(T dt) {
    if (!(dt > T(0)) || !is_finite(dt)) [[unlikely]]
        throw_bad_step(dt);
}

inline void validate_options(const options& o) {
    if (o.width_tol && !o.edges.empty())
        throw invalid_argument("options: set either width_tol (adaptive) or edges (explicit partition), not both");
    if (o.width_tol && !(*o.width_tol > 0.0 && std::isfinite(*o.width_tol)))
        throw invalid_argument(message("options.width_tol = ", *o.width_tol, " must be a finite number > 0"));
    if (!o.edges.empty()) {
        if (o.edges.size() < 2) throw invalid_argument("options.edges needs at least two edges");
        for (std::size_t i = 0; i < o.edges.size(); ++i) {
            if (!std::isfinite(o.edges[i])) throw invalid_argument(message("options.edges[", i, "] = ", o.edges[i], " must be finite"));
            if (i > 0 && !(o.edges[i] > o.edges[i - 1]))
                throw invalid_argument(message("options.edges must be strictly increasing, but edges[", i, "] = ", o.edges[i],
                                               " <= edges[", i - 1, "] = ", o.edges[i - 1]));
        }
    }
    if (o.anchor && !std::isfinite(*o.anchor)) throw invalid_argument(message("options.anchor = ", *o.anchor, " must be finite"));
    if (o.horizon && !(*o.horizon > 0.0 && std::isfinite(*o.horizon)))
        throw invalid_argument(message("options.horizon = ", *o.horizon, " must be a finite number > 0"));
    if (!(o.forcing_tol >= 0.0)) throw invalid_argument(message("options.forcing_tol = ", o.forcing_tol, " must be >= 0"));
}

/// A forcing's enclosure must be a number (a NaN would make every comparison false); `member`
/// names the ForcingModel member that gave it.
template <class T>
void check_enclosure(const range<T>& g, T t1, T t2, const char* member = "range_on") {
    if (!(g.lo == g.lo) || !(g.hi == g.hi))
        throw forcing_error(message("the forcing's enclosure is not a number at t = ", t1, " (", member, "(", t1, ", ", t2, ") returned NaN)"));
}
template <class T>
void check_forcing_value(T f, T t) {
    if (!is_finite(f)) throw forcing_error(message("the forcing is ", f, " at t = ", t));
}

} // namespace sectan::detail
