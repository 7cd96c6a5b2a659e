// sectan::diagnosis: candidates the data cannot tell apart.
//
// In manoeuvres the channels are correlated (sway, yaw rate and rudder move together), so two
// different force terms can produce nearly the same force history and fit equally well. Two
// candidates are flagged `ambiguous_with` each other when BOTH
//   - their held-out gaps are near equal: |gap_a - gap_b| <= gap_tolerance * max(gap_a, gap_b), and
//   - the extra force each adds to the nominal model along its own fitted trajectory (the force
//     the nominal model would need to follow that trajectory, so effects that change mass,
//     resistance or thrust are comparable with force terms) has correlation >= min_correlation.
// The verdict (pipeline/verdict.hpp) then lists the candidates ambiguous with the best one,
// rather than claiming a unique cause.
#pragma once

#include <sectan/diagnosis/fit/evaluate.hpp>
#include <sectan/diagnosis/model/simulate.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct ambiguity_options {
    double gap_tolerance = 0.10;   ///< relative difference of held-out gaps
    double min_correlation = 0.95; ///< of the equivalent force histories
    std::size_t max_candidates = 16; ///< the best this many candidates are compared
};

struct ambiguity {
    /// Per candidate (index into the ranking): the indices ambiguous with it.
    std::vector<std::vector<std::size_t>> with;
    /// Correlation of the equivalent force of each compared candidate with the best one's.
    std::vector<double> correlation_with_best;
};

/// The extra force (N) the nominal model needs to follow the candidate's fitted trajectory on
/// every run, concatenated run after run: mass*du/dt + R(u) - thrust_factor*thrust on each
/// sample interval (thrust held), u the simulated (not measured) speed.
[[nodiscard]] inline std::vector<double> equivalent_force(const nominal_model& m, const trial_data& data,
                                                          const candidate_result& c) {
    std::vector<double> f;
    if (!c.usable) return f;
    for (std::size_t k = 0; k < data.runs.size() && k < c.u0.size(); ++k) {
        const auto& run = data.runs[k];
        // The trajectory u without output offsets: simulate with the output effects removed.
        candidate_spec dyn;
        std::vector<double> theta;
        std::size_t off = 0;
        for (const auto& e : c.spec.effects) {
            if (!e->has_output()) {
                dyn.effects.push_back(e);
                theta.insert(theta.end(), c.params.begin() + std::ptrdiff_t(off),
                             c.params.begin() + std::ptrdiff_t(off + e->size()));
            }
            off += e->size();
        }
        const auto u = simulate_run(m, dyn.effects, theta, run, c.u0[k]);
        for (std::size_t i = 0; i + 1 < run.size(); ++i) {
            const double h = run.t[i + 1] - run.t[i];
            const double um = 0.5 * (u[i] + u[i + 1]);
            const double r = m.d * (um < 0 ? -std::pow(-um, m.l) : std::pow(um, m.l));
            f.push_back(m.mass * (u[i + 1] - u[i]) / h + r - m.thrust_factor * run.thrust[i]);
        }
    }
    return f;
}

/// Pearson correlation; 0 when either series is constant.
[[nodiscard]] inline double correlation(const std::vector<double>& a, const std::vector<double>& b) {
    const std::size_t n = std::min(a.size(), b.size());
    if (n < 2) return 0;
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < n; ++i) {
        ma += a[i];
        mb += b[i];
    }
    ma /= double(n);
    mb /= double(n);
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < n; ++i) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    if (!(saa > 0 && sbb > 0)) return 0;
    return sab / std::sqrt(saa * sbb);
}

/// Finds the ambiguous pairs among the best of `ranked` (candidates fitted on `data`, best first).
[[nodiscard]] inline ambiguity find_ambiguity(const std::vector<candidate_result>& ranked, const nominal_model& m,
                                              const trial_data& data, const ambiguity_options& o = {}) {
    ambiguity a;
    a.with.resize(ranked.size());
    a.correlation_with_best.assign(ranked.size(), std::nan(""));
    const std::size_t n = std::min(o.max_candidates, ranked.size());
    std::vector<std::vector<double>> force(n);
    for (std::size_t i = 0; i < n; ++i) force[i] = equivalent_force(m, data, ranked[i]);
    for (std::size_t i = 0; i < n; ++i) {
        const auto& ci = ranked[i];
        if (!ci.usable) continue;
        if (!force.empty() && !force[0].empty()) a.correlation_with_best[i] = correlation(force[0], force[i]);
        for (std::size_t j = i + 1; j < n; ++j) {
            const auto& cj = ranked[j];
            if (!cj.usable) continue;
            const double g = std::max(ci.heldout_gap, cj.heldout_gap);
            const bool near = std::abs(ci.heldout_gap - cj.heldout_gap) <= o.gap_tolerance * g;
            if (near && correlation(force[i], force[j]) >= o.min_correlation) {
                a.with[i].push_back(j);
                a.with[j].push_back(i);
            }
        }
    }
    return a;
}

} // namespace sectan::diagnosis
