// sectan benchmarks, suite "mixed" (issue 15, item 3): 10,000 *different* hulls, each ship its own
// R = d_i u^2 (d_i from d_KCS / 4 to 4 d_KCS), constant forcing per ship that
// changes every 500 steps of 0.1 s (random engine levels, fixed seed), width_tol 1e-3 m/s.
//   stepper/single/mixed:      a std::vector of 10,000 sectan::stepper, one per hull
//   stepper/euler/mixed:       explicit Euler over the same ships (u += dt (F - d_i u^2)), same run
//   stepper/fleet_mixed/mixed: sectan::mixed_fleet (<sectan/fleet/mixed.hpp>: one normalised partition for all hulls)
//   stepper/order/{single,fleet_mixed}/mixed_{linear,riccati}/width_tol:{1e-3,1e-6}: the bracket
//                              orders side by side (options.order), counter `width` the widest bracket
//   stepper/fleet/steady_mixed, stepper/euler/steady_mixed: one hull (d of the KCS), the same
//                              forcing levels, so the one-hull fleet is timed next to the mixed one
// Counters as in bench_stepper.cpp (items_per_second = ship-steps/s). Checked after the timed loop:
// every bracket ordered and within width_tol (+ 1e-9 relative for the mixed fleet's allowance), and
// the mixed fleet's brackets overlapping per-hull steppers' for a sample (both hold the true speed).
#include "harness.hpp"

#include <sectan/sectan.hpp> // first: the core before the stepping headers
#include <sectan/fleet.hpp>
#include <sectan/fleet/mixed.hpp>
#include <sectan/ship/hulls.hpp>
#include <sectan/stepper.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

using stepper_t = sectan::stepper<double, sectan::power_law<double>>;
constexpr double dt = 0.1;
constexpr int hold_steps = 500; // the forcing changes every 500 steps
constexpr int periods = 16;     // forcing levels cycle through 16 periods

struct mixed_ships {
    int n;
    bool one_hull;
    double d0, full;
    std::vector<double> d;                  // per ship
    std::vector<Eigen::ArrayXd> force;      // per period, per ship
    Eigen::ArrayXd u0;
    sectan::options o;

    mixed_ships(int count, bool one) : n(count), one_hull(one) {
        const auto hull = sectan::ship::kcs();
        const auto model = hull.power_law_model();
        d0 = model.resistance_per_mass().d;
        full = model.force_per_thrust() * hull.design_thrust();
        std::mt19937 rng(15);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        d.resize(static_cast<std::size_t>(n));
        for (auto& x : d) x = one ? d0 : d0 * std::exp2(4.0 * unit(rng) - 2.0); // d0/4 .. 4 d0
        force.assign(periods, Eigen::ArrayXd(n));
        for (auto& f : force)
            for (int i = 0; i < n; ++i) f(i) = full * (0.2 + 0.8 * unit(rng));
        u0.resize(n);
        for (int i = 0; i < n; ++i) u0(i) = std::sqrt(force[0](i) / d[static_cast<std::size_t>(i)]);
        o.width_tol = 1e-3;
    }
    [[nodiscard]] const Eigen::ArrayXd& at(int step) const { return force[static_cast<std::size_t>((step / hold_steps) % periods)]; }
    [[nodiscard]] double top_speed() const {
        double m = 0;
        for (int i = 0; i < n; ++i) m = std::max(m, std::sqrt(full / d[static_cast<std::size_t>(i)]));
        return 1.1 * m;
    }
};

void set_counters(benchmark::State& st, double ship_steps) {
    st.SetItemsProcessed(static_cast<int64_t>(ship_steps));
    st.counters["time_per_ship_step"] = benchmark::Counter(ship_steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// The floor: u += dt (F - d_i u^2) with each ship's own d.
void bm_euler(benchmark::State& st, bool one) {
    const mixed_ships s(static_cast<int>(st.range(0)), one);
    std::vector<double> u(s.u0.data(), s.u0.data() + s.n);
    int step = 0;
    for (auto _ : st) {
        const double* f = s.at(step).data();
        const double* d = s.d.data();
        double* v = u.data();
        for (int i = 0; i < s.n; ++i) v[i] += dt * (f[i] - d[i] * v[i] * v[i]);
        benchmark::DoNotOptimize(u.data());
        benchmark::ClobberMemory();
        ++step;
    }
    for (const double x : u)
        if (!std::isfinite(x)) return sectan_bench::fail(st, "euler: a speed is not finite");
    set_counters(st, static_cast<double>(step) * s.n);
}

/// The ships with a bracket order and width_tol.
mixed_ships with_order(mixed_ships s, sectan::bracket_order order, double tol) {
    s.o.order = order;
    s.o.width_tol = tol;
    return s;
}

void bm_steppers(benchmark::State& st, sectan::bracket_order order, double tol) {
    const mixed_ships s = with_order(mixed_ships(static_cast<int>(st.range(0)), false), order, tol);
    std::vector<stepper_t> v;
    v.reserve(static_cast<std::size_t>(s.n));
    const double top = s.top_speed();
    for (int i = 0; i < s.n; ++i) {
        v.emplace_back(sectan::power_law<double>{s.d[static_cast<std::size_t>(i)], 2.0}, s.u0(i), s.o);
        if (tol >= 1e-3) v.back().prebuild(0.0, top); // finer: cells only where each ship goes (10,000 partitions)
    }
    int step = 0;
    for (auto _ : st) {
        const Eigen::ArrayXd& f = s.at(step);
        for (int i = 0; i < s.n; ++i) v[static_cast<std::size_t>(i)].step(dt, f(i));
        ++step;
    }
    double widest = 0;
    for (const auto& x : v) {
        if (!(x.lower() <= x.upper()) || x.width() > *s.o.width_tol)
            return sectan_bench::fail(st, "stepper: a bracket is inverted or wider than width_tol");
        widest = std::max(widest, x.width());
    }
    set_counters(st, static_cast<double>(step) * s.n);
    st.counters["width"] = widest;
}

void bm_fleet_one(benchmark::State& st) {
    const mixed_ships s(static_cast<int>(st.range(0)), true);
    sectan::fleet<double, sectan::power_law<double>> fl(sectan::power_law<double>{s.d0, 2.0}, s.u0, s.o);
    fl.prebuild(0.0, s.top_speed());
    int step = 0;
    for (auto _ : st) fl.step(dt, s.at(step++));
    if (!(fl.lower() <= fl.upper()).all() || (fl.upper() - fl.lower()).maxCoeff() > *s.o.width_tol)
        return sectan_bench::fail(st, "fleet: a bracket is inverted or wider than width_tol");
    set_counters(st, static_cast<double>(step) * s.n);
}

void bm_fleet_mixed(benchmark::State& st, sectan::bracket_order order, double tol) {
    const mixed_ships s = with_order(mixed_ships(static_cast<int>(st.range(0)), false), order, tol);
    const Eigen::ArrayXd d = Eigen::Map<const Eigen::ArrayXd>(s.d.data(), s.n);
    sectan::mixed_fleet<double> fl(d, 2.0, s.u0, s.o);
    fl.prebuild(0.0, s.top_speed());
    int step = 0;
    for (auto _ : st) fl.step(dt, s.at(step++));
    const Eigen::ArrayXd lo = fl.lower(), hi = fl.upper();
    if (!(lo <= hi).all() || (hi - lo).maxCoeff() > *s.o.width_tol * (1 + 1e-9))
        return sectan_bench::fail(st, "mixed fleet: a bracket is inverted or wider than width_tol");
    // A sample of ships against per-hull steppers over the same steps: the brackets must overlap
    // (both contain the true speed).
    for (int i = 0; i < s.n; i += std::max(1, s.n / 20)) {
        stepper_t one(sectan::power_law<double>{s.d[static_cast<std::size_t>(i)], 2.0}, s.u0(i), s.o);
        for (int j = 0; j < step; ++j) one.step(dt, s.at(j)(i));
        if (one.upper() < lo(i) || one.lower() > hi(i))
            return sectan_bench::fail(st, "mixed fleet and a per-hull stepper disagree for ship " + std::to_string(i));
    }
    set_counters(st, static_cast<double>(step) * s.n);
    st.counters["width"] = (hi - lo).maxCoeff();
}

void add(const sectan_bench::config& c) {
    const int n = 10000;
    using sectan::bracket_order;
    sectan_bench::finish(benchmark::RegisterBenchmark("stepper/single/mixed", bm_steppers, bracket_order::linear, 1e-3), c)->Arg(n);
    sectan_bench::finish(benchmark::RegisterBenchmark("stepper/euler/mixed", bm_euler, false), c)->Arg(n);
    sectan_bench::finish(benchmark::RegisterBenchmark("stepper/fleet_mixed/mixed", bm_fleet_mixed, bracket_order::linear, 1e-3), c)->Arg(n);
    // The bracket orders side by side: stepper/order/{single,fleet_mixed}/mixed_<order>/width_tol:<tol>.
    for (const double tol : {1e-3, 1e-6})
        for (const auto order : {bracket_order::linear, bracket_order::riccati}) {
            const std::string tail = std::string(order == bracket_order::riccati ? "mixed_riccati" : "mixed_linear") + "/width_tol:" + sectan_bench::sci(tol);
            sectan_bench::finish(benchmark::RegisterBenchmark(("stepper/order/single/" + tail).c_str(), bm_steppers, order, tol), c)->Arg(n);
            sectan_bench::finish(benchmark::RegisterBenchmark(("stepper/order/fleet_mixed/" + tail).c_str(), bm_fleet_mixed, order, tol), c)->Arg(n);
        }
    sectan_bench::finish(benchmark::RegisterBenchmark("stepper/fleet/steady_mixed", bm_fleet_one), c)->Arg(n);
    sectan_bench::finish(benchmark::RegisterBenchmark("stepper/euler/steady_mixed", bm_euler, true), c)->Arg(n);
}

} // namespace

SECTAN_BENCH_SUITE("mixed", add);
