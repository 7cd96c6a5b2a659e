// The tanker hour at l = 2.2 (issue 15): u' + (d/m) u^2.2 = T(t)/m, six engine orders
// (piecewise-constant thrust), from rest, 3600 outputs; the l = 2 hour is the `ship` group.
// There is no closed form: the reference is CVODE BDF at rtol 1e-13 (restarted at every order),
// which every sectan bracket of the sweep must contain.
#include "cases.hpp"
#include "workloads.hpp"

namespace sectan_bench {
namespace {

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
    add_evenly_sweep(c, "tanker22", p);
}

SECTAN_BENCH_SUITE("tanker22", add_tanker);

} // namespace
} // namespace sectan_bench
