// sectan::diagnosis: the leave-one-run-out diagnosis (where, which, how far, verdict), the
// first stage of run_diagnosis() (pipeline/run.hpp), which adds hold-out and ambiguity.
//
//   auto d = sectan::diagnosis::diagnose(model, data, sectan::diagnosis::catalogue(), {});
//
// 1. The nominal model is fitted (initial speeds only), the noise is estimated from its residual,
//    the nominal envelope (sectan bracket) is compared with the data: spans, resistance view.
// 2. Every applicable effect is fitted and scored by leave-one-run-out error and BIC; pairs of
//    the best few are tried when no single effect leaves a noise-level residual, and kept only
//    when clearly better.
// 3./4. Held-out gap shrink and the verdict (pipeline/verdict.hpp).
#pragma once

#include <sectan/diagnosis/fit/evaluate.hpp>
#include <sectan/diagnosis/fit/holdout.hpp>
#include <sectan/diagnosis/fit/residual.hpp>
#include <sectan/diagnosis/fit/scale.hpp>
#include <sectan/diagnosis/fit/start.hpp>
#include <sectan/diagnosis/fit/spans.hpp>
#include <sectan/diagnosis/model/envelope.hpp>
#include <sectan/diagnosis/pipeline/options.hpp>
#include <sectan/diagnosis/pipeline/parallel.hpp>
#include <sectan/diagnosis/pipeline/select.hpp>
#include <sectan/diagnosis/pipeline/verdict.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace sectan::diagnosis {

struct rejected_pair {
    candidate_result result;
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
    start_band band;   ///< each run's start band (from the first-stage noise)
    scale_check scale; ///< is the data on the model's scale (fit/scale.hpp)
    structure_path structure; ///< the structure search's path and chosen model (pipeline/select.hpp)
};

/// The verdict on d's spans and ranked candidates.
[[nodiscard]] inline diagnosis_verdict decide_verdict(const diagnosis& d, const diagnose_options& opt = {},
                                                      std::string_view residual_where = "") {
    std::size_t preferred = d.candidates.size(); // the structure search's chosen model
    if (const auto* s = d.structure.chosen_step())
        for (std::size_t j = 0; j < d.candidates.size(); ++j)
            if (d.candidates[j].spec.ids() == s->model.spec.ids()) preferred = j;
    return decide_verdict(d.spans, d.candidates, d.noise, opt, residual_where, preferred);
}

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

/// The effects to try (opt.effects, else the registry's defaults); inapplicable ones go to `skipped`.
inline std::vector<effect_ptr> candidate_effects(const effect_registry& registry, const trial_data& data,
                                                 const diagnose_options& opt, std::vector<skipped_effect>& skipped) {
    std::vector<effect_ptr> pool;
    if (opt.effects.empty()) pool = registry.defaults(data);
    else
        for (const auto& id : opt.effects) pool.push_back(registry.resolve(id));
    std::vector<effect_ptr> usable;
    for (const auto& e : pool) {
        if (auto why = e->skip_reason(data)) skipped.push_back({e->id(), *why});
        else usable.push_back(e);
    }
    return usable;
}

/// Step 1: nominal fit, noise, envelope, spans, resistance view.
inline void nominal_step(diagnosis& d, const nominal_model& m, const trial_data& data, const diagnose_options& opt) {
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
    // No noise estimate (runs shorter than the filter): the band takes the free fit's RMS instead.
    double band_sigma = d.noise.sigma > 0 ? d.noise.sigma : d.nominal.heldout_rms;
    if (!(d.noise.sigma > 0)) d.noise.sigma = d.noise.sigma_white = 1e-12;
    // The nominal model starts where the ship was: its start held to the measured one.
    d.band = make_start_band(data, band_sigma, opt.start_sigmas);
    const auto u0_free = d.nominal.u0;
    d.nominal = evaluate_candidate(m, data, {}, u0_free, d.noise, {}, &d.band); // BIC with the noise model
    if (!d.nominal.usable)
        throw sectan::solver_error(data.source + ": the nominal model cannot be fitted to the data from the measured "
                                                 "initial speeds (non-finite simulation)");
    d.noise_filter = d.noise;
    d.nominal_rms = d.nominal.heldout_rms;
    d.nominal_gap = gap_of(d.nominal_rms, d.noise.sigma);
    d.width_tol = d.noise.sigma / 100;
    for (std::size_t k = 0; k < data.runs.size(); ++k) {
        if (!(d.nominal.u0[k] >= 0)) // else the envelope's solver fails with a message naming no run
            throw sectan::input_error(sectan::message(
                data.source, ": run '", data.runs[k].label, "': the nominal model reaches this run's speeds only from "
                "an initial speed of ", detail::fmt_g(d.nominal.u0[k]), " m/s at its first sample: the model (mass ",
                m.mass, ", d ", m.d, ", l ", m.l, ") does not match the data's scale; check the model file and the units of speed and thrust"));
        d.envelopes.push_back(nominal_envelope(m, data.runs[k], d.nominal.u0[k], d.width_tol));
        auto sp = find_spans(data.runs[k], k, d.envelopes[k].lower, d.envelopes[k].upper, d.noise, opt.spans);
        d.spans.insert(d.spans.end(), sp.begin(), sp.end());
    }
    d.resistance = resistance_residual(m, data);
}

/// Most pairs pair_specs() can form from n singles: each of the a = min(anchors, n) anchors
/// with the n - 1 others, the a(a-1)/2 anchor-anchor pairs counted once.
[[nodiscard]] inline std::size_t max_pairs(std::size_t n, std::size_t anchors) {
    const std::size_t a = std::min(anchors, n);
    return n ? a * (n - 1) - a * (a - 1) / 2 : 0;
}

/// Fits and scores candidate specs in parallel against d's current noise, reporting progress.
/// The total is fixed at the start (singles and every pair that may be tried), so the progress
/// never runs backwards; fits not needed after all are counted done by skip() and finish().
class candidate_runner {
public:
    candidate_runner(const nominal_model& m, const trial_data& data, const diagnose_options& opt, std::size_t total)
        : m_(m), data_(data), opt_(opt), total_(total) {}
    void skip(std::size_t n) {
        if (!opt_.progress || n == 0) return;
        std::lock_guard lock(mutex_);
        done_ = std::min(total_, done_ + n);
        opt_.progress(done_, total_);
    }
    void finish() { skip(total_ - done_); }

    /// `warm` (empty, or one per spec) replaces the effects' own starting points.
    std::vector<candidate_result> run(const diagnosis& d, const std::vector<candidate_spec>& specs,
                                      const std::vector<std::vector<double>>& warm) {
        std::vector<candidate_result> out(specs.size());
        parallel_for(specs.size(), opt_.jobs, [&](std::size_t i) {
            std::vector<std::vector<double>> starts;
            if (!warm.empty()) starts.push_back(warm[i]);
            out[i] = evaluate_candidate(m_, data_, specs[i], d.nominal.u0, d.noise, starts, &d.band);
            out[i].residual_spans = count_residual_spans(m_, data_, out[i], d.noise, opt_.spans);
            tick();
        });
        return out;
    }

private:
    void tick() {
        if (!opt_.progress) return;
        std::lock_guard lock(mutex_);
        opt_.progress(++done_, total_);
    }
    const nominal_model& m_;
    const trial_data& data_;
    const diagnose_options& opt_;
    std::mutex mutex_;
    std::size_t done_ = 0, total_;
};

/// Held-out gap and shrink of `c` against d's current noise and nominal gap.
inline void score_gap(candidate_result& c, const diagnosis& d) {
    c.heldout_gap = gap_of(c.heldout_rms, d.noise.sigma);
    c.shrink = d.nominal_gap > 0 ? 1 - c.heldout_gap / d.nominal_gap : 0.0;
}

/// Second noise stage: a candidate whose residual shows no significant span is noise-level, so
/// its residual variance RSS/(n - p) estimates sigma^2 without the high-pass filter's model of
/// the noise spectrum (the AR(1) share is kept).
inline void refine_noise(diagnosis& d, const candidate_result& c) {
    if (!c.usable || c.residual_spans > 0) return;
    const double dof = double(c.n) - double(c.spec.size() + d.runs);
    const double s = std::sqrt(c.rss / std::max(dof, 1.0));
    const double f = d.noise.sigma > 0 ? s / d.noise.sigma : 1.0;
    d.noise.sigma = s;
    d.noise.sigma_white *= f;
    d.noise.sigma_ar *= f;
    d.noise_refined = true;
    d.noise_from = c.spec.ids();
    d.nominal_gap = gap_of(d.nominal_rms, d.noise.sigma);
}

/// Forward selection: each anchor (best singles) with every other usable effect, started from
/// the two singles' fits. An effect that explains little alone (a lag hidden under a resistance
/// change) still gets its chance next to the anchor. Inside a pair the registry's order is kept
/// (stable ids such as "x+y").
inline std::pair<std::vector<candidate_spec>, std::vector<std::vector<double>>>
pair_specs(const std::vector<candidate_result>& singles, const std::vector<effect_ptr>& usable,
           std::size_t anchors_wanted) {
    std::vector<candidate_spec> pairs;
    std::vector<std::vector<double>> warm;
    std::set<std::pair<std::string, std::string>> seen;
    const std::size_t anchors = std::min(anchors_wanted, singles.size());
    for (std::size_t a = 0; a < anchors; ++a) {
        if (!singles[a].usable) continue;
        for (std::size_t b = 0; b < singles.size(); ++b) {
            if (b == a || !singles[b].usable) continue;
            const std::size_t lo = std::min(a, b), hi = std::max(a, b);
            const auto& ea = singles[lo].spec.effects[0];
            const auto& eb = singles[hi].spec.effects[0];
            std::size_t ia = 0, ib = 0;
            for (std::size_t q = 0; q < usable.size(); ++q) {
                if (usable[q] == ea) ia = q;
                if (usable[q] == eb) ib = q;
            }
            const auto& first = ia < ib ? singles[lo] : singles[hi];
            const auto& second = ia < ib ? singles[hi] : singles[lo];
            if (!seen.insert({first.spec.ids()[0], second.spec.ids()[0]}).second) continue;
            pairs.push_back({{first.spec.effects[0], second.spec.effects[0]}});
            auto w = first.params;
            w.insert(w.end(), second.params.begin(), second.params.end());
            warm.push_back(std::move(w));
        }
    }
    return {std::move(pairs), std::move(warm)};
}

/// Why the pair `c` is not clearly better than `best_single` (empty: it is, and is reported).
inline std::string pair_rejection(const candidate_result& c, const candidate_result& best_single,
                                  const diagnose_options& opt) {
    if (!c.usable) return "fit failed";
    if (!(c.heldout_gap <= opt.pair_gap_ratio * best_single.heldout_gap))
        return "held-out gap not " + gap_cut_words(opt.pair_gap_ratio) + " relative to the best single effect";
    if (!(c.bic < best_single.bic - opt.pair_delta_bic))
        return "BIC not lower than the best single effect's by the required margin";
    for (std::size_t q = 0; q < c.params.size(); ++q)
        if (!(std::abs(c.params[q]) > opt.pair_param_z * c.stderr_params[q]))
            return sectan::message("parameter ", c.spec.keys()[q], " not significant (< ", opt.pair_param_z,
                                           " stderr)");
    return {};
}

/// The structure search (pipeline/select.hpp) on the singles and pairs in `results` and
/// d.rejected_pairs, scored as the final ranking is (on `holdout` when given); its admissible
/// steps not yet ranked join `results` with their leave-one-run-out scores.
inline void structure_search(diagnosis& d, const nominal_model& m, const trial_data& data,
                             const std::vector<effect_ptr>& usable, const diagnose_options& opt,
                             candidate_runner& runner, const trial_data* holdout,
                             std::vector<candidate_result>& results) {
    std::optional<holdout_summary> hs;
    if (holdout) hs = holdout_nominal(m, *holdout, d.noise, opt.start_sigmas);
    auto scored = [&](candidate_result c) {
        score_gap(c, d);
        if (hs) (void)score_on_holdout(c, m, *holdout, *hs);
        return c;
    };
    std::vector<candidate_result> known, loro; // loro: the new fits as the leave-one-run-out ranking has them
    for (const auto& c : results) known.push_back(scored(c));
    for (const auto& r : d.rejected_pairs) known.push_back(scored(r.result));
    std::vector<double> weights;
    for (const auto& r : (holdout ? *holdout : data).runs) weights.push_back(double(r.t.size()));
    const bool pairs = opt.pairs && opt.max_terms >= 2;
    d.structure = search_structure(
        known, usable, opt, weights,
        [&](const candidate_result& c, const candidate_result& single) { return pair_rejection(c, single, opt); },
        [&](const candidate_result& c) {
            return pairs && !d.spans.empty() && (c.shrink < opt.pair_trigger_shrink || c.residual_spans > 0);
        },
        [&](const std::vector<candidate_spec>& specs, const std::vector<std::vector<double>>& warm) {
            auto out = runner.run(d, specs, warm);
            for (auto& c : out) {
                score_gap(c, d);
                loro.push_back(c);
                c = scored(std::move(c));
            }
            return out;
        });
    runner.skip(d.structure.max_fits - std::min(d.structure.max_fits, d.structure.fits));
    // Every admissible step is in the ranking (the verdict may rest on it): a new fit, or a pair
    // the pair rule rejected on leave-one-run-out that passes it on the holdout file.
    for (const auto& s : d.structure.steps) {
        const auto ids = s.model.spec.ids();
        auto same = [&](const candidate_result& c) { return c.spec.ids() == ids; };
        if (!s.admissible || std::any_of(results.begin(), results.end(), same)) continue;
        if (const auto it = std::find_if(loro.begin(), loro.end(), same); it != loro.end()) results.push_back(*it);
        else if (const auto r = std::find_if(d.rejected_pairs.begin(), d.rejected_pairs.end(),
                                             [&](const rejected_pair& x) { return same(x.result); });
                 r != d.rejected_pairs.end()) {
            results.push_back(r->result);
            d.rejected_pairs.erase(r);
        }
    }
    std::sort(results.begin(), results.end(), better);
}

/// Steps 1-3: nominal step, singles, then pairs and the structure search (pipeline/select.hpp,
/// scored on `holdout` when given), ranked best first; no verdict yet.
[[nodiscard]] inline diagnosis rank_candidates(const nominal_model& m, const trial_data& data,
                                               const effect_registry& registry, const diagnose_options& opt,
                                               const trial_data* holdout = nullptr) {
    diagnosis d;
    d.model = m;
    d.source = data.source;
    d.runs = data.runs.size();
    d.samples = data.samples();
    if (data.runs.empty()) throw sectan::input_error(data.source + ": no runs");
    const auto usable = candidate_effects(registry, data, opt, d.skipped);
    d.scale = check_scale(m, data, opt.scale_factor);
    nominal_step(d, m, data, opt);

    const bool pairs = opt.pairs && opt.max_terms >= 2;
    candidate_runner runner(m, data, opt, usable.size() + (pairs ? max_pairs(usable.size(), opt.pair_anchors) +
                                                                       max_structure_fits(usable.size(), opt.max_terms)
                                                                 : 0));
    std::vector<candidate_spec> singles;
    for (const auto& e : usable) singles.push_back({{e}});
    auto results = runner.run(d, singles, {});
    for (auto& c : results) score_gap(c, d);
    std::sort(results.begin(), results.end(), better);
    if (d.spans.empty()) {
        d.nominal.residual_spans = 0;
        refine_noise(d, d.nominal);
    } else if (!results.empty())
        refine_noise(d, results.front());
    for (auto& c : results) score_gap(c, d);

    if (pairs && !results.empty() && !d.spans.empty() &&
        (results.front().shrink < opt.pair_trigger_shrink || results.front().residual_spans > 0)) {
        const auto [pairs, warm] = pair_specs(results, usable, opt.pair_anchors);
        runner.skip(max_pairs(usable.size(), opt.pair_anchors) - pairs.size());
        auto pr = runner.run(d, pairs, warm);
        const candidate_result best_single = results.front();
        bool accepted = false;
        for (auto& c : pr) {
            score_gap(c, d);
            auto why = pair_rejection(c, best_single, opt);
            if (why.empty()) {
                results.push_back(std::move(c));
                accepted = true;
            } else
                d.rejected_pairs.push_back({std::move(c), std::move(why)});
        }
        std::sort(results.begin(), results.end(), better);
        if (accepted && !d.noise_refined) refine_noise(d, results.front());
        for (auto& c : results) score_gap(c, d);
        for (auto& r : d.rejected_pairs) score_gap(r.result, d);
    }
    structure_search(d, m, data, usable, opt, runner, holdout, results);
    runner.finish();
    double best_bic = d.nominal.bic;
    for (const auto& c : results)
        if (c.usable) best_bic = std::min(best_bic, c.bic);
    for (auto& c : results) c.delta_bic = c.bic - best_bic;
    d.nominal.delta_bic = d.nominal.bic - best_bic;
    d.candidates = std::move(results);
    return d;
}

} // namespace detail

/// The leave-one-run-out diagnosis of `data` against `m`, with its verdict (no hold-out file, no
/// ambiguity search: run_diagnosis() does all steps).
[[nodiscard]] inline diagnosis diagnose(const nominal_model& m, const trial_data& data, const effect_registry& registry,
                                        const diagnose_options& opt = {}) {
    auto d = detail::rank_candidates(m, data, registry, opt);
    d.verdict = decide_verdict(d, opt);
    return d;
}

} // namespace sectan::diagnosis
