// sectan::diagnosis: scoring one candidate: full fit, standard errors, leave-one-run-out.
//
// Held-out error of run k: the candidate is refitted on the other runs (warm start from the full
// fit), then only run k's initial speed is fitted with the effect parameters frozen, and run k's
// residual is what the model could not predict. With a single run the in-sample residual is used.
// A fold whose fit fails makes the candidate unusable (with the reason): scoring the held-out run
// with the full fit's parameters would use parameters that saw it.
//
// Plausibility: a parameter at one of its physical bounds, or with a degenerate covariance (a
// standard error zero, non-finite, below 1e-9 or above 1e3 times the value, or a share in a null
// direction) is flagged; such a fit is a symptom, not a finding, and the verdict (pipeline/verdict.hpp)
// never rests on it.
//
// Long runs are fitted on their coarse copy first (fit/decimate.hpp), then refitted at full
// resolution from there: the results are those of the full data.
#pragma once

#include <sectan/diagnosis/fit/decimate.hpp>
#include <sectan/diagnosis/fit/fit.hpp>
#include <sectan/diagnosis/data/noise.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct candidate_result {
    candidate_spec spec;
    bool usable = false;
    std::vector<double> params, stderr_params;
    std::vector<double> u0;         ///< per run, full fit
    double rss = 0;                 ///< full-fit residual sum of squares
    std::size_t n = 0;
    double bic = 0, delta_bic = 0;  ///< BIC with the AR(1)-effective sample count
    double heldout_rss = 0;
    std::size_t heldout_n = 0;
    double heldout_rms = 0, heldout_gap = 0, shrink = 0;
    std::vector<double> heldout_run_rms;
    std::size_t residual_spans = 0; ///< significant spans left by the full fit (in sample)
    bool heldout_is_in_sample = false;
    std::string unusable_reason;             ///< why usable is false (empty when it is true)
    std::map<std::string, std::string> flags; ///< parameter key -> "at_bound" / "degenerate_covariance"
    [[nodiscard]] bool flagged() const { return !flags.empty(); }
};

/// A fitter with fit_candidate's signature: evaluate_candidate's leave-one-run-out folds use one
/// (tests inject a failing fold through it).
using fold_fitter = std::function<fit_result(const nominal_model&, const trial_data&, const std::vector<std::size_t>&,
                                             const candidate_spec&, std::vector<double>, std::vector<double>,
                                             const fit_settings&)>;

/// The plausibility flags of a fit of `spec` (see above).
[[nodiscard]] inline std::map<std::string, std::string> plausibility_flags(const candidate_spec& spec,
                                                                           const std::vector<double>& theta,
                                                                           const std::vector<double>& stderr_theta,
                                                                           const std::vector<char>& cov_null) {
    std::map<std::string, std::string> flags;
    const auto keys = spec.keys();
    const auto lo = spec.lower_bounds(), hi = spec.upper_bounds();
    auto at = [](double x, double b) { return !std::isnan(b) && std::abs(x - b) <= 1e-6 * std::max(1.0, std::abs(b)); };
    for (std::size_t q = 0; q < keys.size() && q < theta.size(); ++q) {
        if (lo[q] == hi[q]) continue; // fixed by a prior (model/priors.hpp): not fitted
        if (at(theta[q], lo[q]) || at(theta[q], hi[q])) flags[keys[q]] = "at_bound";
        else if ((q < cov_null.size() && cov_null[q]) || q >= stderr_theta.size() || !std::isfinite(stderr_theta[q]) ||
                 !(stderr_theta[q] > 1e-9 * std::abs(theta[q])) || // "+- 0": no parameter is known to 9 digits
                 !(stderr_theta[q] <= 1e3 * std::abs(theta[q])))    // no information: e.g. a lag of 1.5e9 +- 1.9e15 s
            flags[keys[q]] = "degenerate_covariance";
    }
    return flags;
}

/// An effect left out of the ranking, and why (a column the data lacks, a constant channel...).
struct skipped_effect {
    std::string id, reason;
};

/// gap = sqrt(max(rms^2 - sigma^2, 0)).
[[nodiscard]] inline double gap_of(double rms, double sigma) { return std::sqrt(std::max(rms * rms - sigma * sigma, 0.0)); }

[[nodiscard]] inline std::vector<std::size_t> all_runs(const trial_data& d) {
    std::vector<std::size_t> r(d.runs.size());
    for (std::size_t k = 0; k < r.size(); ++k) r[k] = k;
    return r;
}

namespace detail {

/// fit_candidate on the full data, started from the optimum on the coarse copy when there is one.
inline fit_result fit_coarse_to_fine(const fold_fitter& fit, const nominal_model& m, const trial_data& data,
                                     const trial_data* coarse, const std::vector<std::size_t>& runs,
                                     const candidate_spec& spec, std::vector<double> theta0, std::vector<double> u0,
                                     const fit_settings& settings) {
    if (coarse) {
        fit_settings s = settings;
        s.covariance = false;
        auto f = fit(m, *coarse, runs, spec, theta0, u0, s);
        if (f.usable) {
            theta0 = std::move(f.theta);
            u0 = std::move(f.u0);
        }
    }
    return fit(m, data, runs, spec, std::move(theta0), std::move(u0), settings);
}

} // namespace detail

/// Fits and scores `spec`; `u0_start` are the nominal fit's initial speeds; `starts` replaces
/// the effects' own starting points (e.g. a pair warm-started from its singles' fits); `band`
/// bounds every run's start (fit/start.hpp); `fold_fit` fits the leave-one-run-out folds.
[[nodiscard]] inline candidate_result evaluate_candidate(const nominal_model& m, const trial_data& data,
                                                         const candidate_spec& spec,
                                                         const std::vector<double>& u0_start,
                                                         const noise_estimate& noise,
                                                         const std::vector<std::vector<double>>& starts = {},
                                                         const start_band* band = nullptr,
                                                         const fold_fitter& fold_fit = fit_candidate) {
    candidate_result c;
    c.spec = spec;
    const auto runs = all_runs(data);
    fit_settings full;
    full.covariance = true;
    full.band = band;
    fit_settings coarse_settings; // the coarse search: same start band, no covariance
    coarse_settings.band = band;
    const auto coarse = coarse_data(m, data);
    const trial_data* cd = coarse ? &*coarse : nullptr;
    const auto start_list = starts.empty() ? starting_points(spec, m, data) : starts;
    fit_result best;
    best.rss = std::numeric_limits<double>::infinity();
    if (cd) { // the best start on the coarse copy, refined at full resolution
        fit_result c_best;
        c_best.rss = best.rss;
        for (const auto& start : start_list) {
            auto f = fit_candidate(m, *cd, runs, spec, start, u0_start, coarse_settings);
            if (f.usable && f.rss < c_best.rss) c_best = std::move(f);
        }
        if (std::isfinite(c_best.rss)) best = fit_candidate(m, data, runs, spec, c_best.theta, c_best.u0, full);
        if (!best.usable) best.rss = std::numeric_limits<double>::infinity();
    }
    if (!std::isfinite(best.rss))
        for (const auto& start : start_list) {
            auto f = fit_candidate(m, data, runs, spec, start, u0_start, full);
            if (f.usable && f.rss < best.rss) best = std::move(f);
        }
    if (!std::isfinite(best.rss)) { // no usable fit
        c.unusable_reason = "the fit on all runs failed (non-finite simulation from every starting point)";
        return c;
    }
    c.usable = true;
    c.params = best.theta;
    c.u0 = best.u0;
    c.rss = best.rss;
    c.n = best.n;
    const std::size_t p_total = spec.size() - spec.fixed_indices().size() + runs.size(); // fitted parameters
    const double s2 = c.rss / double(std::max<std::size_t>(c.n - p_total, 1));
    for (std::size_t k = 0; k < spec.size(); ++k)
        c.stderr_params.push_back(k < best.cov_diag.size() ? std::sqrt(std::max(best.cov_diag[k], 0.0) * s2 * noise.inflation())
                                                           : std::numeric_limits<double>::quiet_NaN());
    c.flags = plausibility_flags(spec, c.params, c.stderr_params, best.cov_null);
    const double n_eff = double(c.n) / noise.inflation();
    c.bic = n_eff * std::log(c.rss / double(c.n)) + double(p_total) * std::log(n_eff);
    if (runs.size() < 2 || spec.size() == 0) {
        // Nothing is shared between runs (or nothing to hold out): in-sample is the prediction.
        c.heldout_is_in_sample = runs.size() < 2;
        c.heldout_rss = c.rss;
        c.heldout_n = c.n;
        for (std::size_t k = 0; k < runs.size(); ++k) {
            const auto y = simulate_run(m, spec.effects, c.params, data.runs[k], c.u0[k]);
            double s = 0;
            for (std::size_t i = 0; i < y.size(); ++i) s += (y[i] - data.runs[k].speed[i]) * (y[i] - data.runs[k].speed[i]);
            c.heldout_run_rms.push_back(std::sqrt(s / double(y.size())));
        }
    } else {
        for (std::size_t k = 0; k < runs.size(); ++k) {
            std::vector<std::size_t> train;
            std::vector<double> u0_train;
            for (std::size_t j = 0; j < runs.size(); ++j)
                if (j != k) {
                    train.push_back(j);
                    u0_train.push_back(c.u0[j]);
                }
            fit_settings fold;
            fold.band = band;
            auto f = detail::fit_coarse_to_fine(fold_fit, m, data, cd, train, spec, c.params, u0_train, fold);
            fit_result h;
            if (f.usable) {
                fit_settings fixed = fold;
                fixed.fix_theta = true;
                h = fold_fit(m, data, {k}, spec, f.theta, {c.u0[k]}, fixed);
            }
            if (!f.usable || !h.usable) {
                // Never score run k with parameters that saw it: the candidate cannot be validated.
                c.usable = false;
                c.unusable_reason = sectan::message("leave-one-run-out fold without run '", data.runs[k].label, "': ",
                                                    f.usable ? "predicting the held-out run failed" : "the fit failed",
                                                    " (no held-out score without leaked parameters)");
                c.heldout_rss = c.heldout_rms = c.heldout_gap = std::numeric_limits<double>::infinity();
                c.shrink = -std::numeric_limits<double>::infinity();
                c.heldout_run_rms.clear();
                return c;
            }
            c.heldout_rss += h.rss;
            c.heldout_n += h.n;
            c.heldout_run_rms.push_back(std::sqrt(h.rss / double(h.n)));
        }
    }
    c.heldout_rms = std::sqrt(c.heldout_rss / double(c.heldout_n));
    c.heldout_gap = gap_of(c.heldout_rms, noise.sigma);
    return c;
}

} // namespace sectan::diagnosis
