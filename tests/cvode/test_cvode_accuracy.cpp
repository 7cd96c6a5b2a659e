// Accuracy of the CVODE reference against closed-form solutions, with default options.
#include "cvode_test_problems.hpp"
#include "sectan_catch.hpp"

#include <sectan/cvode.hpp>
#include <sectan/forcing.hpp>
#include <sectan/resistance.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace {

std::vector<double> linspace(double a, double b, int n) {
    std::vector<double> t(n);
    for (int i = 0; i < n; ++i) t[i] = a + (b - a) * i / (n - 1);
    return t;
}

double max_error(const std::vector<double>& got, const std::vector<double>& times, auto exact) {
    double worst = 0;
    for (std::size_t i = 0; i < times.size(); ++i) worst = std::max(worst, std::abs(got[i] - exact(times[i])));
    return worst;
}

} // namespace

TEST_CASE("Example 1 matches the analytic solution to 1e-9 at 40 times with default options",
          "[cvode]") {
    const auto times = linspace(0.1, 4.0, 40);
    const auto forcing = [](double t) { return t * t + 1; };
    const std::vector<double> y = sectan::cvode::solve(sectan::power_law{1.0, 2.0}, forcing, 0.0, 4.0, times);
    REQUIRE(y.size() == times.size());
    CHECK(max_error(y, times, sectan_test::example1_exact) < 1e-9);

    SECTION("Adams and a difference-quotient Jacobian meet the same target") {
        sectan::cvode::options o;
        o.method = sectan::cvode::lmm::adams;
        CHECK(max_error(sectan::cvode::solve(sectan::power_law{1.0, 2.0}, forcing, 0.0, 4.0, times, o), times,
                        sectan_test::example1_exact) < 1e-9);
        o.method = sectan::cvode::lmm::bdf;
        o.analytic_jacobian = false;
        CHECK(max_error(sectan::cvode::solve(sectan::power_law{1.0, 2.0}, forcing, 0.0, 4.0, times, o), times,
                        sectan_test::example1_exact) < 1e-9);
    }
}

TEST_CASE("the engine-order ship run matches the closed-form speed to 1e-8 m/s at 1 Hz", "[cvode]") {
    const sectan_test::ship_run ship;
    std::vector<double> per_mass(ship.thrust.size());
    for (std::size_t i = 0; i < per_mass.size(); ++i) per_mass[i] = ship.thrust[i] / ship.mass;
    const sectan::forcing::piecewise_constant thrust{ship.order_times, per_mass};
    const auto times = linspace(0.0, 3600.0, 3601);

    const auto ref = sectan::cvode::reference(sectan::power_law{ship.d / ship.mass, 2.0}, thrust, 0.0, ship.u0, times);
    CHECK(max_error(ref.values, times, [&](double t) { return ship.exact(t); }) < 1e-8);
    CHECK(ref.stats.pieces == 6);  // one CVodeReInit per engine order after the first

    SECTION("a plain lambda with the same jumps, restarted at explicit breaks, agrees") {
        const auto lambda = [&](double t) { return thrust(t); };
        const auto rhs = [&](double t, double u) { return lambda(t) - ship.d / ship.mass * u * u; };
        const auto jac = [&](double, double u) { return -2 * ship.d / ship.mass * u; };
        const std::vector<double> breaks(ship.order_times.begin() + 1, ship.order_times.end());
        const auto r = sectan::cvode::integrate(rhs, jac, 0.0, ship.u0, times, {}, breaks);
        CHECK(max_error(r.values, times, [&](double t) { return ship.exact(t); }) < 1e-8);
    }
}

TEST_CASE("the error estimate bounds the actual error", "[cvode]") {
    const auto times = linspace(0.0, 4.0, 41);
    const auto forcing = [](double t) { return t * t + 1; };
    sectan::cvode::options o;
    o.estimate_error = true;
    for (const double rtol : {1e-6, 1e-8, 1e-11}) {
        o.rtol = rtol;
        o.atol = rtol * 1e-2;
        const auto ref = sectan::cvode::reference(sectan::power_law{1.0, 2.0}, forcing, 0.0, 4.0, times, o);
        REQUIRE(ref.error_bound.size() == times.size());
        for (std::size_t i = 0; i < times.size(); ++i) {
            INFO("rtol = " << rtol << ", t = " << times[i]);
            CHECK(std::abs(ref.values[i] - sectan_test::example1_exact(times[i])) <= ref.error_bound[i]);
            CHECK(ref.error_bound[i] < 1e3 * rtol);  // an estimate, not a vacuous bound
        }
    }
    CHECK(sectan::cvode::reference(sectan::power_law{1.0, 2.0}, forcing, 0.0, 4.0, times).error_bound.empty());
}

TEST_CASE("a general ODE y' = f(t, y) with a time-dependent nonlinearity", "[cvode]") {
    // y' = -k (y + w(t)) |y + w(t)| with w = sin t is not of the form F(t) - R(y); compare it
    // with a reference at a much tighter tolerance (no closed form), and with y' = -y^2 at w = 0.
    const double k = 0.3;
    const auto drag = [k](double t, double y) { const double v = y + std::sin(t); return -k * v * std::abs(v); };
    const auto times = linspace(0.0, 20.0, 81);
    const auto loose = sectan::cvode::integrate(drag, sectan::cvode::no_jacobian, 0.0, 2.0, times);
    sectan::cvode::options tight;
    tight.rtol = 1e-13;
    tight.atol = 1e-15;
    const auto fine = sectan::cvode::integrate(drag, sectan::cvode::no_jacobian, 0.0, 2.0, times, tight);
    CHECK(max_error(loose.values, times, [&](double t) {
              return fine.values[static_cast<std::size_t>(std::lround(t / 0.25))];
          }) < 1e-9);

    const auto calm = [k](double, double y) { return -k * y * std::abs(y); };
    const auto r = sectan::cvode::integrate(calm, [k](double, double y) { return -2 * k * std::abs(y); }, 0.0, 2.0, times);
    CHECK(max_error(r.values, times, [&](double t) { return 2.0 / (1 + 2 * k * t); }) < 1e-10);
}

TEST_CASE("root finding reports every crossing of every level with its direction", "[cvode]") {
    // y' = cos t, y(0) = 0: y = sin t crosses 0.5 upward at pi/6 + 2 pi n, downward at 5 pi/6 + 2 pi n.
    sectan::cvode::options o;
    o.levels = {0.5, -0.25};
    const std::vector<double> times{0.0, 5.0, 13.0};
    const auto r = sectan::cvode::integrate([](double t, double) { return std::cos(t); },
                                            [](double, double) { return 0.0; }, 0.0, 0.0, times, o);
    std::vector<sectan::cvode::crossing> expected;
    const double pi = std::numbers::pi;
    const double a = std::asin(0.5), b = std::asin(0.25);
    for (const double t : {a, pi - a, 2 * pi + a, 3 * pi - a}) expected.push_back({t, 0, 0.5, 0});
    for (const double t : {pi + b, 2 * pi - b, 3 * pi + b, 4 * pi - b}) expected.push_back({t, 1, -0.25, 0});
    std::sort(expected.begin(), expected.end(), [](auto& x, auto& y) { return x.t < y.t; });
    REQUIRE(r.crossings.size() == expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        INFO("crossing " << i << " expected at t = " << expected[i].t);
        CHECK(std::abs(r.crossings[i].t - expected[i].t) < 1e-8);
        CHECK(r.crossings[i].level == expected[i].level);
        CHECK(r.crossings[i].value == o.levels[expected[i].level]);
        // sin rises through a level where cos > 0.
        CHECK(r.crossings[i].direction == (std::cos(expected[i].t) > 0 ? 1 : -1));
    }
    CHECK(r.stats.root_evals > 0);
    CHECK(std::abs(r.values[2] - std::sin(13.0)) < 1e-9);
}

TEST_CASE("Adams is as accurate as BDF across the engine orders of the ship run", "[cvode]") {
    // CVODE's last step of a piece lands exactly on the stop time, and its corrector evaluates
    // the right-hand side there. At a break the forcing already has the next order's value, so
    // that step sees a jump inside the piece: BDF's error test rejects it until the step is tiny
    // (here 178 error test failures in 6 pieces), Adams' accepts a longer one at high order and
    // loses accuracy at every break (here 5.3e-7 m/s, with 127 failures). Sampling the
    // right-hand side strictly inside each piece removes the jump (4.7e-9 Adams, 2.0e-8 BDF).
    const sectan_test::ship_run ship;
    std::vector<double> per_mass(ship.thrust.size());
    for (std::size_t i = 0; i < per_mass.size(); ++i) per_mass[i] = ship.thrust[i] / ship.mass;
    const sectan::forcing::piecewise_constant thrust{ship.order_times, per_mass};
    const sectan::power_law drag{ship.d / ship.mass, 2.0};
    const auto exact = [&](double t) { return ship.exact(t); };

    for (const auto method : {sectan::cvode::lmm::bdf, sectan::cvode::lmm::adams}) {
        const bool adams = method == sectan::cvode::lmm::adams;
        INFO((adams ? "Adams" : "BDF"));
        sectan::cvode::options o;
        o.method = method;
        o.rtol = 1e-10;
        o.atol = 1e-12;
        const auto times = linspace(0.0, 3600.0, 3601);
        const auto ref = sectan::cvode::reference(drag, thrust, 0.0, ship.u0, times, o);
        REQUIRE(ref.stats.pieces == 6);
        CHECK(max_error(ref.values, times, exact) <= 1e-7);
        // The jumps no longer cost error test failures: a few per piece, not ~30.
        CHECK(ref.stats.error_test_failures <= 10 * ref.stats.pieces);

        // Output times ending on a break (t = 1800, where the engine stops): the last step must
        // still integrate the order that ends there.
        const auto to_break = linspace(0.0, 1800.0, 181);
        const auto r = sectan::cvode::solve(drag, thrust, 0.0, ship.u0, to_break, o);
        CHECK(std::abs(r.back() - ship.exact(1800.0)) <= 1e-7);
        CHECK(max_error(r, to_break, exact) <= 1e-7);
    }
}

TEST_CASE("the right-hand side is never evaluated at a break, only strictly inside a piece", "[cvode]") {
    // Whichever side of a jump the right-hand side assigns the break time to, CVODE integrating
    // the piece before it must not see the value after it (and vice versa).
    const std::vector<double> breaks{0.75, 1.5, 2.25};
    std::vector<double> seen;
    const auto rhs = [&](double t, double y) {
        seen.push_back(t);
        const double level = t < 0.75 ? 1.0 : t < 1.5 ? -2.0 : t < 2.25 ? 0.5 : 3.0;
        return level - y;
    };
    const auto jac = [](double, double) { return -1.0; };
    const std::vector<double> times{0.5, 0.75, 1.5, 2.0, 3.0};
    for (const auto method : {sectan::cvode::lmm::bdf, sectan::cvode::lmm::adams}) {
        seen.clear();
        sectan::cvode::options o;
        o.method = method;
        o.rtol = 1e-11;
        o.atol = 1e-13;
        const auto r = sectan::cvode::integrate(rhs, jac, 0.0, 0.0, times, o, breaks);
        REQUIRE(!seen.empty());
        std::vector<double> outside;  // calls at t0, at t_end, at a break or beyond them
        for (const double t : seen)
            if (!(t > 0.0 && t < 3.0) || std::find(breaks.begin(), breaks.end(), t) != breaks.end())
                outside.push_back(t);
        INFO(seen.size() << " calls; the first outside the open pieces at t = "
                         << (outside.empty() ? 0.0 : outside.front()));
        CHECK(outside.empty());
        // y' = c - y piece by piece: y = c + (y_start - c) exp(-(t - start)).
        const auto exact = [](double t) {
            const double starts[] = {0.0, 0.75, 1.5, 2.25}, levels[] = {1.0, -2.0, 0.5, 3.0};
            double y = 0;
            for (int k = 0; k < 4; ++k) {
                const double end = k < 3 ? starts[k + 1] : INFINITY;
                if (t <= end) return levels[k] + (y - levels[k]) * std::exp(-(t - starts[k]));
                y = levels[k] + (y - levels[k]) * std::exp(-(end - starts[k]));
            }
            return y;
        };
        CHECK(max_error(r.values, times, exact) < 1e-9);
    }
}
