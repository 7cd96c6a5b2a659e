// sectan::diagnosis: the report (pinned JSON schema "sectan.diagnosis/1") and the human summary.
#pragma once

#include <sectan/diagnosis/pipeline/diagnose.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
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
    return j;
}
} // namespace detail

[[nodiscard]] inline nlohmann::json to_json(const diagnosis& d) {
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
    j["span_threshold"] = "|moving mean of the gap outside the envelope| > 5 standard deviations of that mean (AR(1) noise)";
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
    j["verdict"] = {{"status", v.status}, {"effects", v.effects}, {"params", v.params},
                    {"shrink", number(v.shrink)}, {"ambiguous_with", v.ambiguous_with}, {"residual_spans", v.residual_spans},
                    {"reason", v.reason}};
    return j;
}

inline void write_report(const diagnosis& d, const std::string& path) {
    std::ofstream f(path);
    if (!f) throw sectan::input_error(path + ": cannot open for writing");
    f << to_json(d).dump(2) << '\n';
}

/// The human summary: verdict, spans, resistance band, ranking table.
inline void print_summary(const diagnosis& d, std::ostream& out) {
    char buf[256];
    const auto& v = d.verdict;
    out << "verdict: " << v.status;
    if (!v.effects.empty()) {
        out << " by";
        for (const auto& e : v.effects) out << ' ' << e;
        for (const auto& [k, x] : v.params) {
            std::snprintf(buf, sizeof buf, " %s=%.4g", k.c_str(), x);
            out << buf;
        }
        std::snprintf(buf, sizeof buf, " (held-out shrink %.2f)", v.shrink);
        out << buf;
    }
    out << "\n  " << v.reason << '\n';
    for (const auto& a : v.ambiguous_with) {
        out << "  ambiguous with:";
        for (const auto& e : a) out << ' ' << e;
        out << '\n';
    }
    std::snprintf(buf, sizeof buf, "noise sigma %.4g m/s (white %.3g, AR(1) %.3g with phi %.2f); nominal held-out rms %.4g, gap %.4g m/s\n",
                  d.noise.sigma, d.noise.sigma_white, d.noise.sigma_ar, d.noise.phi, d.nominal_rms, d.nominal_gap);
    out << buf;
    out << "spans (" << d.spans.size() << "):\n";
    std::size_t shown = 0;
    for (const auto& s : d.spans) {
        if (++shown > 20) {
            out << "  ... " << d.spans.size() - 20 << " more in the report\n";
            break;
        }
        std::snprintf(buf, sizeof buf, "  run %-6s t %8.1f..%-8.1f speed %5.2f..%-5.2f %-12s mean %+.3f max %+.3f m/s\n",
                      s.run.c_str(), s.t_start, s.t_end, s.speed_min, s.speed_max, s.phase.c_str(), s.mean_gap,
                      s.max_gap);
        out << buf;
    }
    if (d.resistance.departs) {
        std::snprintf(buf, sizeof buf, "resistance departs in %.2f..%.2f m/s: up to %+.4g N (%+.1f%%)\n",
                      d.resistance.band_lo, d.resistance.band_hi, d.resistance.max_force, 100 * d.resistance.max_relative);
        out << buf;
    } else
        out << "resistance: no significant departure in any speed bin\n";
    out << "candidates (best first):\n";
    std::snprintf(buf, sizeof buf, "  %-36s %10s %10s %7s %10s  params\n", "effects", "ho_rms", "ho_gap", "shrink", "dBIC");
    out << buf;
    for (const auto& c : d.candidates) {
        std::string ids;
        for (const auto& e : c.spec.ids()) ids += (ids.empty() ? "" : "+") + e;
        std::snprintf(buf, sizeof buf, "  %-36s %10.4g %10.4g %7.3f %10.1f ", ids.c_str(), c.heldout_rms, c.heldout_gap,
                      c.shrink, c.delta_bic);
        out << buf;
        const auto keys = c.spec.keys();
        for (std::size_t q = 0; q < keys.size() && q < c.params.size(); ++q) {
            std::snprintf(buf, sizeof buf, " %s=%.4g+-%.2g", keys[q].c_str(), c.params[q], c.stderr_params[q]);
            out << buf;
        }
        out << '\n';
    }
    for (const auto& s : d.skipped) out << "  skipped " << s.id << ": " << s.reason << '\n';
    if (!d.rejected_pairs.empty()) out << "  " << d.rejected_pairs.size() << " pairs tried and not reported (see report)\n";
}

} // namespace sectan::diagnosis
