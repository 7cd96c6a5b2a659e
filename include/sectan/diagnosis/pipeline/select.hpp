// sectan::diagnosis: the structure search beyond pairs (issue 16 item 2), run by rank_candidates
// (pipeline/diagnose.hpp) after the singles and the pair search.
//
// The path has one step per model size m = 1..max_terms:
//   m = 1  the best single (lowest held-out RMS);
//   m = 2  the best pair of the anchored pair search (a superset of "the best single plus each
//          other term", so never worse than the plain forward step);
//   m >= 3 forward: the step m-1 model plus each term not in it (catalogue effect or channel
//          term), warm-started from step m-1's fit and the term's single fit; the one with the
//          lowest held-out RMS is step m. Backward check: each (m-1)-term subset that drops an
//          earlier term is scored too (cached fits reused); one that beats step m-1 replaces it.
// The path grows past step m only while step m would have triggered the pair search (held-out
// shrink below pair_trigger_shrink or significant spans left), so a noise-level model stops it.
// Work bound: at step m >= 3 at most n - (m-1) forward and m - 1 backward fits, i.e. at most
// n per step and (max_terms - 2) * n fits beyond the singles and pairs (n usable terms).
//
// Guards (which steps may be chosen): step 1 without plausibility flags; step 2 the pair rule
// (pair_rejection: held-out gap cut by pair_gap_ratio, BIC margin, every parameter significant);
// steps m >= 3 the same rule against the last admissible smaller step (held-out gap cut by
// pair_gap_ratio, BIC margin, every parameter beyond pair_param_z standard errors) and no
// plausibility flag. So a model never gets past a smaller one by a test that smaller one had to
// pass against its own predecessor (a three-term model jumping an inadmissible pair must beat the
// single as a pair would have had to).
//
// Parsimony (one-standard-error rule, Hastie, Tibshirani & Friedman, ESL 7.10): among admissible
// steps take the one with the lowest held-out RMS, r*, with standard error se*; the chosen model
// is the admissible step with the fewest terms whose held-out RMS <= r* + se*. A larger model is
// kept only when the smaller one is worse by more than the resolution of the held-out estimate.
#pragma once

#include <sectan/diagnosis/fit/evaluate.hpp>
#include <sectan/diagnosis/pipeline/options.hpp>
#include <sectan/diagnosis/pipeline/verdict.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct structure_step {
    candidate_result model; ///< the step's fit, held-out fields as ranked (holdout file when given)
    double heldout_se = 0;  ///< standard error of model.heldout_rms (heldout_rms_se)
    bool admissible = false;
    std::string rejection;  ///< why not admissible (empty when it is)
    bool backward = false;  ///< this step was replaced by the backward check
    bool chosen = false;
};

struct structure_path {
    std::vector<structure_step> steps; ///< steps[m-1] has m terms
    std::size_t chosen = 0;            ///< index in steps; steps.size() when no step is admissible
    double threshold = 0;              ///< r* + se* of the one-standard-error rule
    std::size_t fits = 0, max_fits = 0; ///< fits made past the singles and pairs, and their bound
    [[nodiscard]] const structure_step* chosen_step() const { return chosen < steps.size() ? &steps[chosen] : nullptr; }
};

/// The bound on the fits of the forward/backward steps m = 3..max_terms with n terms (see above).
[[nodiscard]] inline std::size_t max_structure_fits(std::size_t n, std::size_t max_terms) {
    return max_terms > 2 ? (max_terms - 2) * n : 0;
}

/// Standard error of c.heldout_rms from the spread of the per-run held-out mean squared errors
/// e_k = heldout_run_rms[k]^2, runs weighted by their sample counts w_k (the held-out MSE is
/// sum w_k e_k / W): se(MSE)^2 = K/(K-1) sum (w_k/W)^2 (e_k - MSE)^2, the cluster (run) robust
/// variance of a weighted mean: runs, not samples, are the independent units (samples within a
/// run share the noise's correlation and the fitted start). se(RMS) = se(MSE) / (2 RMS), the
/// delta method. Zero with fewer than two held-out runs (no spread to measure).
[[nodiscard]] inline double heldout_rms_se(const candidate_result& c, const std::vector<double>& run_weights) {
    const std::size_t k = c.heldout_run_rms.size();
    if (k < 2 || run_weights.size() != k || !(c.heldout_rms > 0) || !std::isfinite(c.heldout_rms)) return 0;
    double w = 0, mse = 0;
    for (std::size_t i = 0; i < k; ++i) {
        w += run_weights[i];
        mse += run_weights[i] * c.heldout_run_rms[i] * c.heldout_run_rms[i];
    }
    mse /= w;
    double v = 0;
    for (std::size_t i = 0; i < k; ++i) {
        const double e = c.heldout_run_rms[i] * c.heldout_run_rms[i] - mse;
        v += (run_weights[i] / w) * (run_weights[i] / w) * e * e;
    }
    return std::sqrt(v * double(k) / double(k - 1)) / (2 * c.heldout_rms);
}

namespace detail {
/// Why a fitted model cannot be a step of the path whatever the others ("" when it can).
[[nodiscard]] inline std::string unfit_reason(const candidate_result& c) {
    if (!c.usable) return "fit failed";
    if (c.flagged()) return "a parameter at its bound or with a degenerate covariance";
    return {};
}
} // namespace detail

/// Why the step `c` (m >= 3 terms) may not be chosen over `previous` (empty: it may).
[[nodiscard]] inline std::string extension_rejection(const candidate_result& c, const candidate_result& previous,
                                                     const diagnose_options& opt) {
    if (auto why = detail::unfit_reason(c); !why.empty()) return why;
    if (!(c.heldout_gap <= opt.pair_gap_ratio * previous.heldout_gap))
        return sectan::message("held-out gap not ", detail::gap_cut_words(opt.pair_gap_ratio), " relative to the ",
                               previous.spec.size(), "-term model");
    if (!(c.bic < previous.bic - opt.pair_delta_bic))
        return sectan::message("BIC not lower than the ", previous.spec.size(), "-term model's by the required margin");
    for (std::size_t q = 0; q < c.params.size(); ++q)
        if (!(std::abs(c.params[q]) > opt.pair_param_z * c.stderr_params[q]))
            return sectan::message("parameter ", c.spec.keys()[q], " not significant (< ", opt.pair_param_z, " stderr)");
    return {};
}

/// Fits and scores specs (warm starts, one per spec), as the ranking does.
using structure_fitter =
    std::function<std::vector<candidate_result>(const std::vector<candidate_spec>&, const std::vector<std::vector<double>>&)>;

namespace detail {

inline std::string spec_key(const candidate_spec& s) {
    std::string k;
    for (const auto& id : s.ids()) k += (k.empty() ? "" : "+") + id;
    return k;
}

/// `terms` (a subset of `pool`) in the pool's order, with their parameters from `from` (by effect).
inline std::pair<candidate_spec, std::vector<double>>
ordered_spec(const std::vector<effect_ptr>& pool, const std::vector<effect_ptr>& terms,
             const std::vector<std::pair<effect_ptr, std::vector<double>>>& from) {
    candidate_spec s;
    std::vector<double> warm;
    for (const auto& e : pool) {
        if (std::find(terms.begin(), terms.end(), e) == terms.end()) continue;
        s.effects.push_back(e);
        for (const auto& [f, p] : from)
            if (f == e) warm.insert(warm.end(), p.begin(), p.end());
    }
    return {std::move(s), std::move(warm)};
}

/// Each effect of c with its slice of c.params.
inline std::vector<std::pair<effect_ptr, std::vector<double>>> params_by_effect(const candidate_result& c) {
    std::vector<std::pair<effect_ptr, std::vector<double>>> out;
    std::size_t q = 0;
    for (const auto& e : c.spec.effects) {
        const std::size_t np = candidate_spec{{e}}.size();
        out.push_back({e, std::vector<double>(c.params.begin() + std::ptrdiff_t(q), c.params.begin() + std::ptrdiff_t(q + np))});
        q += np;
    }
    return out;
}

} // namespace detail

/// The path (see the top of this file). `known`: every single and pair already fitted and scored
/// (accepted or not); `pool`: the usable terms in registry order; `run_weights`: samples per
/// held-out run; `pair_guard`: the pair rule (empty reason: accepted); `extend`: may the path
/// grow past this model; `fit`: fits new specs. Candidates compare by held-out RMS (`better`).
[[nodiscard]] inline structure_path
search_structure(const std::vector<candidate_result>& known, const std::vector<effect_ptr>& pool,
                 const diagnose_options& opt, const std::vector<double>& run_weights,
                 const std::function<std::string(const candidate_result&, const candidate_result&)>& pair_guard,
                 const std::function<bool(const candidate_result&)>& extend, const structure_fitter& fit) {
    structure_path path;
    path.max_fits = max_structure_fits(pool.size(), opt.max_terms);
    auto lower = [](const candidate_result& a, const candidate_result& b) {
        return a.usable && (!b.usable || a.heldout_rms < b.heldout_rms);
    };
    auto step_of = [](const candidate_result& c) {
        structure_step s;
        s.model = c;
        return s;
    };
    std::map<std::string, candidate_result> cache;
    const candidate_result* best[2] = {nullptr, nullptr};
    for (const auto& c : known) {
        cache.emplace(detail::spec_key(c.spec), c);
        const std::size_t m = c.spec.effects.size();
        if (m >= 1 && m <= 2 && c.usable && (!best[m - 1] || lower(c, *best[m - 1]))) best[m - 1] = &c;
    }
    if (!best[0] || opt.max_terms < 1) {
        path.chosen = 0;
        return path;
    }
    path.steps.push_back(step_of(*best[0]));
    if (opt.max_terms >= 2 && best[1] && extend(*best[0])) path.steps.push_back(step_of(*best[1]));
    // Forward steps m >= 3, each with its backward check.
    while (path.steps.size() >= 2 && path.steps.size() < opt.max_terms && extend(path.steps.back().model)) {
        const auto& prev = path.steps.back().model;
        auto from = detail::params_by_effect(prev);
        std::vector<candidate_spec> specs;
        std::vector<std::vector<double>> warm;
        for (const auto& e : pool) {
            if (std::find(prev.spec.effects.begin(), prev.spec.effects.end(), e) != prev.spec.effects.end()) continue;
            const auto single = cache.find(detail::spec_key({{e}}));
            if (single == cache.end() || !single->second.usable) continue; // no start for this term
            auto terms = prev.spec.effects;
            terms.push_back(e);
            auto with = from;
            with.push_back({e, single->second.params});
            auto [s, w] = detail::ordered_spec(pool, terms, with);
            specs.push_back(std::move(s));
            warm.push_back(std::move(w));
        }
        if (specs.empty()) break;
        auto fitted = fit(specs, warm);
        path.fits += fitted.size();
        const candidate_result* next = nullptr;
        for (const auto& c : fitted) {
            cache[detail::spec_key(c.spec)] = c;
            if (c.usable && (!next || lower(c, *next))) next = &cache[detail::spec_key(c.spec)];
        }
        if (!next) break;
        const candidate_result step = *next;
        // Backward check: drop each earlier term (the newest is the one just added).
        const effect_ptr newest = [&] {
            for (const auto& e : step.spec.effects)
                if (std::find(prev.spec.effects.begin(), prev.spec.effects.end(), e) == prev.spec.effects.end()) return e;
            return step.spec.effects.back();
        }();
        const auto from_step = detail::params_by_effect(step);
        std::vector<candidate_spec> drop_specs;
        std::vector<std::vector<double>> drop_warm;
        std::vector<std::string> drop_keys;
        for (const auto& e : step.spec.effects) {
            if (e == newest) continue;
            auto terms = step.spec.effects;
            terms.erase(std::find(terms.begin(), terms.end(), e));
            auto [s, w] = detail::ordered_spec(pool, terms, from_step);
            drop_keys.push_back(detail::spec_key(s));
            if (cache.count(drop_keys.back())) continue;
            drop_specs.push_back(std::move(s));
            drop_warm.push_back(std::move(w));
        }
        if (!drop_specs.empty()) {
            auto dropped = fit(drop_specs, drop_warm);
            path.fits += dropped.size();
            for (auto& c : dropped) cache[detail::spec_key(c.spec)] = std::move(c);
        }
        structure_step& last = path.steps.back();
        for (const auto& k : drop_keys) {
            const auto& c = cache.at(k);
            if (lower(c, last.model)) {
                last.model = c;
                last.backward = true;
            }
        }
        path.steps.push_back(step_of(step));
    }
    // Guards, then the one-standard-error rule among the admissible steps.
    const candidate_result* reference = nullptr;
    for (std::size_t i = 0; i < path.steps.size(); ++i) {
        auto& s = path.steps[i];
        s.heldout_se = heldout_rms_se(s.model, run_weights);
        if (i == 0) s.rejection = detail::unfit_reason(s.model);
        else if (i == 1) {
            s.rejection = pair_guard(s.model, path.steps[0].model);
            if (s.rejection.empty()) s.rejection = detail::unfit_reason(s.model);
        } else
            s.rejection = extension_rejection(s.model, reference ? *reference : path.steps[0].model, opt);
        s.admissible = s.rejection.empty();
        if (s.admissible) reference = &s.model;
    }
    std::size_t b = path.steps.size();
    for (std::size_t i = 0; i < path.steps.size(); ++i)
        if (path.steps[i].admissible && (b == path.steps.size() || path.steps[i].model.heldout_rms < path.steps[b].model.heldout_rms)) b = i;
    path.chosen = b;
    if (b == path.steps.size()) return path;
    path.threshold = path.steps[b].model.heldout_rms + path.steps[b].heldout_se;
    for (std::size_t i = 0; i < path.steps.size(); ++i)
        if (path.steps[i].admissible && path.steps[i].model.heldout_rms <= path.threshold) {
            path.chosen = i;
            break;
        }
    path.steps[path.chosen].chosen = true;
    return path;
}

} // namespace sectan::diagnosis
