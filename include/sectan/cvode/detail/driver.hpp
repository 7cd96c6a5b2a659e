// sectan CVODE backend: input checks and the piecewise time schedule.
//
// The integration runs piece by piece between the forcing's break times; inside a piece, it
// visits the requested output times in order. This file holds the parts of that which do not
// touch CVODE, so they can be reasoned about (and tested) on their own.
#pragma once

#include <sectan/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace sectan::cvode::detail {

/// True when `b` is so close to `a` that CVODE cannot take a step between them (it would fail
/// with CV_TOO_CLOSE); the solution is then taken as unchanged, an error of |y'| * 4 ulp.
[[nodiscard]] inline bool indistinguishable(double a, double b) {
    const double scale = std::max({std::abs(a), std::abs(b), 1.0});
    return std::abs(b - a) <= 4 * std::numeric_limits<double>::epsilon() * scale;
}

/// Checks t0, y0 and the output times (finite, >= t0, non-decreasing).
inline void check_problem(double t0, double y0, std::span<const double> times) {
    using sectan::detail::message;
    if (!std::isfinite(t0)) throw invalid_argument(message("t0 = ", t0, " must be finite"));
    if (!std::isfinite(y0)) throw invalid_argument(message("y0 = ", y0, " must be finite"));
    for (std::size_t i = 0; i < times.size(); ++i) {
        const double t = times[i];
        if (!std::isfinite(t))
            throw invalid_argument(message("times[", i, "] = ", t, " must be finite"));
        if (t < t0)
            throw invalid_argument(message("times[", i, "] = ", t, " is before t0 = ", t0));
        if (i > 0 && t < times[i - 1])
            throw invalid_argument(message("times[", i, "] = ", t, " is before times[", i - 1,
                                           "] = ", times[i - 1], " (times must be non-decreasing)"));
    }
}

/// The ends of the pieces: the breaks strictly inside (t0, t_end), sorted, without duplicates or
/// breaks indistinguishable from their neighbour, then t_end itself.
[[nodiscard]] inline std::vector<double> piece_ends(double t0, double t_end,
                                                    std::span<const double> breaks) {
    using sectan::detail::message;
    std::vector<double> ends;
    ends.reserve(breaks.size() + 1);
    for (std::size_t i = 0; i < breaks.size(); ++i) {
        const double b = breaks[i];
        if (!std::isfinite(b))
            throw invalid_argument(message("breaks[", i, "] = ", b, " must be finite"));
        if (b > t0 && b < t_end) ends.push_back(b);
    }
    std::sort(ends.begin(), ends.end());
    std::vector<double> kept;
    kept.reserve(ends.size() + 1);
    double last = t0;
    for (const double b : ends) {
        if (!indistinguishable(last, b)) {
            kept.push_back(b);
            last = b;
        }
    }
    if (!kept.empty() && indistinguishable(kept.back(), t_end)) kept.pop_back();
    kept.push_back(t_end);
    return kept;
}

} // namespace sectan::cvode::detail
