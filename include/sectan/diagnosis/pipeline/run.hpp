// sectan::diagnosis: the one pipeline call.
//
//   sectan::diagnosis::diagnosis_options o;           // thresholds, registry, jobs, holdout
//   const auto r = sectan::diagnosis::run_diagnosis(model, data, o);
//   r.verdict().status;                               // verdict_status::explained, ...
//
// Steps, in order, each done once: screening of the data (and holdout) file (data/screen.hpp)
// and the refusal of what the models cannot take (data/admissible.hpp); the leave-one-run-out diagnosis (diagnose.hpp); when
// o.holdout is set, every candidate is rescored on the holdout trials and ranked again; the
// ambiguity search (fit/ambiguity.hpp) on the final ranking; the verdict (verdict.hpp); per-run
// refits; with o.bootstrap.resamples > 0, the bootstrap of the verdict's candidate
// (bootstrap.hpp); when something is left unexplained, the discrepancy (fit/discrepancy.hpp). The
// result is built at the end and never changed: the reports (report/) only read it.
#pragma once

#include <sectan/diagnosis/data/admissible.hpp>
#include <sectan/diagnosis/data/screen.hpp>
#include <sectan/diagnosis/fit/ambiguity.hpp>
#include <sectan/diagnosis/fit/holdout.hpp>
#include <sectan/diagnosis/fit/refit.hpp>
#include <sectan/diagnosis/pipeline/bootstrap.hpp>
#include <sectan/diagnosis/pipeline/diagnose.hpp>
#include <sectan/diagnosis/pipeline/options.hpp>
#include <sectan/diagnosis/pipeline/verdict.hpp>

#include <algorithm>
#include <optional>
#include <string>
#include <utility>

namespace sectan::diagnosis {

/// What run_diagnosis() found. Every member is const: the result cannot be patched after the
/// call (no assignment either); copy what you want to change.
struct diagnosis_result {
    const diagnosis findings;                     ///< spans, noise, ranked candidates, the final verdict
    const std::optional<holdout_summary> holdout; ///< set when the candidates were scored on a holdout file
    const ambiguity ambiguous;                    ///< per candidate of findings.candidates
    const diagnose_options options;               ///< the thresholds used (quoted by the reports)
    const trial_data data;                        ///< the data file's trials as diagnosed, after screening (drawn by the HTML report)
    const screening screened;                     ///< samples excluded (or, with keep_outliers, only found) in data and holdout
    const std::vector<run_refit> refits;          ///< the verdict's candidate (else the best) refitted per run
    const std::optional<bootstrap_result> bootstrap; ///< the same candidate bootstrapped (options.bootstrap.resamples > 0)
    /// What the verdict's model (the nominal one when unexplained) misses, as a smooth force;
    /// set when the verdict is unexplained or leaves residual spans (discrepancy_step).
    const std::optional<discrepancy_result> discrepancy;
    const std::optional<parameter_priors> priors; ///< the priors applied (diagnosis_options::priors)

    [[nodiscard]] const diagnosis_verdict& verdict() const { return findings.verdict; }
    /// "holdout file" or "leave-one-run-out" (the report's `heldout_method`).
    [[nodiscard]] std::string heldout_method() const { return holdout ? "holdout file" : "leave-one-run-out"; }
};

namespace detail {

/// Hold-out step: rescores every candidate (and rejected pair) on `holdout`, ranks again; an
/// effect not evaluable there joins d.skipped (once).
inline holdout_summary holdout_step(diagnosis& d, const nominal_model& m, const trial_data& holdout,
                                    double start_sigmas = 3) {
    auto s = holdout_nominal(m, holdout, d.noise, start_sigmas);
    auto score = [&](candidate_result& c) {
        const auto sk = score_on_holdout(c, m, holdout, s);
        if (sk && std::none_of(d.skipped.begin(), d.skipped.end(), [&](const skipped_effect& x) { return x.id == sk->id; }))
            d.skipped.push_back(*sk);
    };
    for (auto& c : d.candidates) score(c);
    for (auto& r : d.rejected_pairs) score(r.result);
    std::stable_sort(d.candidates.begin(), d.candidates.end(), better);
    return s;
}

/// The discrepancy (fit/discrepancy.hpp) of the nominal model when the verdict is unexplained,
/// of the verdict's candidate when it is explained but leaves residual spans; else nothing.
inline std::optional<discrepancy_result> discrepancy_step(const diagnosis& d, const nominal_model& m,
                                                          const trial_data& data, const discrepancy_settings& s) {
    const auto& v = d.verdict;
    if (!s.enabled) return std::nullopt;
    if (v.status == verdict_status::unexplained) return fit_discrepancy(m, data, nullptr, s);
    if (v.status == verdict_status::explained && v.residual_spans > 0 && v.candidate < d.candidates.size())
        return fit_discrepancy(m, data, &d.candidates[v.candidate], s);
    return std::nullopt;
}

} // namespace detail

/// Fit, hold-out (or leave-one-run-out) validation, ambiguity and verdict of `data` against `m`.
[[nodiscard]] inline diagnosis_result run_diagnosis(const nominal_model& m, const trial_data& data,
                                                    const diagnosis_options& o = {}) {
    screening found;
    trial_data used = screen_trials(data, o.keep_outliers, found);
    check_admissible(used);
    std::optional<trial_data> holdout;
    if (o.holdout) {
        holdout = screen_trials(*o.holdout, o.keep_outliers, found);
        check_admissible(*holdout);
    }
    const auto registry = registry_with_priors(o.registry, o.effects, o.priors, used); // unknown keys fail here
    auto d = detail::rank_candidates(m, used, registry, o, holdout ? &*holdout : nullptr);
    std::optional<holdout_summary> hs;
    if (holdout) hs = detail::holdout_step(d, m, *holdout, o.start_sigmas);
    auto amb = find_ambiguity(d.candidates, m, used, o.ambiguity);
    d.verdict = with_ambiguity(decide_verdict(d, o, hs ? " (on the data file)" : ""), d.candidates, amb);
    auto refits = d.candidates.empty() ? std::vector<run_refit>{}
                                       : refit_per_run(m, used, d.candidates[d.verdict.candidate], &d.band);
    std::optional<bootstrap_result> boot;
    if (o.bootstrap.resamples > 0 && !d.candidates.empty()) {
        const auto& c = d.candidates[d.verdict.candidate];
        std::optional<heldout_units> units;
        if (c.usable && !c.heldout_run_rms.empty())
            units = heldout_units_of(m, used, d, c, holdout ? &*holdout : nullptr, hs ? &*hs : nullptr, o.bootstrap.block);
        boot = bootstrap_candidate(m, used, c, d.band, o.bootstrap, o.jobs, units);
    }
    auto disc = detail::discrepancy_step(d, m, used, o.discrepancy);
    return {std::move(d),    std::move(hs),    std::move(amb),    static_cast<const diagnose_options&>(o),
            std::move(used), std::move(found), std::move(refits), std::move(boot), std::move(disc),
            o.priors};
}

} // namespace sectan::diagnosis
