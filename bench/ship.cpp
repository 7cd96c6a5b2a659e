// The ship run: m u' + d u^2 = T(t) with m = 6e7 kg, d = 2.6e4, six engine orders over 3600 s
// (piecewise constant thrust), from rest, outputs at 1 Hz; errors in m/s against the
// piecewise Riccati closed form.
#include "cases.hpp"
#include "workloads.hpp"

namespace sectan_bench {
namespace {

void add_ship(const config& c) {
    const ship_run w;
    const auto times = w.times();
    const auto p = make_problem(w.resistance(), w.forcing(), 0.0, w.y0(), w.t_end(), times, w.exact(times));
    add_accuracy_sweep(c, "ship", "sectan", p, /*with_cvode*/ true, /*atol_scale*/ 1e-2);
    add_evenly_sweep(c, "ship", p);
}

SECTAN_BENCH_SUITE("ship", add_ship);

} // namespace
} // namespace sectan_bench
