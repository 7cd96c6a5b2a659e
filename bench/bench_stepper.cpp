// sectan benchmarks, suite "stepper" (issue 5, item 6): ns per ship-step of sectan::stepper and
// sectan::fleet for 10,000 ships at 10 Hz, without and with a sub-interval crossing, next to a
// plain explicit-Euler loop over the same ships measured in the same run (the floor any
// simulator pays; Euler has O(dt) error and no bound).
//
// Ships: the KCS hull of sectan/ship/hulls.hpp (R = d u^2 through the design point, divided by
// the virtual mass), width_tol = 1e-3 m/s, constant forcing per step, partition prebuilt.
//   steady:   every ship at the balance of its own thrust: bounds stay in their cells (fast path)
//   crossing: explicit 0.25 m/s edges, every ship 1e-4 m/s below an edge, thrust alternating
//             above and below the balance each step, so every bound crosses an edge every step
//   orders:   ships at random speeds approaching the balance of random thrust levels (a mix)
//   steady_1M: steady with 2^20 ships (fleet and Euler only): the fleet's state no longer fits in
//             the caches, the regime of the per-cell layout (fleet_layout::automatic picks it)
// Variants fleet_per_ship / fleet_per_cell force a layout of the fleet's step factors (fleet picks
// one by the number of ships, see fleet::per_ship_limit).
// order/{single,fleet}/{linear,riccati}/{steady,orders}/width_tol:{1e-3,1e-6}: the bracket orders
// side by side (options.order), counter `width` the widest bracket at the end.
// paired/steady, paired/steady_1M: one fleet step and one Euler sweep over the same ships in every
// iteration, each timed on its own, so machine noise hits both alike; counters fleet_ns and
// euler_ns (the fastest round of each, ns per ship-step) and x_euler (their ratio) and
// x_euler_mean (ratio of the total times).
// Counters: time_per_ship_step (CPU s, 15.2n = 15.2 ns), items_per_second (ship-steps/s),
// slow_fraction (fleet bounds that took the full logic: crossings, holds), scalar_fraction
// (fleet ships redone by the scalar pass 2: those and ships whose bounds sit in different cells).
// Results are checked after the timed loop: widths, order of the bounds, fleet == steppers.
#include "harness.hpp"

#include <sectan/sectan.hpp> // first: the core before the stepping headers
#include <sectan/fleet.hpp>
#include <sectan/ship/hulls.hpp>
#include <sectan/stepper.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

using stepper_t = sectan::stepper<double, sectan::power_law<double>>;
using fleet_t = sectan::fleet<double, sectan::power_law<double>>;
constexpr double dt = 0.1;

struct ships {
    enum class kind { steady, crossing, orders };
    kind what;
    int n;
    sectan::power_law<double> r;
    double full; // thrust / mass at full ahead
    sectan::options o;
    Eigen::ArrayXd u0, f_a, f_b; // forcing alternates f_a, f_b (equal for steady)

    ships(kind k, int count) : what(k), n(count), r{0, 2} {
        const auto hull = sectan::ship::kcs();
        const auto model = hull.power_law_model();
        r = model.resistance_per_mass();
        full = model.force_per_thrust() * hull.design_thrust();
        u0.resize(n);
        f_a.resize(n);
        f_b.resize(n);
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        if (k == kind::crossing) {
            for (double e = 0.0; e <= 20.0; e += 0.25) o.edges.push_back(e);
        } else {
            o.width_tol = 1e-3;
            o.anchor = hull.design_speed;
        }
        for (int i = 0; i < n; ++i) {
            if (k == kind::crossing) {
                const double edge = 0.25 * (8 + i % 40); // 2 .. 11.75 m/s
                u0(i) = edge - 1e-4;
                const double balance = r.value(edge);
                f_a(i) = balance + 0.02; // up across the edge: +2e-3 m/s per step
                f_b(i) = balance - 0.02; // and back down
            } else {
                const double level = 0.2 + 0.8 * unit(rng);
                f_a(i) = f_b(i) = full * level;
                u0(i) = k == kind::steady ? std::sqrt(f_a(i) / r.d) : 12.0 * unit(rng);
            }
        }
    }
    [[nodiscard]] double force(int step, int i) const { return (step & 1) ? f_b(i) : f_a(i); }
    [[nodiscard]] const Eigen::ArrayXd& force(int step) const { return (step & 1) ? f_b : f_a; }
    [[nodiscard]] std::string name() const {
        return what == kind::steady ? "steady" : (what == kind::crossing ? "crossing" : "orders");
    }
};

/// A benchmark's bracket order and width_tol (tol 0: the ships' own, 1e-3).
struct order_case {
    sectan::bracket_order order = sectan::bracket_order::linear;
    double tol = 0;
};
ships make_ships(ships::kind k, int n, order_case oc) {
    ships s(k, n);
    if (oc.tol > 0) s.o.width_tol = oc.tol;
    s.o.order = oc.order;
    return s;
}

void set_counters(benchmark::State& st, double ship_steps) {
    st.SetItemsProcessed(static_cast<int64_t>(ship_steps));
    // CPU seconds per ship-step (shown with an SI prefix: 15.2n = 15.2 ns).
    st.counters["time_per_ship_step"] = benchmark::Counter(ship_steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// One explicit-Euler step of every ship, u += dt (F - d u^2): the floor any simulator pays.
void euler_sweep(std::vector<double>& u, const double* f, double d) {
    double* v = u.data();
    const int n = static_cast<int>(u.size());
    for (int i = 0; i < n; ++i) v[i] += dt * (f[i] - d * v[i] * v[i]);
    benchmark::DoNotOptimize(u.data());
    benchmark::ClobberMemory();
}

void bm_stepper(benchmark::State& st, ships::kind k, order_case oc) {
    const ships s = make_ships(k, static_cast<int>(st.range(0)), oc);
    std::vector<stepper_t> v;
    v.reserve(static_cast<std::size_t>(s.n));
    if (oc.tol > 0) { // the order cases: one prebuilt partition shared by all (1e-6: thousands of cells)
        stepper_t proto(s.r, s.u0(0), s.o);
        proto.prebuild(0.0, 20.0);
        for (int i = 0; i < s.n; ++i) v.emplace_back(proto, s.u0(i), 0.0);
    } else {
        for (int i = 0; i < s.n; ++i) {
            v.emplace_back(s.r, s.u0(i), s.o);
            v.back().prebuild(0.0, 20.0);
        }
    }
    int step = 0;
    for (auto _ : st) {
        for (int i = 0; i < s.n; ++i) v[static_cast<std::size_t>(i)].step(dt, s.force(step, i));
        ++step;
    }
    double widest = 0;
    for (const auto& x : v) {
        if (!(x.lower() <= x.upper()) || (s.o.width_tol && x.width() > *s.o.width_tol)) {
            sectan_bench::fail(st, "stepper: a bracket is inverted or wider than width_tol");
            return;
        }
        widest = std::max(widest, x.width());
    }
    set_counters(st, static_cast<double>(step) * s.n);
    st.counters["width"] = widest; // the widest bracket at the end
}

void bm_fleet(benchmark::State& st, ships::kind k, sectan::fleet_layout layout, order_case oc) {
    const ships s = make_ships(k, static_cast<int>(st.range(0)), oc);
    fleet_t fl(s.r, s.u0, s.o, 0.0, layout);
    fl.prebuild(0.0, 20.0);
    int step = 0;
    double slow = 0, scalar = 0;
    for (auto _ : st) {
        fl.step(dt, s.force(step));
        slow += static_cast<double>(fl.slow_last_step());
        scalar += static_cast<double>(fl.scalar_last_step());
        ++step;
    }
    // The same steps with single steppers, for a sample of ships: bit for bit equal.
    for (int i = 0; i < s.n; i += std::max(1, s.n / 50)) {
        stepper_t one(s.r, s.u0(i), s.o);
        for (int j = 0; j < step; ++j) one.step(dt, s.force(j, i));
        if (one.lower() != fl.lower()(i) || one.upper() != fl.upper()(i)) {
            sectan_bench::fail(st, "fleet differs from a single stepper for ship " + std::to_string(i));
            return;
        }
    }
    set_counters(st, static_cast<double>(step) * s.n);
    st.counters["width"] = (fl.upper() - fl.lower()).maxCoeff();
    st.counters["slow_fraction"] = slow / (2.0 * step * s.n);
    st.counters["scalar_fraction"] = scalar / (static_cast<double>(step) * s.n);
}

void bm_euler(benchmark::State& st, ships::kind k) {
    const ships s(k, static_cast<int>(st.range(0)));
    std::vector<double> u(s.u0.data(), s.u0.data() + s.n);
    const double d = s.r.d;
    int step = 0;
    for (auto _ : st) {
        euler_sweep(u, s.force(step).data(), d);
        ++step;
    }
    for (double x : u)
        if (!std::isfinite(x)) {
            sectan_bench::fail(st, "euler: a speed is not finite");
            return;
        }
    set_counters(st, static_cast<double>(step) * s.n);
}

void bm_paired(benchmark::State& st) {
    const ships s(ships::kind::steady, static_cast<int>(st.range(0)));
    fleet_t fl(s.r, s.u0, s.o);
    fl.prebuild(0.0, 20.0);
    std::vector<double> u(s.u0.data(), s.u0.data() + s.n);
    const double d = s.r.d;
    using clock = std::chrono::steady_clock;
    double fleet_min = 1e300, euler_min = 1e300, fleet_sum = 0, euler_sum = 0;
    for (auto _ : st) {
        const auto t0 = clock::now();
        fl.step(dt, s.f_a);
        const auto t1 = clock::now();
        euler_sweep(u, s.f_a.data(), d);
        const auto t2 = clock::now();
        const double a = std::chrono::duration<double>(t1 - t0).count(), b = std::chrono::duration<double>(t2 - t1).count();
        fleet_min = std::min(fleet_min, a);
        euler_min = std::min(euler_min, b);
        fleet_sum += a;
        euler_sum += b;
    }
    if (!(fl.lower() <= fl.upper()).all() || (fl.upper() - fl.lower()).maxCoeff() > *s.o.width_tol) {
        sectan_bench::fail(st, "paired: a bracket is inverted or wider than width_tol");
        return;
    }
    st.counters["fleet_ns"] = 1e9 * fleet_min / s.n;
    st.counters["euler_ns"] = 1e9 * euler_min / s.n;
    st.counters["x_euler"] = fleet_min / euler_min;
    st.counters["x_euler_mean"] = fleet_sum / euler_sum;
}

void add(const sectan_bench::config& c) {
    using sectan::fleet_layout;
    for (auto k : {ships::kind::steady, ships::kind::crossing, ships::kind::orders}) {
        const std::string name = ships(k, 1).name();
        sectan_bench::finish(benchmark::RegisterBenchmark(("stepper/single/" + name).c_str(), bm_stepper, k, order_case{}), c)->Arg(10000);
        sectan_bench::finish(benchmark::RegisterBenchmark(("stepper/fleet/" + name).c_str(), bm_fleet, k, fleet_layout::automatic, order_case{}), c)
            ->Arg(10000);
        if (k == ships::kind::steady)
            sectan_bench::finish(
                benchmark::RegisterBenchmark(("stepper/fleet_per_cell/" + name).c_str(), bm_fleet, k, fleet_layout::per_cell, order_case{}), c)
                ->Arg(10000);
        sectan_bench::finish(benchmark::RegisterBenchmark(("stepper/euler/" + name).c_str(), bm_euler, k), c)->Arg(10000);
    }
    // A fleet too large for the caches: 2^20 ships, the fleet's default (per-cell) layout and the
    // per-ship one, next to Euler over the same ships.
    const int large = 1 << 20;
    sectan_bench::finish(
        benchmark::RegisterBenchmark("stepper/fleet/steady_1M", bm_fleet, ships::kind::steady, fleet_layout::automatic, order_case{}), c)
        ->Arg(large);
    sectan_bench::finish(
        benchmark::RegisterBenchmark("stepper/fleet_per_ship/steady_1M", bm_fleet, ships::kind::steady, fleet_layout::per_ship, order_case{}), c)
        ->Arg(large);
    sectan_bench::finish(benchmark::RegisterBenchmark("stepper/euler/steady_1M", bm_euler, ships::kind::steady), c)->Arg(large);
    sectan_bench::finish(benchmark::RegisterBenchmark("stepper/paired/steady", bm_paired), c)->Arg(10000);
    sectan_bench::finish(benchmark::RegisterBenchmark("stepper/paired/steady_1M", bm_paired), c)->Arg(large);
    // The bracket orders side by side (issue 15, item 2): stepper/order/<what>/<order>/<kind>/width_tol:<tol>.
    for (auto k : {ships::kind::steady, ships::kind::orders})
        for (const double tol : {1e-3, 1e-6})
            for (const auto order : {sectan::bracket_order::linear, sectan::bracket_order::riccati}) {
                const order_case oc{order, tol};
                const std::string tail = std::string(order == sectan::bracket_order::riccati ? "riccati/" : "linear/") + ships(k, 1).name() +
                                         "/width_tol:" + sectan_bench::sci(tol);
                sectan_bench::finish(benchmark::RegisterBenchmark(("stepper/order/single/" + tail).c_str(), bm_stepper, k, oc), c)->Arg(10000);
                sectan_bench::finish(
                    benchmark::RegisterBenchmark(("stepper/order/fleet/" + tail).c_str(), bm_fleet, k, fleet_layout::automatic, oc), c)
                    ->Arg(10000);
            }
}

} // namespace

SECTAN_BENCH_SUITE("stepper", add);
