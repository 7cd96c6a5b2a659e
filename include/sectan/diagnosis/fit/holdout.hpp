// sectan::diagnosis: calibrate here, validate there (`--holdout FILE.csv`).
//
// A candidate fitted on the runs of the data file is frozen and predicts every run of the
// holdout file, only the run's initial speed being fitted (it is a nuisance, as in
// leave-one-run-out). The noise of the holdout trials is estimated on them, the same way the
// pipeline does on the data (a high-pass of the nominal residual): new trials may be noisier.
// Each holdout run's start is held to its measured start (fit/start.hpp) with that noise.
// The pipeline (pipeline/run.hpp) rescores every candidate with these and ranks them again.
#pragma once

#include <sectan/diagnosis/data/noise.hpp>
#include <sectan/diagnosis/fit/evaluate.hpp>
#include <sectan/diagnosis/model/simulate.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct holdout_summary {
    std::string source;
    std::vector<std::string> runs;
    std::size_t samples = 0;
    noise_estimate noise;
    double nominal_rms = 0, nominal_gap = 0;
    std::vector<double> nominal_run_rms;
    start_band band; ///< the holdout runs' start bands
};

namespace detail {

/// Predicts the holdout runs with frozen parameters; fills the held-out fields of c.
inline void predict_holdout(const nominal_model& m, const trial_data& holdout, candidate_result& c,
                            const start_band& band) {
    c.heldout_rss = 0;
    c.heldout_n = 0;
    c.heldout_run_rms.clear();
    c.heldout_is_in_sample = false;
    fit_settings fixed;
    fixed.fix_theta = true;
    fixed.band = &band;
    for (std::size_t k = 0; k < holdout.runs.size(); ++k) {
        auto h = fit_candidate(m, holdout, {k}, c.spec, c.params, {holdout.runs[k].speed.front()}, fixed);
        if (!h.usable) {
            c.usable = false;
            c.heldout_rss = INFINITY;
            c.heldout_n = 1;
            c.heldout_run_rms.push_back(INFINITY);
            continue;
        }
        c.heldout_rss += h.rss;
        c.heldout_n += h.n;
        c.heldout_run_rms.push_back(std::sqrt(h.rss / double(h.n)));
    }
    c.heldout_rms = std::sqrt(c.heldout_rss / double(std::max<std::size_t>(c.heldout_n, 1)));
}

} // namespace detail

/// The holdout trials' nominal prediction and noise; `fallback` is the noise used when none can
/// be estimated on them (every window near a thrust change); starts within start_sigmas of it.
[[nodiscard]] inline holdout_summary holdout_nominal(const nominal_model& m, const trial_data& holdout,
                                                     const noise_estimate& fallback, double start_sigmas = 3) {
    if (holdout.runs.empty()) throw sectan::input_error(holdout.source + ": no runs");
    holdout_summary s;
    s.source = holdout.source;
    s.samples = holdout.samples();
    for (const auto& r : holdout.runs) s.runs.push_back(r.label);
    std::vector<std::vector<double>> ts, res;
    std::vector<std::vector<char>> skip;
    fit_settings fixed;
    for (std::size_t k = 0; k < holdout.runs.size(); ++k) {
        const auto& run = holdout.runs[k];
        const auto f = fit_candidate(m, holdout, {k}, {}, {}, {run.speed.front()}, fixed);
        const auto y = simulate_run(m, {}, {}, run, f.u0[0]);
        std::vector<double> r(y.size());
        for (std::size_t i = 0; i < y.size(); ++i) r[i] = run.speed[i] - y[i];
        ts.push_back(run.t);
        res.push_back(std::move(r));
        skip.push_back(near_thrust_changes(run.thrust, 30));
    }
    s.noise = estimate_noise(ts, res, skip);
    if (!(s.noise.sigma > 0)) s.noise = estimate_noise(ts, res);
    if (!(s.noise.sigma > 0)) s.noise = fallback;
    s.band = make_start_band(holdout, s.noise.sigma, start_sigmas);
    candidate_result nominal;
    nominal.usable = true;
    detail::predict_holdout(m, holdout, nominal, s.band);
    s.nominal_rms = nominal.heldout_rms;
    s.nominal_gap = gap_of(s.nominal_rms, s.noise.sigma);
    s.nominal_run_rms = nominal.heldout_run_rms;
    return s;
}

/// Replaces the held-out metrics of `c` by its predictions of the holdout trials. An effect
/// of `c` that cannot be evaluated there (a channel they lack) makes `c` unusable, ranked
/// last; it is returned with the reason.
inline std::optional<skipped_effect> score_on_holdout(candidate_result& c, const nominal_model& m,
                                                      const trial_data& holdout, const holdout_summary& s) {
    if (!c.usable) return {};
    for (const auto& e : c.spec.effects)
        if (auto why = e->skip_reason(holdout)) {
            c.usable = false;
            c.heldout_rms = c.heldout_gap = INFINITY;
            c.shrink = -INFINITY;
            c.heldout_run_rms.clear();
            return skipped_effect{e->id(), "not evaluable on the holdout file " + holdout.source + ": " + *why};
        }
    detail::predict_holdout(m, holdout, c, s.band);
    c.heldout_gap = gap_of(c.heldout_rms, s.noise.sigma);
    c.shrink = s.nominal_gap > 0 ? 1 - c.heldout_gap / s.nominal_gap : 0.0;
    return {};
}

} // namespace sectan::diagnosis
