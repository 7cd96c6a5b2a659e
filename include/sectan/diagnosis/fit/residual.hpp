// sectan::diagnosis: the resistance view of the gap.
//
// Implied resistance R = thrust_factor*thrust - mass*du/dt, with u and du/dt from a local
// quadratic fit of the measured speed (samples whose window holds a thrust change are left out:
// the fit cannot follow the kink there). Its residual against d*u^l is binned by speed; a bin is
// significant when its mean exceeds 4 standard errors (computed from the scatter, counting one
// independent value per fitting window, since neighbouring derivatives share samples).
#pragma once

#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/diagnosis/model/model.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace sectan::diagnosis {

struct resistance_bin {
    double speed_lo = 0, speed_hi = 0;
    std::size_t count = 0;
    double force_residual = 0; ///< mean implied minus model resistance (N)
    double stderr_force = 0;
    double relative = 0;       ///< force_residual / model resistance at the bin's mean speed
    bool significant = false;
};

struct resistance_view {
    std::vector<resistance_bin> bins;
    bool departs = false;        ///< some bin is significant
    double band_lo = 0, band_hi = 0; ///< speed band spanned by the significant bins
    double max_force = 0, max_relative = 0; ///< largest significant residual (signed)
};

[[nodiscard]] inline resistance_view resistance_residual(const nominal_model& m, const trial_data& data,
                                                          std::size_t half_window = 15, double bin_width = 0,
                                                          double z = 4.0) {
    std::vector<double> us, res, rmod;
    for (const auto& run : data.runs) {
        const std::size_t n = run.size(), k = half_window;
        if (n < 2 * k + 1) continue;
        for (std::size_t i = k; i + k < n; ++i) {
            bool kink = false;
            for (std::size_t j = i - k; j < i + k && !kink; ++j) kink = run.thrust[j + 1] != run.thrust[j];
            if (kink) continue;
            double s[5] = {0, 0, 0, 0, 0}, b[3] = {0, 0, 0};
            for (std::size_t j = i - k; j <= i + k; ++j) {
                const double x = run.t[j] - run.t[i];
                double xp = 1;
                for (int q = 0; q < 5; ++q) {
                    s[q] += xp;
                    if (q < 3) b[q] += xp * run.speed[j];
                    xp *= x;
                }
            }
            const double a00 = s[0], a01 = s[1], a02 = s[2], a11 = s[2], a12 = s[3], a22 = s[4];
            const double det = a00 * (a11 * a22 - a12 * a12) - a01 * (a01 * a22 - a12 * a02) + a02 * (a01 * a12 - a11 * a02);
            if (std::abs(det) < 1e-300) continue;
            const double c0 = (b[0] * (a11 * a22 - a12 * a12) - a01 * (b[1] * a22 - a12 * b[2]) + a02 * (b[1] * a12 - a11 * b[2])) / det;
            const double c1 = (a00 * (b[1] * a22 - a12 * b[2]) - b[0] * (a01 * a22 - a12 * a02) + a02 * (a01 * b[2] - b[1] * a02)) / det;
            const double u = c0;
            if (u <= 0) continue;
            const double implied = m.thrust_factor * run.thrust[i] - m.mass * c1;
            const double model = m.d * std::pow(u, m.l);
            us.push_back(u);
            res.push_back(implied - model);
            rmod.push_back(model);
        }
    }
    resistance_view view;
    if (us.empty()) return view;
    const auto [mn, mx] = std::minmax_element(us.begin(), us.end());
    double w = bin_width;
    if (w <= 0) {
        const double raw = (*mx - *mn) / 12.0;
        const double steps[] = {0.05, 0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 5.0};
        w = steps[7];
        for (double st : steps)
            if (st >= raw) { w = st; break; }
    }
    const double start = std::floor(*mn / w) * w;
    const std::size_t nb = std::size_t(std::floor((*mx - start) / w)) + 1;
    std::vector<double> sum(nb, 0), sum2(nb, 0), sumu(nb, 0), summ(nb, 0);
    std::vector<std::size_t> cnt(nb, 0);
    for (std::size_t i = 0; i < us.size(); ++i) {
        const std::size_t b = std::min(nb - 1, std::size_t((us[i] - start) / w));
        sum[b] += res[i];
        sum2[b] += res[i] * res[i];
        sumu[b] += us[i];
        summ[b] += rmod[i];
        ++cnt[b];
    }
    const double independent_per = double(2 * half_window + 1);
    bool first = true;
    for (std::size_t b = 0; b < nb; ++b) {
        if (cnt[b] < 2 * half_window + 1) continue; // fewer than one independent window
        resistance_bin bin;
        bin.speed_lo = start + double(b) * w;
        bin.speed_hi = bin.speed_lo + w;
        bin.count = cnt[b];
        const double mean = sum[b] / double(cnt[b]);
        const double var = std::max(sum2[b] / double(cnt[b]) - mean * mean, 0.0);
        const double n_eff = std::max(1.0, double(cnt[b]) / independent_per);
        bin.force_residual = mean;
        bin.stderr_force = std::sqrt(var / n_eff);
        bin.relative = mean / (summ[b] / double(cnt[b]));
        bin.significant = n_eff >= 2 && std::abs(mean) > z * bin.stderr_force;
        if (bin.significant) {
            view.departs = true;
            if (first) {
                view.band_lo = bin.speed_lo;
                first = false;
            }
            view.band_hi = bin.speed_hi;
            if (std::abs(mean) > std::abs(view.max_force)) {
                view.max_force = mean;
                view.max_relative = bin.relative;
            }
        }
        view.bins.push_back(bin);
    }
    return view;
}

} // namespace sectan::diagnosis
