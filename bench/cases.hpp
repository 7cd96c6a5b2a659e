// sectan benchmarks: the two timed loops every workload uses, one for sectan and one for CVODE.
//
// sectan's time per solve is sectan::solve plus lower() and upper() at the outputs (what a user
// needs to get the bracket at the times CVODE reports). CVODE's is one solve with the solver
// memory kept (the first, untimed, call does CVodeInit; the timed ones CVodeReInit). The
// outcome (error, certified half-width, segments, ...) is measured after the loop and attached
// as counters; a wrong outcome fails the benchmark.
#pragma once

#include "assess.hpp"
#include "harness.hpp"

#include <sectan/cvode.hpp>
#include <sectan/sectan.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <span>
#include <string>
#include <vector>

namespace sectan_bench {

/// A problem y' + R(y) = F(t), y(t0) = y0 with outputs and reference values there.
template <class R, class F>
struct problem {
    R resistance;
    F forcing;
    double t0;
    double y0;
    double t_end;
    std::vector<double> times;
    std::vector<double> reference;
};

template <class R, class F>
[[nodiscard]] problem<R, F> make_problem(R r, F f, double t0, double y0, double t_end, std::vector<double> times,
                                         std::vector<double> reference) {
    return {std::move(r), std::move(f), t0, y0, t_end, std::move(times), std::move(reference)};
}

/// Times sectan::solve (+ the bracket at the outputs) at one width_tol.
template <class P>
void run_sectan(benchmark::State& st, const P& p, const sectan::options& o, double width_tol_label) {
    try {
        const Eigen::ArrayXd ts = as_array(p.times);
        for (auto _ : st) {
            const auto sol = sectan::solve(p.resistance, p.forcing, p.t0, p.y0, p.t_end, o);
            const Eigen::ArrayXd lo = sol.lower(ts);
            const Eigen::ArrayXd hi = sol.upper(ts);
            benchmark::DoNotOptimize(lo.data());
            benchmark::DoNotOptimize(hi.data());
        }
        const auto sol = sectan::solve(p.resistance, p.forcing, p.t0, p.y0, p.t_end, o);
        const bracket_outcome r = assess_bracket(sol, p.times, p.reference);
        st.counters["width_tol"] = width_tol_label;
        st.counters["half_width"] = r.half_width;
        st.counters["error"] = r.error;
        st.counters["segments"] = double(r.segments);
        st.counters["switches"] = double(r.switches);
        st.counters["intervals"] = double(r.intervals);
        st.counters["outputs"] = double(p.times.size());
        // Explicit edges certify no tolerance: only containment and consistency are checked then.
        const double tol = o.width_tol ? *o.width_tol : 2 * r.half_width;
        if (const std::string why = bracket_problem(r, tol); !why.empty()) fail(st, why);
    } catch (const std::exception& e) {
        fail(st, e.what());
    }
}

/// run_sectan with the bracket at the outputs from solution::evaluate_evenly (the output
/// recurrence); p.times must be uniform_outputs (dt = (t_end - t0) / n from t0 + dt). Checked
/// against the reference at the same times (each within 2 end_slack() of times[k]). Reports the
/// certified half-width, or the outputs' own where wider.
template <class P>
void run_sectan_evenly(benchmark::State& st, const P& p, const sectan::options& o, double width_tol_label) {
    try {
        const auto n = static_cast<Eigen::Index>(p.times.size());
        const double dt = (p.t_end - p.t0) / double(n), t_first = p.t0 + dt;
        Eigen::ArrayXd lo, hi;
        std::size_t segments = 0;
        double certified = 0;
        for (auto _ : st) {
            const auto sol = sectan::solve(p.resistance, p.forcing, p.t0, p.y0, p.t_end, o);
            sol.evaluate_evenly(t_first, dt, n, lo, hi);
            benchmark::DoNotOptimize(lo.data());
            benchmark::DoNotOptimize(hi.data());
            segments = sol.segments(sectan::bound::lower).size() + sol.segments(sectan::bound::upper).size(); // as assess_bracket
            certified = double(sol.max_width()) / 2;
        }
        // The certified half-width, as run_sectan reports it, or the outputs' own where the
        // recurrence's allowances made them wider.
        double worst = certified;
        for (Eigen::Index k = 0; k < n; ++k) {
            const double y = p.reference[static_cast<std::size_t>(k)];
            if (!(lo(k) <= y && y <= hi(k))) fail(st, "evaluate_evenly misses the reference at t = " + num(p.times[static_cast<std::size_t>(k)]));
            worst = std::max(worst, (hi(k) - lo(k)) / 2);
        }
        st.counters["width_tol"] = width_tol_label;
        st.counters["half_width"] = worst;
        st.counters["segments"] = double(segments);
        st.counters["outputs"] = double(n);
    } catch (const std::exception& e) {
        fail(st, e.what());
    }
}

/// A cap on CVODE's global error that only a wrong problem or wrong outputs can exceed: its error
/// is typically 1-100x rtol times the solution's scale; the floor of 1e-4 relative dates from
/// when Adams lost ~1e-5 at each break of the ship run (fixed, see docs/benchmarks.md).
[[nodiscard]] inline double cvode_error_cap(double rtol, double scale) {
    return (1.0 + scale) * std::min(0.5, std::max(1e3 * rtol, 1e-4));
}

/// Times one CVODE solve (memory reused) at one rtol, with atol = rtol * atol_scale.
template <class P>
void run_cvode(benchmark::State& st, const P& p, sectan::cvode::lmm method, double rtol, double atol_scale) {
    try {
        sectan::cvode::solver solver;
        sectan::cvode::options o;
        o.rtol = rtol;
        o.atol = rtol * atol_scale;
        o.method = method;
        o.max_steps = 1'000'000;
        auto res = solver.reference(p.resistance, p.forcing, p.t0, p.y0, p.times, o); // CVodeInit, untimed
        for (auto _ : st) {
            res = solver.reference(p.resistance, p.forcing, p.t0, p.y0, p.times, o);
            benchmark::DoNotOptimize(res.values.data());
        }
        const double err = max_error(res.values, p.reference);
        double scale = 0;
        for (const double v : p.reference) scale = std::max(scale, std::abs(v));
        st.counters["rtol"] = rtol;
        st.counters["atol"] = o.atol;
        st.counters["error"] = err;
        st.counters["steps"] = double(res.stats.steps);
        st.counters["rhs_evals"] = double(res.stats.rhs_evals);
        st.counters["pieces"] = double(res.stats.pieces);
        st.counters["outputs"] = double(p.times.size());
        if (!(err <= cvode_error_cap(rtol, scale)))
            fail(st, "CVODE error " + num(err) + " above the cap " + num(cvode_error_cap(rtol, scale)) + " at rtol " + sci(rtol));
    } catch (const std::exception& e) {
        fail(st, e.what());
    }
}

/// The tolerances of the issue: sectan width_tol 3e-1 .. 1e-8, CVODE rtol 1e-1 .. 1e-10, both in
/// steps of sqrt(10) (rounded to 1 and 3).
[[nodiscard]] inline std::vector<double> width_tols() {
    return {3e-1, 1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8};
}
[[nodiscard]] inline std::vector<double> rtols() {
    return {1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10, 1e-10};
}

/// The bracket orders the library has, by name, with how options select each; the first is the
/// default and keeps the plain variant name. A new order (issue 15: e.g. Riccati brackets) is one
/// more entry here: every accuracy sweep then also runs it as variant "<variant>_<name>", and
/// analyze.py puts it in the ratio and cost-exponent tables by that name.
struct bracket_order {
    const char* name;
    void (*select)(sectan::options&);
};
[[nodiscard]] inline std::vector<bracket_order> bracket_orders() {
    return {{"secant_tangent", [](sectan::options&) {}},
            {"riccati", [](sectan::options& o) { o.order = sectan::bracket_order::riccati; }},
            {"corrected", [](sectan::options& o) { o.order = sectan::bracket_order::corrected; }}};
}

/// Registers `run(state, p, options, width_tol)` for every bracket order over width_tols(), as
/// `group/<base>[_<order>]/width_tol:...`.
template <class P, class Run>
void add_order_sweep(const config& c, const std::string& group, const std::string& base, const P& p, Run run) {
    const auto orders = bracket_orders();
    for (std::size_t k = 0; k < orders.size(); ++k) {
        const std::string variant = k == 0 ? base : base + "_" + orders[k].name;
        for (const double tol : width_tols()) {
            sectan::options o;
            o.width_tol = tol;
            orders[k].select(o);
            finish(benchmark::RegisterBenchmark((group + "/" + variant + "/width_tol:" + sci(tol)).c_str(),
                                                [p, o, tol, run](benchmark::State& st) { run(st, p, o, tol); }),
                   c);
        }
    }
}

/// Registers the full cost-vs-accuracy sweep of one workload: sectan over width_tols() for every
/// bracket order, CVODE BDF and Adams over rtols(). `P` is copied into each benchmark (problems
/// are small).
template <class P>
void add_accuracy_sweep(const config& c, const std::string& group, const std::string& sectan_variant, const P& p,
                        bool with_cvode, double atol_scale) {
    add_order_sweep(c, group, sectan_variant, p, [](benchmark::State& st, const P& q, const sectan::options& o, double tol) { run_sectan(st, q, o, tol); });
    if (!with_cvode) return;
    for (const auto method : {sectan::cvode::lmm::bdf, sectan::cvode::lmm::adams}) {
        const std::string name = method == sectan::cvode::lmm::bdf ? "cvode_bdf" : "cvode_adams";
        for (const double rtol : rtols())
            finish(benchmark::RegisterBenchmark((group + "/" + name + "/rtol:" + sci(rtol)).c_str(),
                                                [p, method, rtol, atol_scale](benchmark::State& st) {
                                                    run_cvode(st, p, method, rtol, atol_scale);
                                                }),
                   c);
    }
}

/// The sweep's sectan variants with the outputs from evaluate_evenly instead of lower(ts) and
/// upper(ts): `sectan_evenly` (the default order) and `sectan_evenly_<order>`, over width_tols().
template <class P>
void add_evenly_sweep(const config& c, const std::string& group, const P& p) {
    add_order_sweep(c, group, "sectan_evenly", p, [](benchmark::State& st, const P& q, const sectan::options& o, double tol) { run_sectan_evenly(st, q, o, tol); });
}

} // namespace sectan_bench
