// sectan::diagnosis: the human summary (stdout of sectan-diagnose).
#pragma once

#include <sectan/diagnosis/pipeline/run.hpp>
#include <sectan/diagnosis/report/bootstrap.hpp>
#include <sectan/diagnosis/report/discrepancy.hpp>
#include <sectan/diagnosis/report/structure.hpp>

#include <cstdio>
#include <ostream>
#include <string>

namespace sectan::diagnosis {

/// The human summary of the leave-one-run-out stage: verdict, spans, resistance band, ranking table.
inline void print_summary(const diagnosis& d, std::ostream& out) {
    char buf[256];
    const auto& v = d.verdict;
    out << "verdict: " << to_string(v.status);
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
    for (const auto& w : d.scale.warnings) out << "warning: " << w << '\n';
    std::snprintf(buf, sizeof buf, "noise sigma %.4g m/s (white %.3g, AR(1) %.3g with phi %.2f); nominal held-out rms %.4g, gap %.4g m/s\n",
                  d.noise.sigma, d.noise.sigma_white, d.noise.sigma_ar, d.noise.phi, d.nominal_rms, d.nominal_gap);
    out << buf;
    std::snprintf(buf, sizeof buf, "initial speeds held within %.3g sigma (+-%.3g m/s) of each run's measured start\n",
                  d.band.n_sigma, d.band.n_sigma * d.band.sigma);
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
            if (auto f = c.flags.find(keys[q]); f != c.flags.end()) out << " [" << f->second << "]";
        }
        if (!c.usable) out << " unusable: " << c.unusable_reason;
        out << '\n';
    }
    for (const auto& s : d.skipped) out << "  skipped " << s.id << ": " << s.reason << '\n';
    if (!d.rejected_pairs.empty()) out << "  " << d.rejected_pairs.size() << " pairs tried and not reported (see report)\n";
    print_structure(d.structure, out);
}

/// The summary of a run_diagnosis() result: the above, then where the held-out metrics come from
/// when a holdout file was used.
inline void print_summary(const diagnosis_result& r, std::ostream& out) {
    print_summary(r.findings, out);
    const auto& sc = r.screened;
    if (!sc.samples.empty()) {
        out << "screening: " << sc.samples.size() << (sc.kept ? " finding(s) kept (--keep-outliers)" : " finding(s)") << ", "
            << sc.excluded() << " sample(s) excluded:\n";
        char buf[256];
        for (std::size_t i = 0; i < sc.samples.size() && i < 10; ++i) {
            const auto& e = sc.samples[i];
            std::snprintf(buf, sizeof buf, "  %-8s run %-6s t %10.3f %-7s %12.6g  ", sc.action(e), e.run.c_str(), e.t,
                          e.column.c_str(), e.value);
            out << buf << e.reason << '\n';
        }
        if (sc.samples.size() > 10) out << "  ... " << sc.samples.size() - 10 << " more in the report\n";
    }
    if (r.holdout) out << "held-out metrics from " << r.holdout->runs.size() << " run(s) of " << r.holdout->source << '\n';
    if (r.bootstrap) print_bootstrap(*r.bootstrap, out);
    print_discrepancy_summary(r, out);
}

} // namespace sectan::diagnosis
