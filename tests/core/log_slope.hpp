// The measured cost exponent of a tolerance sweep: the least-squares slope of log(count) against
// log(1/tol) (count ~ tol^-slope), shared by the bracket-order tests.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace test_fit {

inline double log_slope(const std::vector<double>& tols, const std::vector<double>& counts) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(tols.size());
    for (std::size_t i = 0; i < tols.size(); ++i) {
        const double x = -std::log(tols[i]), y = std::log(counts[i]);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

} // namespace test_fit
