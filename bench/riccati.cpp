// Riccati brackets (issue 15, item 2a): the ship run's hour of engine orders (ship.cpp) with
// R = (d/m) u^l at l = 2 (exact: one cell holds the whole run) and l = 2.2, sectan's linear and
// Riccati bracket orders at width_tol 1e-2 .. 1e-8 in one run; counters give the segments.
// References: the piecewise closed form at l = 2, CVODE BDF at rtol 1e-12 (untimed) at l = 2.2.
#include "cases.hpp"
#include "workloads.hpp"

namespace sectan_bench {
namespace {

void add_riccati(const config& c) {
    const ship_run w;
    const auto times = w.times();
    for (const double l : {2.0, 2.2}) {
        const sectan::power_law<double> r{ship_run::drag / ship_run::mass, l};
        std::vector<double> reference;
        if (l == 2.0) {
            reference = w.exact(times);
        } else {
            sectan::cvode::options o;
            o.rtol = 1e-12;
            o.atol = 1e-14;
            reference = sectan::cvode::solver().reference(r, w.forcing(), 0.0, w.y0(), times, o).values;
        }
        const auto p = make_problem(r, w.forcing(), 0.0, w.y0(), w.t_end(), times, reference);
        for (const double tol : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8})
            for (const auto order : {sectan::bracket_order::linear, sectan::bracket_order::riccati}) {
                sectan::options o;
                o.width_tol = tol;
                o.order = order;
                const std::string name = std::string("riccati/l:") + (l == 2.0 ? "2" : "2.2") + (order == sectan::bracket_order::linear ? "/linear" : "/riccati") +
                                         "/width_tol:" + sci(tol);
                finish(benchmark::RegisterBenchmark(name.c_str(), [p, o, tol](benchmark::State& st) { run_sectan(st, p, o, tol); }), c);
            }
    }
}

SECTAN_BENCH_SUITE("riccati", add_riccati);

} // namespace
} // namespace sectan_bench
