// sectan::diagnosis: a coarse copy of long runs, where the fits find their optimum cheaply.
//
// A fit costs (samples) x (iterations); on a long run most iterations are spent far from the
// optimum, where a coarser grid finds the same descent. A run of at least
// `coarse_min_samples` samples is cut into blocks (at most a quarter of the model's shortest
// time constant long, the RK4 step bound of simulate.hpp; a new block wherever the thrust moves
// by more than 2% of its range, so engine orders switch at block edges). Each block becomes one
// sample at its first time: the quantities held on an interval (thrust, wind, channels) are
// their time-weighted block means, so the thrust impulse is kept exactly; the quantities read
// at a sample time (speed, heading) are means over a window centred there, so the noise falls
// by sqrt(window). evaluate.hpp fits on this copy first and then refits on the full data from
// that point: every reported number comes from the full-resolution fit.
#pragma once

#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/diagnosis/model/model.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace sectan::diagnosis {

/// Runs shorter than this are fitted at full resolution only (the blind suite and KVLCC2 runs).
inline constexpr std::size_t coarse_min_samples = 20000;

namespace detail {

/// Block edges of a run: first sample alone (it carries the fitted initial speed), then blocks
/// no longer than `max_span` seconds, cut where the thrust leaves its block's first value by
/// more than `thrust_tol`.
inline std::vector<std::size_t> block_starts(const run_data& run, double max_span, double thrust_tol) {
    std::vector<std::size_t> s{0};
    for (std::size_t a = 1; a < run.size();) {
        s.push_back(a);
        std::size_t b = a + 1;
        while (b < run.size() && run.t[b] - run.t[a] <= max_span && std::abs(run.thrust[b] - run.thrust[a]) <= thrust_tol)
            ++b;
        a = b;
    }
    return s;
}

/// Time-weighted mean over [t_a, t_b) of a column held from each sample to the next.
inline double held_mean(const std::vector<double>& t, const std::vector<double>& x, std::size_t a, std::size_t b) {
    if (b >= t.size()) return x[a]; // the last block holds its first value to the end
    double s = 0;
    for (std::size_t i = a; i < b; ++i) s += x[i] * (t[i + 1] - t[i]);
    return s / (t[b] - t[a]);
}

/// Mean of x over samples [lo, hi]; angles (degrees) are unwrapped around x[lo] first.
inline double window_mean_of(const std::vector<double>& x, std::size_t lo, std::size_t hi, bool degrees) {
    double s = 0;
    for (std::size_t i = lo; i <= hi; ++i) s += degrees ? x[lo] + std::remainder(x[i] - x[lo], 360.0) : x[i];
    return s / double(hi - lo + 1);
}

inline run_data coarse_run(const run_data& run, const std::vector<std::size_t>& starts) {
    run_data c;
    c.label = run.label;
    const std::size_t n = run.size(), m = starts.size();
    for (std::size_t j = 0; j < m; ++j) {
        const std::size_t a = starts[j], b = j + 1 < m ? starts[j + 1] : n;
        const std::size_t half = (b - a) / 2, lo = a > half ? a - half : 0, hi = std::min(n - 1, a + half);
        c.t.push_back(run.t[a]);
        c.thrust.push_back(held_mean(run.t, run.thrust, a, b));
        c.speed.push_back(window_mean_of(run.speed, lo, hi, false));
        if (!run.heading.empty()) c.heading.push_back(window_mean_of(run.heading, lo, hi, true));
        if (!run.wind.empty()) c.wind.push_back(held_mean(run.t, run.wind, a, b));
        for (const auto& [name, col] : run.channels) c.channels[name].push_back(held_mean(run.t, col, a, b));
    }
    return c;
}

} // namespace detail

/// The coarse copy of `data` (runs below coarse_min_samples unchanged), or nothing when no run
/// shrinks by at least half.
[[nodiscard]] inline std::optional<trial_data> coarse_data(const nominal_model& m, const trial_data& data) {
    trial_data c;
    c.source = data.source;
    c.channel_names = data.channel_names;
    c.has_heading = data.has_heading;
    c.has_wind = data.has_wind;
    bool shrunk = false;
    for (const auto& run : data.runs) {
        if (run.size() < coarse_min_samples) {
            c.runs.push_back(run);
            continue;
        }
        double umax = 1e-3, lo = run.thrust[0], hi = run.thrust[0];
        for (std::size_t i = 0; i < run.size(); ++i) {
            umax = std::max(umax, std::abs(run.speed[i]));
            lo = std::min(lo, run.thrust[i]);
            hi = std::max(hi, run.thrust[i]);
        }
        const double slope = m.d * m.l * std::pow(1.5 * umax, m.l - 1) / m.mass; // as choose_substeps
        const auto starts = detail::block_starts(run, 0.25 / std::max(slope, 1e-12), 0.02 * (hi - lo));
        if (2 * starts.size() <= run.size()) shrunk = true;
        c.runs.push_back(detail::coarse_run(run, starts));
    }
    if (!shrunk) return std::nullopt;
    return c;
}

} // namespace sectan::diagnosis
