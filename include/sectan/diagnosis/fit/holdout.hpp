// sectan::diagnosis: calibrate here, validate there (`--holdout FILE.csv`).
//
// The candidates are fitted on the runs of the data file (diagnose()); each is then frozen and
// predicts every run of the holdout file, only the run's initial speed being fitted (it is a
// nuisance, as in leave-one-run-out). The held-out metrics of every candidate (RMS, gap, shrink,
// per-run RMS) are replaced by these, the ranking is redone, and so is the verdict, with the
// same rules as diagnose(). The noise of the holdout trials is estimated on them, the same way
// diagnose() does on the data (a high-pass of the nominal residual): new trials may be noisier.
#pragma once

#include <sectan/diagnosis/pipeline/diagnose.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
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
};

namespace detail {

/// Predicts the holdout runs with frozen parameters; fills the held-out fields of c.
inline void predict_holdout(const nominal_model& m, const trial_data& holdout, candidate_result& c) {
    c.heldout_rss = 0;
    c.heldout_n = 0;
    c.heldout_run_rms.clear();
    c.heldout_is_in_sample = false;
    fit_settings fixed;
    fixed.fix_theta = true;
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

/// Replaces the held-out metrics of `d` (fitted on `data`) by predictions of `holdout`.
[[nodiscard]] inline holdout_summary apply_holdout(diagnosis& d, const nominal_model& m, const trial_data& holdout,
                                                   const diagnose_options& opt = {}) {
    if (holdout.runs.empty()) throw sectan::input_error(holdout.source + ": no runs");
    holdout_summary s;
    s.source = holdout.source;
    s.samples = holdout.samples();
    for (const auto& r : holdout.runs) s.runs.push_back(r.label);

    // Nominal prediction and the holdout trials' own noise.
    candidate_result nominal;
    nominal.usable = true;
    detail::predict_holdout(m, holdout, nominal);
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
    if (!(s.noise.sigma > 0)) s.noise = d.noise;
    s.nominal_rms = nominal.heldout_rms;
    s.nominal_gap = gap_of(s.nominal_rms, s.noise.sigma);
    s.nominal_run_rms = nominal.heldout_run_rms;

    auto score = [&](candidate_result& c) {
        if (!c.usable) return;
        for (const auto& e : c.spec.effects)
            if (auto why = e->skip_reason(holdout)) {
                // Not evaluable on these trials (a channel they lack): ranked last, and said why.
                c.usable = false;
                c.heldout_rms = c.heldout_gap = INFINITY;
                c.shrink = -INFINITY;
                c.heldout_run_rms.clear();
                const bool listed = std::any_of(d.skipped.begin(), d.skipped.end(),
                                                [&](const skipped_effect& x) { return x.id == e->id(); });
                if (!listed) d.skipped.push_back({e->id(), "not evaluable on the holdout file " + holdout.source + ": " + *why});
                return;
            }
        detail::predict_holdout(m, holdout, c);
        c.heldout_gap = gap_of(c.heldout_rms, s.noise.sigma);
        c.shrink = s.nominal_gap > 0 ? 1 - c.heldout_gap / s.nominal_gap : 0.0;
    };
    for (auto& c : d.candidates) score(c);
    for (auto& r : d.rejected_pairs) score(r.result);
    std::stable_sort(d.candidates.begin(), d.candidates.end(), detail::better);
    decide_verdict(d, opt, " (on the data file)");
    return s;
}

/// The `holdout` object of the report (null-free numbers only).
[[nodiscard]] inline nlohmann::json to_json(const holdout_summary& s) {
    auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
    return {{"source", s.source},
            {"runs", s.runs},
            {"samples", s.samples},
            {"noise_sigma", num(s.noise.sigma)},
            {"nominal", {{"rms", num(s.nominal_rms)}, {"gap", num(s.nominal_gap)}, {"heldout_run_rms", s.nominal_run_rms}}},
            {"method", "parameters fitted on the data file, frozen; each holdout run's initial speed fitted"}};
}

} // namespace sectan::diagnosis
