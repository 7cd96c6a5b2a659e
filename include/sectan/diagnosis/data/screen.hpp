// sectan::diagnosis: robust screening of each run before any fit.
//
// Trial logs hold dropouts (-999), spikes (1e6), frozen sensors and gaps. One such sample moves a
// least-squares fit arbitrarily far, so every run is screened first and what is clearly not
// physical is excluded (or, with `keep`, only reported):
// * spike / dropout in speed or thrust: |x - running median of 11 samples| above 10 robust
//   standard deviations (1.4826 * MAD of that residual over the run) and above 10% of the
//   signal's level. The median ignores up to 5 bad samples in a row and follows thrust steps
//   exactly; Gaussian noise exceeds 10 sigma with probability 1e-23. Real thrust is not
//   Gaussian (KVLCC2's oscillates by up to 17 robust sigma, 2.6% of its level, in turns), so the
//   10% floor decides there; it also keeps a noise-free or quantised signal (MAD 0) whole.
// * frozen speed: the same value repeated exactly L >= 5 times in a row where the run's other
//   consecutive samples repeat with frequency p and n * p^(L-1) < 1e-3 (a noisy sensor does
//   not repeat that often by chance; a coarsely quantised one is left alone). The first value
//   of the stretch is kept (the last genuine reading).
// * gap: a time step over 10 times the run's median step (irregular sampling reaches ~2.3):
//   the thrust during the gap is unknown, so the run is split there into parts "label",
//   "label#2", ...; a part with fewer than min_run_samples samples is excluded.
#pragma once

#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace sectan::diagnosis {

/// A sample (or a gap) the screening found; `t` is run-local, `t_file` in the file's time base.
struct excluded_sample {
    std::string source, run, column, reason;
    double t = 0, t_file = 0, value = 0;
    bool removes = true; ///< false for a gap (the run is split, no sample goes)
};

struct screening {
    std::vector<excluded_sample> samples; ///< in run order, then time
    bool kept = false;                    ///< `keep`: reported only, the data is unchanged
    /// "excluded", "split" (a gap) or "kept" (with `keep`).
    [[nodiscard]] const char* action(const excluded_sample& e) const {
        return kept ? "kept" : e.removes ? "excluded" : "split";
    }
    /// Samples removed from the data.
    [[nodiscard]] std::size_t excluded() const {
        std::size_t n = 0;
        for (const auto& e : samples) n += !kept && e.removes;
        return n;
    }
};

namespace detail {

inline double median_of(std::vector<double> v) {
    if (v.empty()) return 0;
    const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

/// Theil-Sen line through (t[a..b), x[a..b)) evaluated at t[i]: robust to a few bad samples.
inline double robust_line_at(const std::vector<double>& t, const std::vector<double>& x, std::size_t a, std::size_t b,
                             std::size_t i) {
    std::vector<double> slopes, offsets;
    for (std::size_t j = a; j < b; ++j)
        for (std::size_t k = j + 1; k < b; ++k) slopes.push_back((x[k] - x[j]) / (t[k] - t[j]));
    const double slope = median_of(std::move(slopes));
    for (std::size_t j = a; j < b; ++j) offsets.push_back(x[j] - slope * (t[j] - t[i]));
    return median_of(std::move(offsets));
}

/// Rows of `x` that are spikes or dropouts against a running median (see the header comment).
/// Near the run's ends the window cannot be centred, and a shifted median is biased on a
/// trend: there a sample must also be an outlier against a robust line through the window.
inline std::vector<char> spikes(const std::vector<double>& t, const std::vector<double>& x) {
    constexpr std::size_t h = 5, width = 2 * h + 1;
    const std::size_t n = x.size();
    std::vector<char> bad(n, 0);
    if (n < width) return bad;
    std::vector<double> r(n), w(width), r_line(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t a = std::min(i > h ? i - h : 0, n - width); // window kept inside the run
        std::copy(x.begin() + std::ptrdiff_t(a), x.begin() + std::ptrdiff_t(a + width), w.begin());
        std::nth_element(w.begin(), w.begin() + std::ptrdiff_t(h), w.end());
        r[i] = x[i] - w[h];
        if (i < h || i + h >= n) r_line[i] = x[i] - robust_line_at(t, x, a, a + width, i);
    }
    std::vector<double> abs_r(n), sorted = x;
    for (std::size_t i = 0; i < n; ++i) abs_r[i] = std::abs(r[i]);
    std::sort(sorted.begin(), sorted.end());
    const double spread = sorted[n * 95 / 100] - sorted[n * 5 / 100];
    const double level = std::max(std::abs(sorted[n / 2]), spread);
    const double s = std::max(1.4826 * median_of(abs_r), 1e-3 * level);
    auto outlier = [&](double res) { return !(std::abs(res) <= 10 * s) && std::abs(res) > 0.1 * level; };
    for (std::size_t i = 0; i < n; ++i) bad[i] = outlier(r[i]) && (i >= h && i + h < n ? true : outlier(r_line[i]));
    return bad;
}

/// Rows of a frozen speed stretch (all but its first), see the header comment.
inline std::vector<char> frozen(const std::vector<double>& x) {
    constexpr std::size_t min_len = 5;
    const std::size_t n = x.size();
    std::vector<char> bad(n, 0);
    std::vector<std::pair<std::size_t, std::size_t>> stretches; // [a, b)
    std::size_t pairs = 0, equal = 0;
    for (std::size_t a = 0; a < n;) {
        std::size_t b = a + 1;
        while (b < n && x[b] == x[a]) ++b;
        if (b - a >= min_len) stretches.push_back({a, b});
        else {
            equal += b - a - 1;
            pairs += b - a - (b < n ? 0 : 1);
        }
        a = b;
    }
    const double p = pairs ? double(equal) / double(pairs) : 1.0;
    for (auto [a, b] : stretches)
        if (double(n) * std::pow(p, double(b - a - 1)) < 1e-3) std::fill(bad.begin() + std::ptrdiff_t(a + 1), bad.begin() + std::ptrdiff_t(b), 1);
    return bad;
}

/// `run` restricted to the rows [a, b) not marked in `drop`, in run-local time again.
inline run_data take_rows(const run_data& run, std::size_t a, std::size_t b, const std::vector<char>& drop) {
    run_data out;
    out.label = run.label;
    for (const auto& [name, v] : run.channels) out.channels[name];
    for (std::size_t i = a; i < b; ++i) {
        if (drop[i]) continue;
        out.t.push_back(run.t[i]);
        out.thrust.push_back(run.thrust[i]);
        out.speed.push_back(run.speed[i]);
        if (!run.heading.empty()) out.heading.push_back(run.heading[i]);
        if (!run.wind.empty()) out.wind.push_back(run.wind[i]);
        for (const auto& [name, v] : run.channels) out.channels[name].push_back(v[i]);
    }
    out.t_offset = run.t_offset;
    if (!out.t.empty()) {
        const double t0 = out.t.front();
        out.t_offset += t0;
        for (double& t : out.t) t -= t0;
    }
    return out;
}

} // namespace detail

/// Screens every run of `data` (see the header comment); with `keep` nothing is excluded and
/// the findings are only reported. Returns the data to diagnose.
[[nodiscard]] inline trial_data screen_trials(const trial_data& data, bool keep, screening& found) {
    found.kept = keep;
    trial_data out = data;
    out.runs.clear();
    auto note = [&](const run_data& r, std::size_t i, const std::string& column, double value, std::string why,
                    bool removes = true) {
        found.samples.push_back({data.source, r.label, column, std::move(why), r.t[i], r.t[i] + r.t_offset, value, removes});
    };
    for (const auto& run : data.runs) {
        const std::size_t first_note = found.samples.size();
        const std::size_t n = run.size();
        std::vector<char> drop(n, 0);
        const auto bad_speed = detail::spikes(run.t, run.speed), bad_thrust = detail::spikes(run.t, run.thrust);
        const auto stuck = detail::frozen(run.speed);
        for (std::size_t i = 0; i < n; ++i) {
            if (bad_speed[i]) note(run, i, "speed", run.speed[i], "spike or dropout (> 10 robust sigma from the running median)");
            if (bad_thrust[i]) note(run, i, "thrust", run.thrust[i], "spike or dropout (> 10 robust sigma from the running median)");
            if (stuck[i] && !bad_speed[i]) note(run, i, "speed", run.speed[i], "frozen sensor (value repeated exactly)");
            drop[i] = bad_speed[i] || bad_thrust[i] || stuck[i];
        }
        // Gaps in the record itself (an excluded stretch is not a gap: its thrust was measured).
        std::vector<std::size_t> cuts; // row indices where a new part starts
        std::vector<double> steps;
        for (std::size_t i = 1; i < n; ++i) steps.push_back(run.t[i] - run.t[i - 1]);
        const double median_step = detail::median_of(steps);
        for (std::size_t i = 1; i < n; ++i) {
            const double dt = run.t[i] - run.t[i - 1];
            if (dt > 10 * median_step) {
                cuts.push_back(i);
                note(run, i - 1, "t", dt,
                     "gap of " + detail::fmt_g(dt) + " s (" + detail::fmt_g(dt / median_step) +
                         " median steps) after this sample: the run is split here", false);
            }
        }
        if (keep) {
            out.runs.push_back(run);
        } else {
            cuts.push_back(n);
            std::size_t a = 0;
            for (std::size_t part = 0; part < cuts.size(); ++part) {
                auto piece = detail::take_rows(run, a, cuts[part], drop);
                if (part > 0) piece.label += "#" + std::to_string(part + 1);
                if (piece.size() >= min_run_samples) out.runs.push_back(std::move(piece));
                else
                    for (std::size_t i = a; i < cuts[part]; ++i)
                        if (!drop[i])
                            note(run, i, "t", run.t[i],
                                 sectan::message("part '", piece.label, "' between gaps has ", piece.size(),
                                                 " samples; at least ", min_run_samples, " are needed"));
                a = cuts[part];
            }
        }
        std::stable_sort(found.samples.begin() + std::ptrdiff_t(first_note), found.samples.end(),
                         [](const auto& x, const auto& y) { return x.t < y.t; });
    }
    if (out.runs.empty())
        throw sectan::input_error(data.source + ": no run has " + std::to_string(min_run_samples) +
                                  " samples left after screening; check the data or pass --keep-outliers");
    return out;
}

} // namespace sectan::diagnosis
