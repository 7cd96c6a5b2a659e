// Test helpers: is a re-simulated bracket (model/resimulate.hpp) consistent with the
// measurement? Shared by the --model-out tests.
#pragma once

#include <sectan/diagnosis/model/resimulate.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

namespace sectan::diagnosis::test_support {

/// Share of samples outside bracket +- 4 sigma and RMS of the distance outside the bracket.
struct fit_check {
    double rms_outside = 0, beyond_4sigma = 0;
    [[nodiscard]] bool explained(double sigma) const { return rms_outside <= 1.5 * sigma && beyond_4sigma <= 0.005; }
};
fit_check check_run(const envelope& e, const std::vector<double>& measured, double sigma) {
    fit_check c;
    std::size_t beyond = 0;
    for (std::size_t i = 0; i < measured.size(); ++i) {
        const double out = measured[i] < e.lower[i] ? e.lower[i] - measured[i]
                           : measured[i] > e.upper[i] ? measured[i] - e.upper[i] : 0.0;
        c.rms_outside += out * out;
        if (out > 4 * sigma) ++beyond;
    }
    c.rms_outside = std::sqrt(c.rms_outside / double(measured.size()));
    c.beyond_4sigma = double(beyond) / double(measured.size());
    return c;
}

/// The initial state from the first 5 measurements (less noise than the first alone).
double start_state(const surge_simulation& sim, const run_data& r) {
    double s = 0;
    for (std::size_t i = 0; i < 5; ++i) s += sim.state_from_measurement(r, i, r.speed[i]);
    return s / 5;
}


} // namespace sectan::diagnosis::test_support
