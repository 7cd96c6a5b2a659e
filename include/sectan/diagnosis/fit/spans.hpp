// sectan::diagnosis: where the measurement leaves the nominal envelope significantly.
//
// The signed gap (distance outside the envelope, 0 inside) is averaged over a centred window of
// L samples; a sample is significant where that mean exceeds `z` standard deviations of a
// window mean under the estimated (AR(1)) noise. Adjacent significant samples form spans, split
// where the nominal model's phase (accelerating/decelerating/steady) changes.
#pragma once

#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/diagnosis/model/envelope.hpp>
#include <sectan/diagnosis/data/noise.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct span_settings {
    std::size_t window = 31; ///< samples in the moving mean
    double z = 5.0;          ///< threshold in standard deviations of the window mean
    std::size_t merge = 15;  ///< merge spans separated by fewer samples
};

struct gap_span {
    std::string run;
    std::size_t run_index = 0, first = 0, last = 0; ///< sample indices (inclusive)
    double t_start = 0, t_end = 0, speed_min = 0, speed_max = 0, thrust_min = 0, thrust_max = 0;
    std::string phase;
    double mean_gap = 0, max_gap = 0; ///< signed, m/s
};

/// Signed distance of y outside [lower, upper].
[[nodiscard]] inline double outside(double y, double lo, double hi) {
    return y > hi ? y - hi : (y < lo ? y - lo : 0.0);
}

/// Phase of the model speed around sample i: steady when it changes by less than 2 sigma a minute.
[[nodiscard]] inline std::string phase_at(const run_data& run, const std::vector<double>& model, std::size_t i,
                                          double sigma) {
    const std::size_t a = i > 0 ? i - 1 : i, b = i + 1 < run.size() ? i + 1 : i;
    if (a == b) return "steady";
    const double rate = (model[b] - model[a]) / (run.t[b] - run.t[a]);
    if (std::abs(rate) * 60.0 < 2.0 * sigma) return "steady";
    return rate > 0 ? "accelerating" : "decelerating";
}

/// Moving mean of the signed gap (the window shrinks at the ends).
[[nodiscard]] inline std::vector<double> window_mean(const std::vector<double>& g, std::size_t window) {
    std::vector<double> m(g.size());
    const std::size_t h = window / 2;
    std::vector<double> cum(g.size() + 1, 0.0);
    for (std::size_t i = 0; i < g.size(); ++i) cum[i + 1] = cum[i] + g[i];
    for (std::size_t i = 0; i < g.size(); ++i) {
        const std::size_t a = i >= h ? i - h : 0, b = std::min(g.size(), i + h + 1);
        m[i] = (cum[b] - cum[a]) / double(b - a);
    }
    return m;
}

/// Significant spans of one run. `low`/`high` bracket the model's measured speed.
[[nodiscard]] inline std::vector<gap_span> find_spans(const run_data& run, std::size_t run_index,
                                                      const std::vector<double>& low, const std::vector<double>& high,
                                                      const noise_estimate& noise, const span_settings& s = {}) {
    const std::size_t n = run.size();
    std::vector<double> g(n), mid(n);
    for (std::size_t i = 0; i < n; ++i) {
        g[i] = outside(run.speed[i], low[i], high[i]);
        mid[i] = 0.5 * (low[i] + high[i]);
    }
    const std::size_t L = std::min(s.window, n);
    const auto m = window_mean(g, L);
    const double thr = s.z * noise.sigma_of_mean(L);
    std::vector<char> flag(n, 0);
    for (std::size_t i = 0; i < n; ++i) flag[i] = std::abs(m[i]) > thr;
    // Fill short holes so one departure is one span.
    for (std::size_t i = 0; i < n;) {
        if (flag[i]) { ++i; continue; }
        std::size_t j = i;
        while (j < n && !flag[j]) ++j;
        if (i > 0 && j < n && j - i < s.merge && (m[i - 1] > 0) == (m[j] > 0)) std::fill(flag.begin() + std::ptrdiff_t(i), flag.begin() + std::ptrdiff_t(j), 1);
        i = j;
    }
    std::vector<gap_span> spans;
    for (std::size_t i = 0; i < n;) {
        if (!flag[i]) { ++i; continue; }
        std::size_t j = i;
        const std::string ph = phase_at(run, mid, i, noise.sigma);
        const bool positive = m[i] > 0;
        while (j + 1 < n && flag[j + 1] && (m[j + 1] > 0) == positive &&
               (phase_at(run, mid, j + 1, noise.sigma) == ph || j + 1 - i < s.merge))
            ++j;
        gap_span sp;
        sp.run = run.label;
        sp.run_index = run_index;
        sp.first = i;
        sp.last = j;
        sp.t_start = run.t[i];
        sp.t_end = run.t[j];
        sp.phase = ph;
        sp.speed_min = sp.speed_max = run.speed[i];
        sp.thrust_min = sp.thrust_max = run.thrust[i];
        double sum = 0;
        for (std::size_t k = i; k <= j; ++k) {
            sp.speed_min = std::min(sp.speed_min, run.speed[k]);
            sp.speed_max = std::max(sp.speed_max, run.speed[k]);
            sp.thrust_min = std::min(sp.thrust_min, run.thrust[k]);
            sp.thrust_max = std::max(sp.thrust_max, run.thrust[k]);
            sum += g[k];
            if (std::abs(m[k]) > std::abs(sp.max_gap)) sp.max_gap = m[k];
        }
        sp.mean_gap = sum / double(j - i + 1);
        spans.push_back(sp);
        i = j + 1;
    }
    return spans;
}

} // namespace sectan::diagnosis
