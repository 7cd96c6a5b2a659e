// sectan::diagnosis: the whole diagnosis (where, which, how far, verdict).
//
//   auto reg = sectan::diagnosis::catalogue();
//   auto d = sectan::diagnosis::diagnose(model, data, reg, {});
//
// 1. The nominal model is fitted (initial speeds only), the noise is estimated from its residual,
//    the nominal envelope (sectan bracket) is compared with the data: spans, resistance view.
// 2. Every applicable effect is fitted and scored by leave-one-run-out error and BIC; pairs of
//    the best few are tried when no single effect leaves a noise-level residual, and kept only
//    when clearly better.
// 3./4. Held-out gap shrink and the verdict (none / unexplained / explained, with the effects
//    that explain the data equally well listed as ambiguous).
#pragma once

#include <sectan/diagnosis/model/envelope.hpp>
#include <sectan/diagnosis/fit/evaluate.hpp>
#include <sectan/diagnosis/pipeline/parallel.hpp>
#include <sectan/diagnosis/fit/residual.hpp>
#include <sectan/diagnosis/fit/spans.hpp>

#include <algorithm>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct diagnose_options {
    std::vector<std::string> effects; ///< ids to try; empty: the registry's defaults
    unsigned jobs = 1;
    std::function<void(std::size_t done, std::size_t total)> progress;
    span_settings spans;
    double explained_fraction = 0.5; ///< shrink needed for "explained"
    bool pairs = true;
    std::size_t pair_anchors = 2;    ///< pairs: each of the best singles with every other effect
    double pair_trigger_shrink = 0.9; ///< try pairs when the best single shrinks less
    double pair_gap_ratio = 0.5;      ///< a pair must at least halve the best single's gap...
    double pair_delta_bic = 10;       ///< ...and lower BIC by this much
    double ambiguity_chi2 = 10;       ///< held-out RSS difference (in noise units) for "ambiguous"
};

struct skipped_effect {
    std::string id, reason;
};

struct rejected_pair {
    candidate_result result;
    std::string reason;
};

struct diagnosis_verdict {
    std::string status; ///< none | unexplained | explained
    std::vector<std::string> effects;
    std::map<std::string, double> params;
    double shrink = 0;
    std::vector<std::vector<std::string>> ambiguous_with;
    std::size_t residual_spans = 0; ///< significant spans left by the verdict's candidate
    std::string reason;
};

struct diagnosis {
    nominal_model model;
    std::string source;
    std::size_t runs = 0, samples = 0;
    noise_estimate noise;
    candidate_result nominal;
    double nominal_rms = 0, nominal_gap = 0;
    std::vector<envelope> envelopes; ///< per run, from the nominal fit's initial speed
    std::vector<gap_span> spans;
    resistance_view resistance;
    std::vector<candidate_result> candidates; ///< best first
    std::vector<rejected_pair> rejected_pairs;
    std::vector<skipped_effect> skipped;
    diagnosis_verdict verdict;
    double width_tol = 0;
    noise_estimate noise_filter; ///< first-stage (high-pass) estimate, used for the spans
    bool noise_refined = false;  ///< sigma taken from a noise-level candidate's residual
    std::vector<std::string> noise_from;
};

namespace detail {

inline std::size_t count_residual_spans(const nominal_model& m, const trial_data& data, const candidate_result& c,
                                        const noise_estimate& noise, const span_settings& s) {
    if (!c.usable) return 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < data.runs.size(); ++k) {
        const auto y = simulate_run(m, c.spec.effects, c.params, data.runs[k], c.u0[k]);
        n += find_spans(data.runs[k], k, y, y, noise, s).size();
    }
    return n;
}

inline bool better(const candidate_result& a, const candidate_result& b) {
    if (a.usable != b.usable) return a.usable;
    return a.heldout_rms < b.heldout_rms;
}

} // namespace detail

/// The verdict from d's spans and ranked candidates: none (no significant span), unexplained (no
/// usable candidate, or the best removes less than opt.explained_fraction of the held-out gap), or
/// explained (with the effects, parameters and any candidates that fit as well). `residual_where`
/// names where the residual spans were counted when that is not obvious.
inline void decide_verdict(diagnosis& d, const diagnose_options& opt = {}, const char* residual_where = "") {
    auto& v = d.verdict;
    v = {};
    if (d.spans.empty()) {
        v.status = "none";
        v.reason = "the measurement stays within the noise threshold of the nominal envelope";
        return;
    }
    if (d.candidates.empty() || !d.candidates.front().usable) {
        v.status = "unexplained";
        v.reason = "no candidate effect could be fitted";
        return;
    }
    const auto& best = d.candidates.front();
    v.shrink = best.shrink;
    if (best.shrink < opt.explained_fraction) {
        v.status = "unexplained";
        v.reason = "the best candidate removes less than half of the held-out gap";
        return;
    }
    v.status = "explained";
    v.effects = best.spec.ids();
    const auto keys = best.spec.keys();
    for (std::size_t q = 0; q < keys.size(); ++q) v.params[keys[q]] = best.params[q];
    const double unit = d.noise.sigma * d.noise.sigma * d.noise.inflation();
    for (std::size_t j = 1; j < d.candidates.size(); ++j) {
        const auto& c = d.candidates[j];
        if (c.usable && c.shrink >= opt.explained_fraction && (c.heldout_rss - best.heldout_rss) / unit < opt.ambiguity_chi2)
            v.ambiguous_with.push_back(c.spec.ids());
    }
    v.reason = v.ambiguous_with.empty() ? "the best candidate removes at least half of the held-out gap"
                                        : "explained, but other candidates fit the held-out data as well";
    v.residual_spans = best.residual_spans;
    if (best.residual_spans > 0)
        v.reason += sectan::detail::message("; but ", best.residual_spans, " significant spans remain in its residual", residual_where,
                                            ": the explanation is incomplete (an effect outside the catalogue, or a confound)");
}

[[nodiscard]] inline diagnosis diagnose(const nominal_model& m, const trial_data& data, const effect_registry& registry,
                                        const diagnose_options& opt = {}) {
    diagnosis d;
    d.model = m;
    d.source = data.source;
    d.runs = data.runs.size();
    d.samples = data.samples();
    if (data.runs.empty()) throw sectan::input_error(data.source + ": no runs");

    // The candidate effects.
    std::vector<effect_ptr> pool;
    if (opt.effects.empty()) pool = registry.defaults(data);
    else
        for (const auto& id : opt.effects) pool.push_back(registry.resolve(id));
    std::vector<effect_ptr> usable;
    for (const auto& e : pool) {
        if (auto why = e->skip_reason(data)) d.skipped.push_back({e->id(), *why});
        else usable.push_back(e);
    }

    // 1. Nominal fit, noise, envelope, spans, resistance view.
    std::vector<double> u0_first;
    for (const auto& r : data.runs) u0_first.push_back(r.speed.front());
    noise_estimate rough;
    rough.sigma = rough.sigma_white = 1;
    d.nominal = evaluate_candidate(m, data, {}, u0_first, rough);
    if (!d.nominal.usable)
        throw sectan::solver_error(data.source + ": the nominal model cannot be fitted to the data "
                                                 "(non-finite simulation from every initial speed tried)");
    std::vector<std::vector<double>> ts, res;
    std::vector<std::vector<char>> skip;
    for (std::size_t k = 0; k < data.runs.size(); ++k) {
        const auto y = simulate_run(m, {}, {}, data.runs[k], d.nominal.u0[k]);
        std::vector<double> r(y.size());
        for (std::size_t i = 0; i < y.size(); ++i) r[i] = data.runs[k].speed[i] - y[i];
        ts.push_back(data.runs[k].t);
        res.push_back(std::move(r));
        skip.push_back(near_thrust_changes(data.runs[k].thrust, 30));
    }
    d.noise = estimate_noise(ts, res, skip);
    if (!(d.noise.sigma > 0)) d.noise = estimate_noise(ts, res); // every window near a change
    if (!(d.noise.sigma > 0)) d.noise.sigma = d.noise.sigma_white = 1e-12;
    d.nominal = evaluate_candidate(m, data, {}, u0_first, d.noise); // BIC with the noise model
    d.noise_filter = d.noise;
    d.nominal_rms = d.nominal.heldout_rms;
    d.nominal_gap = gap_of(d.nominal_rms, d.noise.sigma);
    d.width_tol = d.noise.sigma / 100;
    for (std::size_t k = 0; k < data.runs.size(); ++k) {
        d.envelopes.push_back(nominal_envelope(m, data.runs[k], d.nominal.u0[k], d.width_tol));
        auto sp = find_spans(data.runs[k], k, d.envelopes[k].lower, d.envelopes[k].upper, d.noise, opt.spans);
        d.spans.insert(d.spans.end(), sp.begin(), sp.end());
    }
    d.resistance = resistance_residual(m, data);

    // 2. Singles (then pairs), in parallel.
    std::mutex progress_mutex;
    std::size_t done = 0, total = usable.size();
    auto tick = [&] {
        if (!opt.progress) return;
        std::lock_guard lock(progress_mutex);
        opt.progress(++done, total);
    };
    auto run_all = [&](const std::vector<candidate_spec>& specs, const std::vector<std::vector<double>>& warm) {
        std::vector<candidate_result> out(specs.size());
        parallel_for(specs.size(), opt.jobs, [&](std::size_t i) {
            std::vector<std::vector<double>> starts;
            if (!warm.empty()) starts.push_back(warm[i]);
            out[i] = evaluate_candidate(m, data, specs[i], d.nominal.u0, d.noise, starts);
            out[i].residual_spans = detail::count_residual_spans(m, data, out[i], d.noise, opt.spans);
            tick();
        });
        return out;
    };
    std::vector<candidate_spec> singles;
    for (const auto& e : usable) singles.push_back({{e}});
    auto results = run_all(singles, {});
    auto finish = [&](candidate_result& c) {
        c.heldout_gap = gap_of(c.heldout_rms, d.noise.sigma);
        c.shrink = d.nominal_gap > 0 ? 1 - c.heldout_gap / d.nominal_gap : 0.0;
    };
    // Second noise stage: a candidate whose residual shows no significant span is noise-level,
    // so its residual variance RSS/(n - p) estimates sigma^2 without the high-pass filter's
    // model of the noise spectrum (the AR(1) share is kept).
    auto refine_noise = [&](const candidate_result& c) {
        if (!c.usable || c.residual_spans > 0) return;
        const double dof = double(c.n) - double(c.spec.size() + data.runs.size());
        const double s = std::sqrt(c.rss / std::max(dof, 1.0));
        const double f = d.noise.sigma > 0 ? s / d.noise.sigma : 1.0;
        d.noise.sigma = s;
        d.noise.sigma_white *= f;
        d.noise.sigma_ar *= f;
        d.noise_refined = true;
        d.noise_from = c.spec.ids();
        d.nominal_gap = gap_of(d.nominal_rms, d.noise.sigma);
    };
    for (auto& c : results) finish(c);
    std::sort(results.begin(), results.end(), detail::better);
    if (d.spans.empty()) {
        d.nominal.residual_spans = 0;
        refine_noise(d.nominal);
    } else if (!results.empty())
        refine_noise(results.front());
    for (auto& c : results) finish(c);

    if (opt.pairs && !results.empty() && !d.spans.empty() &&
        (results.front().shrink < opt.pair_trigger_shrink || results.front().residual_spans > 0)) {
        // Forward selection: each anchor (best singles) with every other usable effect, started
        // from the two singles' fits. An effect that explains little alone (a lag hidden under a
        // resistance change) still gets its chance next to the anchor.
        std::vector<candidate_spec> pairs;
        std::vector<std::vector<double>> warm;
        std::set<std::pair<std::string, std::string>> seen;
        const std::size_t anchors = std::min(opt.pair_anchors, results.size());
        for (std::size_t a = 0; a < anchors; ++a) {
            if (!results[a].usable) continue;
            for (std::size_t b = 0; b < results.size(); ++b) {
                if (b == a || !results[b].usable) continue;
                const std::size_t lo = std::min(a, b), hi = std::max(a, b);
                // Keep the registry's order inside a pair (stable ids such as "x+y").
                const auto& ea = results[lo].spec.effects[0];
                const auto& eb = results[hi].spec.effects[0];
                std::size_t ia = 0, ib = 0;
                for (std::size_t q = 0; q < usable.size(); ++q) {
                    if (usable[q] == ea) ia = q;
                    if (usable[q] == eb) ib = q;
                }
                const auto& first = ia < ib ? results[lo] : results[hi];
                const auto& second = ia < ib ? results[hi] : results[lo];
                if (!seen.insert({first.spec.ids()[0], second.spec.ids()[0]}).second) continue;
                pairs.push_back({{first.spec.effects[0], second.spec.effects[0]}});
                auto w = first.params;
                w.insert(w.end(), second.params.begin(), second.params.end());
                warm.push_back(std::move(w));
            }
        }
        total += pairs.size();
        auto pr = run_all(pairs, warm);
        const candidate_result best_single = results.front();
        bool accepted = false;
        for (auto& c : pr) {
            finish(c);
            std::string why;
            if (!c.usable) why = "fit failed";
            else if (!(c.heldout_gap <= opt.pair_gap_ratio * best_single.heldout_gap))
                why = "held-out gap not halved relative to the best single effect";
            else if (!(c.bic < best_single.bic - opt.pair_delta_bic))
                why = "BIC not lower than the best single effect's by the required margin";
            else
                for (std::size_t q = 0; q < c.params.size(); ++q)
                    if (!(std::abs(c.params[q]) > 2 * c.stderr_params[q])) {
                        why = "parameter " + c.spec.keys()[q] + " not significant (< 2 stderr)";
                        break;
                    }
            if (why.empty()) {
                results.push_back(std::move(c));
                accepted = true;
            } else
                d.rejected_pairs.push_back({std::move(c), why});
        }
        std::sort(results.begin(), results.end(), detail::better);
        if (accepted && !d.noise_refined) refine_noise(results.front());
        for (auto& c : results) finish(c);
        for (auto& r : d.rejected_pairs) finish(r.result);
    }
    double best_bic = d.nominal.bic;
    for (const auto& c : results)
        if (c.usable) best_bic = std::min(best_bic, c.bic);
    for (auto& c : results) c.delta_bic = c.bic - best_bic;
    d.nominal.delta_bic = d.nominal.bic - best_bic;
    d.candidates = std::move(results);

    // 4. Verdict.
    decide_verdict(d, opt);
    return d;
}

} // namespace sectan::diagnosis
