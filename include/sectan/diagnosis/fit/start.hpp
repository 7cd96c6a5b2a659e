// sectan::diagnosis: the band each run's initial speed is fitted in.
//
// Every fit has one nuisance parameter per run, its initial speed. Left free, a model that
// misses the dynamics moves it away from the measurement to split its misfit (KVLCC2: 0.96
// against a measured 1.178 m/s), and part of the gap disappears into it. A simulation is meant
// to start where the ship was, so the model's predicted measurement at the first sample is
// held within n_sigma noise sigmas of `measured`: the value at t0 of a straight line fitted to
// the run's first `samples` samples (a line, not the first sample, so one noisy sample does not
// set the start, and not a mean, which an accelerating start would bias).
#pragma once

#include <sectan/diagnosis/data/csv.hpp>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct start_band {
    std::vector<std::string> runs;        ///< run labels
    std::vector<double> measured, lo, hi; ///< per run of the data it was made for
    double sigma = 0, n_sigma = 3;        ///< half-width = n_sigma * sigma
    std::size_t samples = 10;             ///< samples of the line giving `measured`
    [[nodiscard]] bool empty() const { return measured.empty(); }
};

/// The straight line through the first `samples` samples of `run`, at t[0].
[[nodiscard]] inline double measured_start(const run_data& run, std::size_t samples) {
    const std::size_t n = std::min(samples, run.size());
    if (n < 2) return run.speed.front();
    double st = 0, su = 0;
    for (std::size_t i = 0; i < n; ++i) {
        st += run.t[i] - run.t[0];
        su += run.speed[i];
    }
    const double tm = st / double(n), um = su / double(n);
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double dt = run.t[i] - run.t[0] - tm;
        sxy += dt * (run.speed[i] - um);
        sxx += dt * dt;
    }
    return sxx > 0 ? um - sxy / sxx * tm : um;
}

/// The band of every run of `data` for a noise sigma.
[[nodiscard]] inline start_band make_start_band(const trial_data& data, double sigma, double n_sigma = 3,
                                                std::size_t samples = 10) {
    start_band b;
    b.sigma = sigma;
    b.n_sigma = n_sigma;
    b.samples = samples;
    for (const auto& run : data.runs) {
        const double u = measured_start(run, samples);
        b.runs.push_back(run.label);
        b.measured.push_back(u);
        b.lo.push_back(u - n_sigma * sigma);
        b.hi.push_back(u + n_sigma * sigma);
    }
    return b;
}

} // namespace sectan::diagnosis
