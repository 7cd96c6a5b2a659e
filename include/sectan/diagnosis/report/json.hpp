// sectan::diagnosis: the JSON report (pinned schema "sectan.diagnosis/1"), made from a
// run_diagnosis() result; to_json(diagnosis) gives the part the leave-one-run-out stage knows.
#pragma once

#include <sectan/diagnosis/pipeline/run.hpp>
#include <sectan/diagnosis/report/bootstrap.hpp>
#include <sectan/diagnosis/report/discrepancy.hpp>
#include <sectan/diagnosis/report/maneuvering.hpp>
#include <sectan/diagnosis/report/priors.hpp>
#include <sectan/diagnosis/report/output.hpp>
#include <sectan/diagnosis/report/structure.hpp>
#include <sectan/error.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace sectan::diagnosis {

namespace detail {
inline nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

inline nlohmann::json candidate_json(const candidate_result& c) {
    nlohmann::json j;
    j["effects"] = c.spec.ids();
    j["params"] = nlohmann::json::object();
    j["stderr"] = nlohmann::json::object();
    const auto keys = c.spec.keys();
    for (std::size_t q = 0; q < keys.size() && q < c.params.size(); ++q) {
        j["params"][keys[q]] = number(c.params[q]);
        j["stderr"][keys[q]] = number(c.stderr_params[q]);
    }
    j["usable"] = c.usable;
    j["heldout_rms"] = number(c.heldout_rms);
    j["heldout_gap"] = number(c.heldout_gap);
    j["shrink"] = number(c.shrink);
    j["delta_bic"] = number(c.delta_bic);
    j["heldout_run_rms"] = c.heldout_run_rms;
    j["heldout_in_sample"] = c.heldout_is_in_sample;
    j["fit_rms"] = number(c.n ? std::sqrt(c.rss / double(c.n)) : NAN);
    j["residual_spans"] = c.residual_spans;
    j["flags"] = c.flags; // parameter key -> "at_bound" / "degenerate_covariance"
    if (!c.usable) j["unusable_reason"] = c.unusable_reason;
    j["u0"] = c.u0;
    return j;
}
} // namespace detail

/// The report of the leave-one-run-out stage; `opt` are the settings it ran with (quoted).
[[nodiscard]] inline nlohmann::json to_json(const diagnosis& d, const diagnose_options& opt = {}) {
    using detail::number;
    nlohmann::json j;
    j["schema"] = "sectan.diagnosis/1";
    j["source"] = d.source;
    j["model"] = to_json(d.model);
    j["runs"] = d.runs;
    j["samples"] = d.samples;
    j["noise_sigma"] = number(d.noise.sigma);
    j["noise"] = {{"sigma", number(d.noise.sigma)}, {"sigma_white", number(d.noise.sigma_white)},
                  {"sigma_ar1", number(d.noise.sigma_ar)}, {"ar1_phi", number(d.noise.phi)},
                  {"inflation", number(d.noise.inflation())}, {"filter_sigma", number(d.noise_filter.sigma)},
                  {"refined_from_residual_of", d.noise_refined ? nlohmann::json(d.noise_from) : nlohmann::json(nullptr)}};
    j["envelope_width_tol"] = number(d.width_tol);
    j["nominal"] = {{"rms", number(d.nominal_rms)}, {"gap", number(d.nominal_gap)},
                    {"u0", d.nominal.u0}, {"heldout_run_rms", d.nominal.heldout_run_rms}};
    nlohmann::json starts = nlohmann::json::array();
    for (std::size_t k = 0; k < d.band.measured.size(); ++k)
        starts.push_back({{"run", d.band.runs[k]},
                          {"measured", number(d.band.measured[k])}, {"band_lo", number(d.band.lo[k])},
                          {"band_hi", number(d.band.hi[k])},
                          {"nominal_u0", k < d.nominal.u0.size() ? number(d.nominal.u0[k]) : nullptr}});
    j["initial_speed"] = {{"rule", sectan::message("each run's predicted first measurement (u0 plus output offsets) "
                                                   "within ", d.band.n_sigma, " noise sigmas of the straight line "
                                                   "through the run's first ", d.band.samples, " samples, at t0")},
                          {"sigma", number(d.band.sigma)}, {"n_sigma", d.band.n_sigma}, {"runs", starts}};
    const auto& sc = d.scale;
    j["scale"] = {{"factor", sc.factor}, {"max_thrust", number(sc.max_thrust)}, {"terminal_speed", number(sc.terminal_speed)},
                  {"max_speed", number(sc.max_speed)}, {"speed_ratio", number(sc.speed_ratio)},
                  {"max_accel", number(sc.max_accel)}, {"accel_capacity", number(sc.accel_capacity)},
                  {"accel_ratio", number(sc.accel_ratio)}, {"warnings", sc.warnings}};
    j["span_threshold"] = sectan::message("|moving mean of the gap outside the envelope| > ", opt.spans.z,
                                                  " standard deviations of that mean (AR(1) noise)");
    j["spans"] = nlohmann::json::array();
    for (const auto& s : d.spans)
        j["spans"].push_back({{"run", s.run}, {"t_start", s.t_start}, {"t_end", s.t_end},
                              {"speed_min", s.speed_min}, {"speed_max", s.speed_max},
                              {"thrust_min", s.thrust_min}, {"thrust_max", s.thrust_max}, {"phase", s.phase},
                              {"mean_gap", s.mean_gap}, {"max_gap", s.max_gap},
                              {"max_gap_sigma", s.max_gap / d.noise.sigma}});
    j["resistance_residual"] = nlohmann::json::array();
    for (const auto& b : d.resistance.bins)
        j["resistance_residual"].push_back({{"speed_lo", b.speed_lo}, {"speed_hi", b.speed_hi}, {"count", b.count},
                                            {"force_residual", b.force_residual}, {"stderr", b.stderr_force},
                                            {"relative", b.relative}, {"significant", b.significant}});
    j["resistance_band"] = d.resistance.departs
                               ? nlohmann::json{{"speed_lo", d.resistance.band_lo}, {"speed_hi", d.resistance.band_hi},
                                                {"max_force_residual", d.resistance.max_force},
                                                {"max_relative", d.resistance.max_relative}}
                               : nlohmann::json(nullptr);
    j["candidates"] = nlohmann::json::array();
    for (const auto& c : d.candidates) j["candidates"].push_back(detail::candidate_json(c));
    j["rejected_pairs"] = nlohmann::json::array();
    for (const auto& r : d.rejected_pairs) {
        auto c = detail::candidate_json(r.result);
        c["reason"] = r.reason;
        j["rejected_pairs"].push_back(c);
    }
    j["skipped"] = nlohmann::json::array();
    for (const auto& s : d.skipped) j["skipped"].push_back({{"id", s.id}, {"reason", s.reason}});
    const auto& v = d.verdict;
    j["verdict"] = {{"status", to_string(v.status)}, {"effects", v.effects}, {"params", v.params},
                    {"shrink", number(v.shrink)}, {"ambiguous_with", v.ambiguous_with}, {"residual_spans", v.residual_spans},
                    {"reason", v.reason}, {"candidate", v.candidate}};
    j["structure_path"] = structure_json(d.structure, opt);
    return j;
}

/// The `holdout` object of the report (null-free numbers only).
[[nodiscard]] inline nlohmann::json to_json(const holdout_summary& s) {
    using detail::number;
    return {{"source", s.source},
            {"runs", s.runs},
            {"samples", s.samples},
            {"noise_sigma", number(s.noise.sigma)},
            {"nominal", {{"rms", number(s.nominal_rms)}, {"gap", number(s.nominal_gap)}, {"heldout_run_rms", s.nominal_run_rms}}},
            {"method", "parameters fitted on the data file, frozen; each holdout run's initial speed fitted"}};
}

/// The whole report: the stage's fields, the ambiguity per candidate and its rule, the
/// held-out method and, with a holdout file, its summary.
[[nodiscard]] inline nlohmann::json to_json(const diagnosis_result& r) {
    const auto& d = r.findings;
    const auto& a = r.ambiguous;
    const auto& o = r.options.ambiguity;
    auto report = to_json(d, r.options);
    auto& cs = report["candidates"];
    for (std::size_t i = 0; i < cs.size() && i < d.candidates.size(); ++i) {
        nlohmann::json w = nlohmann::json::array();
        if (i < a.with.size())
            for (std::size_t j : a.with[i]) w.push_back(d.candidates[j].spec.ids());
        cs[i]["ambiguous_with"] = w;
        const double c = i < a.correlation_with_best.size() ? a.correlation_with_best[i] : NAN;
        cs[i]["force_correlation_with_best"] = detail::number(c);
    }
    report["ambiguity_rule"] = {{"gap_tolerance", o.gap_tolerance}, {"min_correlation", o.min_correlation},
                                {"rule", "held-out gaps within gap_tolerance (relative) and extra-force histories "
                                         "correlated >= min_correlation"}};
    report["per_run_refits"] = nlohmann::json::array();
    if (!r.refits.empty()) {
        const auto keys = d.candidates[d.verdict.candidate].spec.keys();
        for (const auto& f : r.refits) {
            nlohmann::json p = nlohmann::json::object();
            for (std::size_t q = 0; q < keys.size() && q < f.params.size(); ++q) p[keys[q]] = detail::number(f.params[q]);
            report["per_run_refits"].push_back({{"run", f.run}, {"usable", f.usable}, {"params", p},
                                                {"rms", detail::number(f.rms)}});
        }
    }
    report["excluded_samples"] = nlohmann::json::array();
    for (const auto& e : r.screened.samples)
        report["excluded_samples"].push_back({{"source", e.source}, {"run", e.run}, {"t", e.t}, {"t_file", e.t_file},
                                              {"column", e.column}, {"value", detail::number(e.value)},
                                              {"reason", e.reason}, {"action", r.screened.action(e)}});
    report["excluded_count"] = r.screened.excluded();
    report["outliers_kept"] = r.screened.kept;
    report["run_time_offsets"] = nlohmann::json::object();
    for (const auto& run : r.data.runs) report["run_time_offsets"][run.label] = run.t_offset;
    report["heldout_method"] = r.heldout_method();
    if (r.holdout) report["holdout"] = to_json(*r.holdout);
    report["bootstrap"] = r.bootstrap ? bootstrap_json(*r.bootstrap) : nlohmann::json(nullptr);
    report["discrepancy"] = discrepancy_json(r);
    if (auto m = maneuvering_json(r); !m.is_null()) report["maneuvering"] = std::move(m); // report/maneuvering.hpp
    if (auto p = priors_json(r); !p.is_null()) report["priors"] = std::move(p);           // report/priors.hpp
    return report;
}

/// Writes to_json(r) to `path` (indented) through write_file (report/output.hpp: a temporary
/// renamed into place), or throws output_error naming the path.
inline void write_report(const diagnosis_result& r, const std::string& path) {
    write_file(path, to_json(r).dump(2) + '\n');
}

} // namespace sectan::diagnosis
