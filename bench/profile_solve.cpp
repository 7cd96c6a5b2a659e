// A fixed workload for instruction-count profiles (valgrind --tool=callgrind counts instructions,
// not seconds: repeatable whatever else the machine does). Not a timing benchmark.
//
//   valgrind --tool=callgrind build/bench/bench/sectan_profile_solve example1 1e-4 20
//   valgrind --tool=callgrind build/bench/bench/sectan_profile_solve ship 1e-4 30
//   valgrind --tool=callgrind build/bench/bench/sectan_profile_solve tanker22_evenly 1e-4 10 riccati
//   (also example1_lambda: the forcing as a plain lambda; tanker22: the l = 2.2 hour with its 3600
//   outputs; tanker22_evenly: the same outputs from solution::evaluate_evenly; tanker22_ramps[_evenly]:
//   the same with each engine order reached by a 60 s linear thrust ramp (piecewise-linear forcing); mixed / mixed_fleet: 1,000 steppers of different hulls / a mixed_fleet, SOLVES steps)
//
// example1: y' + y^2 = t^2 + 1, y(0) = 4 on [0, 4], then lower/upper at 40 times; ship: the
// six-order engine run of bench/workloads.hpp, solve only (no outputs).
#include "workloads.hpp"

#include <sectan/sectan.hpp> // first: the core before the stepping headers
#include <sectan/fleet/mixed.hpp>
#include <sectan/stepper.hpp>

#include <cmath>
#include <random>
#include <vector>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
    const std::string order = argc == 5 ? argv[4] : "linear";
    if ((argc != 4 && argc != 5) || (order != "linear" && order != "riccati" && order != "corrected")) {
        std::fprintf(stderr, "usage: %s example1|example1_lambda|ship|tanker22|tanker22_evenly|tanker22_ramps|tanker22_ramps_evenly WIDTH_TOL SOLVES [linear|riccati|corrected]\n", argv[0]);
        return 2;
    }
    const std::string which = argv[1];
    sectan::options o;
    o.width_tol = std::atof(argv[2]);
    o.order = order == "riccati" ? sectan::bracket_order::riccati : order == "corrected" ? sectan::bracket_order::corrected : sectan::bracket_order::linear;
    const int solves = std::atoi(argv[3]);
    double sink = 0;
    if (which == "mixed" || which == "mixed_fleet") {
        // bench/bench_mixed.cpp's ships (1,000 here): hulls d_i u^2 over a factor 16, forcing
        // changing every 500 steps of 0.1 s; SOLVES is the number of steps.
        const int n = 1000;
        std::mt19937 rng(15);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        Eigen::ArrayXd d(n), y0(n), f(n);
        for (int i = 0; i < n; ++i) d(i) = 7.9e-5 * std::exp2(4.0 * unit(rng) - 2.0);
        std::vector<Eigen::ArrayXd> levels(16, Eigen::ArrayXd(n));
        for (auto& l : levels)
            for (int i = 0; i < n; ++i) l(i) = 5e-3 * (0.2 + 0.8 * unit(rng));
        y0 = (levels[0] / d).sqrt();
        if (which == "mixed") {
            std::vector<sectan::stepper<double, sectan::power_law<double>>> v;
            for (int i = 0; i < n; ++i) v.emplace_back(sectan::power_law<double>{d(i), 2.0}, y0(i), o);
            for (int k = 0; k < solves; ++k)
                for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)].step(0.1, levels[static_cast<std::size_t>(k / 500 % 16)](i));
            for (const auto& x : v) sink += x.width();
        } else {
            sectan::mixed_fleet<double> fl(d, 2.0, y0, o);
            for (int k = 0; k < solves; ++k) fl.step(0.1, levels[static_cast<std::size_t>(k / 500 % 16)]);
            sink += fl.width().sum();
        }
        std::printf("%s width_tol %s: %d steps of %d ships, checksum %.17g\n", which.c_str(), argv[2], solves, n, sink);
        return 0;
    }
    std::size_t segments = 0;
    // One solve (+ the bracket at `ts` when given): the checksum and segment count of it.
    auto run = [&](const auto& r, const auto& f, double t0, double y0, double t_end, const Eigen::ArrayXd& ts) {
        const auto s = sectan::solve(r, f, t0, y0, t_end, o);
        sink += (ts.size() ? s.lower(ts).sum() + s.upper(ts).sum() : 0.0) + s.max_width();
        segments = s.segments(sectan::bound::lower).size() + s.segments(sectan::bound::upper).size();
    };
    using e1 = sectan_bench::example1;
    const Eigen::ArrayXd e1_ts = Eigen::ArrayXd::LinSpaced(40, 0.1, 4.0);
    const sectan_bench::ship_run ship;
    const sectan_bench::tanker_run tanker;
    const sectan_bench::tanker_ramp_run ramps;
    const std::vector<double> tanker_tv = tanker.times();
    const Eigen::ArrayXd tanker_ts = Eigen::Map<const Eigen::ArrayXd>(tanker_tv.data(), static_cast<Eigen::Index>(tanker_tv.size()));
    for (int i = 0; i < solves; ++i) {
        if (which == "example1") {
            run(e1::resistance(), e1::forcing(), e1::t0, e1::y0, e1::t_end, e1_ts);
        } else if (which == "example1_lambda") {
            run(e1::resistance(), e1::forcing_lambda(), e1::t0, e1::y0, e1::t_end, e1_ts);
        } else if (which == "ship") {
            run(ship.resistance(), ship.forcing(), 0.0, ship.y0(), ship.t_end(), Eigen::ArrayXd());
        } else if (which == "tanker22") {
            run(tanker.resistance(), tanker.forcing(), 0.0, tanker.y0(), tanker.t_end(), tanker_ts);
        } else if (which == "tanker22_evenly") { // the same outputs from evaluate_evenly (dt = 1 s from t = 1 s)
            const auto s = sectan::solve(tanker.resistance(), tanker.forcing(), 0.0, tanker.y0(), tanker.t_end(), o);
            Eigen::ArrayXd lo, hi;
            s.evaluate_evenly(1.0, 1.0, tanker_ts.size(), lo, hi);
            sink += lo.sum() + hi.sum() + s.max_width();
            segments = s.segments(sectan::bound::lower).size() + s.segments(sectan::bound::upper).size();
        } else if (which == "tanker22_ramps") { // thrust ramps (piecewise linear), the same 3600 outputs
            run(ramps.resistance(), ramps.forcing(), 0.0, ramps.y0(), ramps.t_end(), tanker_ts);
        } else if (which == "tanker22_ramps_evenly") {
            const auto s = sectan::solve(ramps.resistance(), ramps.forcing(), 0.0, ramps.y0(), ramps.t_end(), o);
            Eigen::ArrayXd lo, hi;
            s.evaluate_evenly(1.0, 1.0, tanker_ts.size(), lo, hi);
            sink += lo.sum() + hi.sum() + s.max_width();
            segments = s.segments(sectan::bound::lower).size() + s.segments(sectan::bound::upper).size();
        } else {
            std::fprintf(stderr, "unknown workload '%s' (example1, example1_lambda, ship, tanker22, tanker22_evenly, tanker22_ramps, tanker22_ramps_evenly, mixed or mixed_fleet)\n", which.c_str());
            return 2;
        }
    }
    std::printf("%s width_tol %s: %d solves, %zu segments, checksum %.17g\n", which.c_str(), argv[2], solves, segments, sink);
}
