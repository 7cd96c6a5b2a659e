// sectan::diagnosis: measurement-noise estimate, white plus AR(1) (per sample).
//
// Applied to the residual of the nominal fit, whose model error is slow next to the noise: a
// local quadratic (in time, half-width k samples) takes out the slow part; samples whose window
// is close to a thrust change are left out (model errors have kinks there). The high-passed
// residual's autocovariances at lags 0..6 are matched, through the same filter, by white noise
// of variance a plus AR(1) noise of variance b and coefficient phi (least squares, a, b >= 0,
// phi on a grid). sigma^2 = a + b is the marginal variance used for the gap.
#pragma once

#include <algorithm>
#include <limits>
#include <utility>
#include <cmath>
#include <vector>

namespace sectan::diagnosis {

struct noise_estimate {
    double sigma = 0;       ///< marginal standard deviation (m/s)
    double sigma_white = 0; ///< white part
    double sigma_ar = 0;    ///< AR(1) part
    double phi = 0;         ///< AR(1) coefficient per sample
    /// Variance of a long mean (or regression slope) relative to white noise of the same sigma.
    [[nodiscard]] double inflation() const {
        if (!(sigma > 0)) return 1.0;
        return (sigma_white * sigma_white + sigma_ar * sigma_ar * (1 + phi) / (1 - phi)) / (sigma * sigma);
    }
    /// Standard deviation of the mean of L consecutive samples.
    [[nodiscard]] double sigma_of_mean(std::size_t L) const {
        double s = 0;
        for (std::size_t lag = 1; lag < L; ++lag) s += 2.0 * double(L - lag) * std::pow(phi, double(lag));
        const double ar = sigma_ar * sigma_ar * (double(L) + s) / (double(L) * double(L));
        return std::sqrt(sigma_white * sigma_white / double(L) + ar);
    }
};

namespace detail {

/// Residual of a local quadratic least-squares fit (in t) around sample i (NaN near the ends).
inline std::vector<double> high_pass(const std::vector<double>& t, const std::vector<double>& y, std::size_t k) {
    std::vector<double> h(y.size(), std::numeric_limits<double>::quiet_NaN());
    if (y.size() < 2 * k + 1) return h;
    for (std::size_t i = k; i + k < y.size(); ++i) {
        double s[5] = {0, 0, 0, 0, 0}, b[3] = {0, 0, 0};
        const double scale = std::max(t[i + k] - t[i - k], 1e-12);
        for (std::size_t j = i - k; j <= i + k; ++j) {
            const double x = (t[j] - t[i]) / scale;
            double xp = 1;
            for (int q = 0; q < 5; ++q) {
                s[q] += xp;
                if (q < 3) b[q] += xp * y[j];
                xp *= x;
            }
        }
        const double a00 = s[0], a01 = s[1], a02 = s[2], a11 = s[2], a12 = s[3], a22 = s[4];
        const double det = a00 * (a11 * a22 - a12 * a12) - a01 * (a01 * a22 - a12 * a02) + a02 * (a01 * a12 - a11 * a02);
        const double c0 = (b[0] * (a11 * a22 - a12 * a12) - a01 * (b[1] * a22 - a12 * b[2]) +
                           a02 * (b[1] * a12 - a11 * b[2])) / det;
        h[i] = y[i] - c0;
    }
    return h;
}

/// Centre-point filter 1 - S of a uniform local quadratic over 2k+1 samples.
inline std::vector<double> high_pass_filter(std::size_t k) {
    const int K = int(k);
    double s0 = 0, s2 = 0, s4 = 0;
    for (int j = -K; j <= K; ++j) {
        s0 += 1;
        s2 += double(j * j);
        s4 += double(j * j) * double(j * j);
    }
    std::vector<double> c(2 * k + 1);
    for (int j = -K; j <= K; ++j) c[std::size_t(j + K)] = -(s4 - s2 * double(j * j)) / (s0 * s4 - s2 * s2);
    c[k] += 1.0;
    return c;
}

/// E[h_i h_{i+lag}] of the filtered unit-variance AR(1) process (phi = 0: white).
inline double filtered_cov(const std::vector<double>& c, double phi, int lag) {
    double s = 0;
    const int n = int(c.size());
    for (int j = 0; j < n; ++j)
        for (int q = 0; q < n; ++q) {
            const int d = std::abs(j - q + lag);
            s += c[std::size_t(j)] * c[std::size_t(q)] * (d == 0 ? 1.0 : (phi == 0 ? 0.0 : std::pow(phi, d)));
        }
    return s;
}

} // namespace detail

/// Estimates the noise from per-run residual series (measurement minus a model) and times;
/// `skip[r][i]` marks samples to leave out (may be empty).
[[nodiscard]] inline noise_estimate estimate_noise(const std::vector<std::vector<double>>& t,
                                                   const std::vector<std::vector<double>>& residual,
                                                   const std::vector<std::vector<char>>& skip = {},
                                                   std::size_t k = 30) {
    constexpr int lags = 7;
    double cov[lags] = {};
    double cnt[lags] = {};
    for (std::size_t r = 0; r < residual.size(); ++r) {
        const std::size_t kk = std::min(k, (residual[r].size() - 1) / 2);
        if (kk < k) continue; // too short for the filter the correction assumes
        const auto h = detail::high_pass(t[r], residual[r], kk);
        auto ok = [&](std::size_t i) { return std::isfinite(h[i]) && (skip.empty() || skip[r].empty() || !skip[r][i]); };
        for (std::size_t i = 0; i < h.size(); ++i) {
            if (!ok(i)) continue;
            for (int l = 0; l < lags && i + std::size_t(l) < h.size(); ++l)
                if (ok(i + std::size_t(l))) {
                    cov[l] += h[i] * h[i + std::size_t(l)];
                    cnt[l] += 1;
                }
        }
    }
    noise_estimate est;
    if (cnt[0] == 0 || cov[0] <= 0) return est;
    double emp[lags];
    for (int l = 0; l < lags; ++l) emp[l] = cnt[l] > 0 ? cov[l] / cnt[l] : 0.0;
    const auto c = detail::high_pass_filter(k);
    double fw[lags];
    for (int l = 0; l < lags; ++l) fw[l] = detail::filtered_cov(c, 0.0, l);
    double best_err = std::numeric_limits<double>::infinity();
    for (int g = 0; g <= 98; ++g) {
        const double phi = 0.01 * g;
        double fa[lags];
        for (int l = 0; l < lags; ++l) fa[l] = detail::filtered_cov(c, phi, l);
        // Least squares for (a, b) >= 0: try the unconstrained solution, then each bound.
        double sww = 0, swa = 0, saa = 0, sew = 0, sea = 0;
        for (int l = 0; l < lags; ++l) {
            sww += fw[l] * fw[l];
            swa += fw[l] * fa[l];
            saa += fa[l] * fa[l];
            sew += emp[l] * fw[l];
            sea += emp[l] * fa[l];
        }
        std::vector<std::pair<double, double>> tries;
        const double det = sww * saa - swa * swa;
        if (det > 1e-12 * sww * saa) tries.push_back({(sew * saa - sea * swa) / det, (sea * sww - sew * swa) / det});
        tries.push_back({std::max(sew / sww, 0.0), 0.0});
        tries.push_back({0.0, std::max(sea / saa, 0.0)});
        for (auto [a, b] : tries) {
            if (a < 0 || b < 0) continue;
            double err = 0;
            for (int l = 0; l < lags; ++l) err += std::pow(emp[l] - a * fw[l] - b * fa[l], 2);
            if (err < best_err) {
                best_err = err;
                est.sigma_white = std::sqrt(a);
                est.sigma_ar = std::sqrt(b);
                est.phi = b > 0 ? phi : 0.0;
            }
        }
    }
    est.sigma = std::hypot(est.sigma_white, est.sigma_ar);
    return est;
}

/// Samples of a run whose noise window is near a thrust change (left out of the estimate).
[[nodiscard]] inline std::vector<char> near_thrust_changes(const std::vector<double>& thrust, std::size_t k,
                                                           std::size_t after = 30) {
    std::vector<char> skip(thrust.size(), 0);
    for (std::size_t i = 1; i < thrust.size(); ++i)
        if (thrust[i] != thrust[i - 1]) {
            const std::size_t a = i > k ? i - k : 0, b = std::min(thrust.size(), i + k + after);
            std::fill(skip.begin() + std::ptrdiff_t(a), skip.begin() + std::ptrdiff_t(b), 1);
        }
    return skip;
}

} // namespace sectan::diagnosis
