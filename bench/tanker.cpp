// The tanker hour at l = 2.2 (issue 15): u' + (d/m) u^2.2 = T(t)/m, six engine orders
// (piecewise-constant thrust), from rest, 3600 outputs; the l = 2 hour is the `ship` group.
// There is no closed form: the reference is CVODE BDF at rtol 1e-13 (restarted at every order),
// which every sectan bracket of the sweep must contain.
#include "cases.hpp"
#include "workloads.hpp"

namespace sectan_bench {
namespace {

/// run_sectan with the bracket at the outputs from evaluate_evenly; checked against the
/// reference at the same times (each within 2 end_slack() of times[k]).
template <class P>
void run_sectan_evenly(benchmark::State& st, const P& p, const sectan::options& o, double width_tol_label) {
    try {
        const auto n = static_cast<Eigen::Index>(p.times.size());
        const double dt = (p.t_end - p.t0) / double(n), t_first = p.t0 + dt;
        Eigen::ArrayXd lo, hi;
        for (auto _ : st) {
            const auto sol = sectan::solve(p.resistance, p.forcing, p.t0, p.y0, p.t_end, o);
            sol.evaluate_evenly(t_first, dt, n, lo, hi);
            benchmark::DoNotOptimize(lo.data());
            benchmark::DoNotOptimize(hi.data());
        }
        double worst = 0;
        for (Eigen::Index k = 0; k < n; ++k) {
            const double y = p.reference[static_cast<std::size_t>(k)];
            if (!(lo(k) <= y && y <= hi(k))) fail(st, "evaluate_evenly misses the reference at t = " + num(p.times[static_cast<std::size_t>(k)]));
            worst = std::max(worst, (hi(k) - lo(k)) / 2);
        }
        st.counters["width_tol"] = width_tol_label;
        st.counters["half_width"] = worst;
        st.counters["outputs"] = double(n);
    } catch (const std::exception& e) {
        fail(st, e.what());
    }
}

void add_tanker(const config& c) {
    const tanker_run w; // l = 2.2
    const auto times = w.times();
    sectan::cvode::options o;
    o.rtol = 1e-13;
    o.atol = 1e-16;
    o.max_steps = 1'000'000;
    const auto ref = sectan::cvode::solve(w.resistance(), w.forcing(), 0.0, w.y0(), times, o);
    const auto p = make_problem(w.resistance(), w.forcing(), 0.0, w.y0(), w.t_end(), times, ref);
    add_accuracy_sweep(c, "tanker22", "sectan", p, /*with_cvode*/ true, /*atol_scale*/ 1e-2);
    // The same solves with the outputs from solution::evaluate_evenly (the output recurrence):
    // times[k] = hour (k + 1) / 3600 are evenly spaced, dt = 1 s from t = 1 s.
    for (const double tol : {1e-2, 1e-3, 1e-4, 1e-6}) {
        sectan::options o;
        o.width_tol = tol;
        finish(benchmark::RegisterBenchmark(("tanker22/sectan_evenly/width_tol:" + sci(tol)).c_str(),
                                            [p, o, tol](benchmark::State& st) { run_sectan_evenly(st, p, o, tol); }),
               c);
    }
}

SECTAN_BENCH_SUITE("tanker22", add_tanker);

} // namespace
} // namespace sectan_bench
