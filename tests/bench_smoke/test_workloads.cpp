// The benchmark workloads (bench/workloads.hpp): their reference solutions are what every error
// in docs/benchmarks.md is measured against, so they are checked here against the ODE itself,
// against a tight CVODE solve and against a sectan bracket.
#include "sectan_catch.hpp"
#include "workloads.hpp"

#include <sectan/cvode.hpp>
#include <sectan/sectan.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace sb = sectan_bench;

namespace {
/// Central-difference residual of m u' + d u^2 - T along one constant-thrust piece.
double ship_residual(double u0, double thrust, double s) {
    const double h = 1e-3;
    const double du = (sb::ship_run::exact_piece(u0, thrust, s + h) - sb::ship_run::exact_piece(u0, thrust, s - h)) / (2 * h);
    const double u = sb::ship_run::exact_piece(u0, thrust, s);
    return (sb::ship_run::mass * du + sb::ship_run::drag * u * u - thrust) / (sb::ship_run::drag * 64.0);
}
/// Outputs where a width_tol 1e-6 bracket of the run misses the reference by more than margin.
template <class W>
int outside_bracket(const W& w, const std::vector<double>& ts, const std::vector<double>& ref, double margin) {
    sectan::options so;
    so.width_tol = 1e-6;
    const auto sol = sectan::solve(w.resistance(), w.forcing(), 0.0, w.y0(), w.t_end(), so);
    int outside = 0;
    for (std::size_t i = 0; i < ts.size(); ++i)
        if (!(sol.lower(ts[i]) <= ref[i] + margin && ref[i] - margin <= sol.upper(ts[i]))) ++outside;
    return outside;
}
} // namespace

TEST_CASE("example 1's closed form solves y' + y^2 = t^2 + 1 with y(0) = 4", "[bench][workloads]") {
    REQUIRE(sb::example1::exact(0.0) == 4.0);
    for (double t = 0.05; t < 4.0; t += 0.25) {
        const double h = 1e-5;
        const double dy = (sb::example1::exact(t + h) - sb::example1::exact(t - h)) / (2 * h);
        const double y = sb::example1::exact(t);
        CHECK(std::abs(dy + y * y - (t * t + 1)) < 1e-6);
    }
    const auto ts = sb::example1::times();
    REQUIRE(ts.size() == 40);
    CHECK(ts.front() == Approx(0.1));
    CHECK(ts.back() == 4.0);
}

TEST_CASE("the ship's piecewise Riccati solution solves m u' + d u^2 = T on every branch", "[bench][workloads]") {
    // Below the terminal speed (tanh), above it (coth), coasting (T = 0), and at it.
    for (const double u0 : {0.0, 2.0, 7.0, 9.5})
        for (const double thrust : {0.0, 4.0e5, 1.6e6})
            for (const double s : {0.5, 30.0, 400.0}) CHECK(std::abs(ship_residual(u0, thrust, s)) < 1e-6);
    CHECK(sb::ship_run::exact_piece(3.0, 0.0, 0.0) == 3.0);
    const double uinf = std::sqrt(1.6e6 / sb::ship_run::drag);
    CHECK(sb::ship_run::exact_piece(uinf, 1.6e6, 100.0) == uinf);
}

TEST_CASE("the ship run's reference agrees with a tight CVODE solve and lies in a sectan bracket", "[bench][workloads]") {
    for (const int cycles : {1, 2}) {
        sb::ship_run w;
        w.cycles = cycles;
        const auto ts = w.times();
        REQUIRE(ts.size() == std::size_t(3600 * cycles));
        const auto ex = w.exact(ts);
        sectan::cvode::options o;
        o.rtol = 1e-12;
        o.atol = 1e-14;
        const auto y = sectan::cvode::solve(w.resistance(), w.forcing(), 0.0, w.y0(), ts, o);
        double worst = 0;
        for (std::size_t i = 0; i < ts.size(); ++i) worst = std::max(worst, std::abs(y[i] - ex[i]));
        CHECK(worst < 1e-8);
        CHECK(outside_bracket(w, ts, ex, 1e-13) == 0);
    }
}

TEST_CASE("the sampled thrust is 3600 reproducible samples and its CVODE reference lies in a sectan bracket", "[bench][workloads]") {
    const auto f = sb::sampled_run::forcing();
    const auto g = sb::sampled_run::forcing();
    REQUIRE(f.times.size() == 3600);
    CHECK(f.values == g.values);
    CHECK(*std::min_element(f.values.begin(), f.values.end()) >= 0.0);
    // Thrust follows the orders through the engine lag: near full ahead late in the full-ahead order.
    CHECK(f(2000.0) * sb::ship_run::mass == Approx(1.6e6).epsilon(0.03));
    CHECK(f(3000.0) * sb::ship_run::mass < 1e4); // stopped engine
    const auto ts = sb::sampled_run::times();
    sectan::cvode::options o;
    o.rtol = 1e-13;
    o.atol = 1e-16;
    o.max_steps = 1'000'000;
    const auto ref = sectan::cvode::solve(sb::sampled_run::resistance(), f, 0.0, sb::sampled_run::y0(), ts, o);
    sectan::options so;
    so.width_tol = 1e-6;
    const auto sol = sectan::solve(sb::sampled_run::resistance(), f, 0.0, sb::sampled_run::y0(), sb::sampled_run::t_end, so);
    int outside = 0;
    for (std::size_t i = 0; i < ts.size(); ++i)
        if (!(sol.lower(ts[i]) <= ref[i] + 1e-13 && ref[i] - 1e-13 <= sol.upper(ts[i]))) ++outside;
    CHECK(outside == 0);
}

TEST_CASE("the tanker hour's CVODE reference (bench/tanker.cpp) reproduces the Riccati solution at l = 2 and lies in a sectan bracket at l = 2.2",
          "[bench][workloads]") {
    sectan::cvode::options o; // what tanker.cpp uses
    o.rtol = 1e-13;
    o.atol = 1e-16;
    o.max_steps = 1'000'000;
    const auto ts = sb::tanker_run::times();
    REQUIRE(ts.size() == 3600);
    sb::tanker_run two;
    two.exponent = 2.0;
    const auto ex = sb::ship_run{}.exact(ts);
    const auto y2 = sectan::cvode::solve(two.resistance(), two.forcing(), 0.0, two.y0(), ts, o);
    double worst = 0;
    for (std::size_t i = 0; i < ts.size(); ++i) worst = std::max(worst, std::abs(y2[i] - ex[i]));
    CHECK(worst < 1e-9);
    const sb::tanker_run w; // l = 2.2
    const auto y = sectan::cvode::solve(w.resistance(), w.forcing(), 0.0, w.y0(), ts, o);
    CHECK(outside_bracket(w, ts, y, 1e-10) == 0);
    CHECK(*std::max_element(y.begin(), y.end()) > 5.0); // the orders reach ~6.5 m/s at l = 2.2
}
