// sectan::diagnosis: what the diagnosis' models cannot take, refused before any work with the
// run, the time and what to do (inside the fits these cases end in solver messages naming
// neither).
//
// Astern data is refused rather than handled: the nominal model and every catalogue effect
// (model/effects.hpp, the Jet simulation, the sectan envelope with power_law, the resistance
// view) use d*u^l for u >= 0, and a signed resistance would change all of them and the
// meaning of several effects (exponent_shift, resistance_scale) for u < 0.
#pragma once

#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace sectan::diagnosis {

/// Samples the noise estimate's filter needs in at least one run (2 * 30 + 1, data/noise.hpp).
inline constexpr std::size_t min_noise_samples = 61;

namespace detail {
/// "t = 12.3 s" (run-local), with the file's time when the run did not start at 0.
inline std::string time_words(const run_data& r, std::size_t i) {
    char buf[96];
    if (r.t_offset != 0)
        std::snprintf(buf, sizeof buf, "t = %.6g s (%.17g in the file)", r.t[i], r.t[i] + r.t_offset);
    else
        std::snprintf(buf, sizeof buf, "t = %.6g s", r.t[i]);
    return buf;
}

/// Five robust standard deviations of x's noise, from the MAD of second differences (a trend
/// drops out; their variance is 6 sigma^2): a measured -0.02 m/s at rest is noise, not astern.
inline double noise_margin(const std::vector<double>& x) {
    std::vector<double> d;
    for (std::size_t i = 1; i + 1 < x.size(); ++i) d.push_back(std::abs(x[i + 1] - 2 * x[i] + x[i - 1]));
    if (d.empty()) return 0;
    std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(d.size() / 2), d.end());
    return 5 * 1.4826 * d[d.size() / 2] / std::sqrt(6.0);
}
} // namespace detail

/// Throws input_error for data the diagnosis cannot take: speed or thrust below zero by more than
/// its noise (astern, crash stops), a run whose speed never changes, no run long enough for the noise estimate.
inline void check_admissible(const trial_data& data) {
    const std::string& f = data.source;
    std::size_t longest = 0;
    const run_data* longest_run = nullptr;
    for (const auto& r : data.runs) {
        const double speed_margin = detail::noise_margin(r.speed), thrust_margin = detail::noise_margin(r.thrust);
        for (std::size_t i = 0; i < r.size(); ++i) {
            if (r.speed[i] < -speed_margin)
                throw sectan::input_error(sectan::message(
                    f, ": run '", r.label, "' has negative speed ", detail::fmt_g(r.speed[i]), " m/s at ", detail::time_words(r, i),
                    ": astern data needs a signed resistance, which the diagnosis' models (d*u^l) do not have; "
                    "cut the run before the speed reverses or leave it out"));
            if (r.thrust[i] < -thrust_margin)
                throw sectan::input_error(sectan::message(
                    f, ": run '", r.label, "' has negative thrust ", detail::fmt_g(r.thrust[i]), " N at ", detail::time_words(r, i),
                    ": astern thrust (crash stop) can drive the speed below 0, which the diagnosis' models "
                    "(d*u^l) do not cover; cut the run before the thrust reverses or leave it out"));
        }
        bool constant = true;
        for (std::size_t i = 1; i < r.size() && constant; ++i) constant = r.speed[i] == r.speed[0];
        if (constant)
            throw sectan::input_error(sectan::message(
                f, ": run '", r.label, "' has speed ", detail::fmt_g(r.speed[0]), " m/s in all ", r.size(),
                " samples: nothing to fit (a frozen or disconnected sensor?); leave the run out"));
        if (r.size() > longest) {
            longest = r.size();
            longest_run = &r;
        }
    }
    if (longest_run && longest < min_noise_samples)
        throw sectan::input_error(sectan::message(
            f, ": the longest run ('", longest_run->label, "') has ", longest, " samples; the noise estimate needs ",
            min_noise_samples, " in at least one run: record longer runs or join the file with one that has them"));
}

} // namespace sectan::diagnosis
