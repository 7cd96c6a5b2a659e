// The Riccati bracket order (options.order = bracket_order::riccati): the R''' bounds, the
// Riccati flow and its rounding allowance against a quad-precision reference of independent
// formulas (Bernoulli form, tan form, 1/(1 + k t)) across the discriminant cases, the cells'
// quadratics, y^2 exactness, the fallbacks, and the measured segment exponent (a printout and
// a bound on it, not a timing).
#include "log_slope.hpp"
#include "riccati_reference.hpp"
#include "sectan_catch.hpp"
#include "two_orders.hpp"

#include <sectan/engine/engine.hpp>
#include <sectan/sectan.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace {

using sectan_test::quad;

struct flow_case {
    double c, a, g, ys;
};

// No third_derivative_bound: the Riccati order is unavailable, the linear order runs.
struct plain_square {
    double value(double y) const { return y * y; }
    double derivative(double y) const { return 2 * y; }
    sectan::curvature curvature_on(double, double) const { return sectan::curvature::convex; }
};

template <class S>
std::size_t segments_of(const S& sol) {
    return std::max(sol.segments(sectan::bound::lower).size(), sol.segments(sectan::bound::upper).size());
}

} // namespace

TEST_CASE("third_derivative_bound: rigorous for the power laws and sums, +inf where R''' is unbounded", "[core]") {
    STATIC_REQUIRE(sectan::HasThirdDerivativeBound<sectan::power_law<double>>);
    STATIC_REQUIRE(sectan::HasThirdDerivativeBound<sectan::signed_power_law<double>>);
    STATIC_REQUIRE(sectan::HasThirdDerivativeBound<sectan::power_sum<double>>);
    STATIC_REQUIRE(!sectan::HasThirdDerivativeBound<plain_square>);
    CHECK(std::isinf(sectan::detail::third_derivative_bound_of<plain_square, double>(plain_square{}, 1.0, 2.0)));
    auto third = [](double d, double l, double y) { return std::abs(d * l * (l - 1) * (l - 2) * std::pow(std::abs(y), l - 3)); };
    for (double l : {1.5, 2.2, 2.5, 3.0, 3.7}) {
        const sectan::power_law r{0.7, l};
        const sectan::signed_power_law s{0.7, l};
        for (auto [lo, hi] : {std::pair{0.5, 0.6}, std::pair{1.0, 4.0}, std::pair{2.0, 2.0 + 1e-9}}) {
            const double m = r.third_derivative_bound(lo, hi);
            CHECK(m == s.third_derivative_bound(lo, hi));
            CHECK(s.third_derivative_bound(-hi, -lo) == m);
            for (int i = 0; i <= 64; ++i) CHECK(third(0.7, l, lo + (hi - lo) * i / 64.0) <= m);
            CHECK(m <= 1.001 * std::max(third(0.7, l, lo), third(0.7, l, hi)));
        }
        if (l < 3) CHECK(std::isinf(r.third_derivative_bound(0.0, 1.0)));
    }
    CHECK(sectan::power_law{2.0, 2.0}.third_derivative_bound(-3.0, 5.0) == 0.0);  // y^2: exact quadratic
    CHECK(std::isinf(sectan::power_law{2.0, 2.5}.third_derivative_bound(-1.0, 1.0))); // outside the domain
    CHECK(std::isinf(sectan::signed_power_law{2.0, 2.0}.third_derivative_bound(-1.0, 1.0))); // R'' jumps at 0
    CHECK(sectan::signed_power_law{2.0, 3.0}.third_derivative_bound(-1.0, 1.0) >= 12.0);     // 2 y^3: R''' = 12
    const sectan::power_sum<double> ps{{0.3, 1.0}, {1.0, 2.0}, {0.05, 3.0}, {0.01, 4.5}};
    for (auto [lo, hi] : {std::pair{0.5, 0.6}, std::pair{1.0, 4.0}}) {
        const double m = ps.third_derivative_bound(lo, hi);
        for (int i = 0; i <= 64; ++i) {
            const double y = lo + (hi - lo) * i / 64.0;
            CHECK(std::abs(0.05 * 6 + 0.01 * 4.5 * 3.5 * 2.5 * std::pow(y, 1.5)) <= m);
        }
    }
    CHECK(std::isinf(ps.third_derivative_bound(-1.0, 1.0)));
}

TEST_CASE("riccati_flow: value and allowance against a quad-precision reference in every discriminant case", "[core]") {
    using flow = sectan::numeric::riccati_flow<double>;
    // a^2 + 4 c g: > 0 (to an equilibrium), < 0 (no equilibrium: tan), = 0 exactly (2, 1, -1),
    // within ~1e-14 of 0 either way, almost linear (c tiny), c < 0, and a < 0.
    const std::vector<flow_case> cases = {
        {1.0, 0.5, 4.0, 1.0},     {1.0, 0.5, 4.0, 3.0},      {0.3, 2.0, -5.0, 4.0},      {1.0, 2.0, -1.0, 0.5},
        {1.0, 2.0, -1.0 + 1e-14, 0.5}, {1.0, 2.0, -1.0 - 1e-14, 0.5}, {1e-9, 0.8, 2.0, 1.0}, {-0.2, 3.0, 1.0, 2.0},
        {0.05, -0.01, 1.0, 0.2},  {2.2e-4, 1e-3, 5e-3, 6.0}, {1.0, 0.0, 0.0, 2.0}};
    int checked = 0;
    for (const auto& k : cases) {
        const flow f = flow::make(k.c, k.a, k.g);
        for (double tau : {1e-12, 1e-6, 1e-3, 0.1, 0.7, 3.0, 50.0, 1e6}) {
            const auto tt = f.t_of(tau);
            if (!std::isfinite(tt.err)) {
                CHECK(tau > f.max_step()); // refused only beyond the tan branch's limit
                continue;
            }
            const double y = f.value(k.ys, tt.t);
            const double ref = static_cast<double>(sectan_test::riccati_reference(k.c, k.a, k.g, k.ys, tau));
            if (!std::isfinite(ref) || std::abs(ref) > 1e6) continue; // past a blow-up
            const double allow = f.allowance(k.ys, tt.t, tt.err, std::max(std::abs(k.ys), std::abs(y)) * 1.01);
            INFO("c = " << k.c << ", a = " << k.a << ", g = " << k.g << ", y_s = " << k.ys << ", tau = " << tau << ": y = " << y
                        << ", reference = " << ref << ", allowance = " << allow);
            CHECK(std::abs(y - ref) <= allow);
            // ... and the allowance is a rounding-level bound, not a vacuous one.
            CHECK(allow <= 1e-12 * (1 + std::abs(k.ys) + std::abs(ref) + std::abs(k.g) * std::min(tau, 1e3)));
            ++checked;
        }
    }
    CHECK(checked > 60);
}

TEST_CASE("riccati_flow: the time to a level, for rising, falling and unreachable levels", "[core]") {
    using flow = sectan::numeric::riccati_flow<double>;
    const flow up = flow::make(1.0, 0.5, 4.0); // equilibrium 1.7656...
    double tau = up.time_to(1.0, 1.5);
    CHECK(std::abs(up.value(1.0, up.t_of(tau).t) - 1.5) < 1e-13);
    CHECK(std::isinf(up.time_to(1.0, 1.9)));  // beyond the equilibrium
    CHECK(std::isinf(up.time_to(1.0, 0.9)));  // behind
    const flow down = flow::make(0.3, 2.0, -5.0); // D < 0: falls through every level
    tau = down.time_to(4.0, 3.0);
    CHECK(tau < down.max_step());
    CHECK(std::abs(down.value(4.0, down.t_of(tau).t) - 3.0) < 1e-13);
    const flow flat = flow::make(1.0, 2.0, -1.0); // D = 0
    tau = flat.time_to(0.5, 0.25);
    CHECK(std::abs(flat.value(0.5, flat.t_of(tau).t) - 0.25) < 1e-14);
}

TEST_CASE("Riccati cells: quadratics bound R on the padded cell, lines kept where R''' is unbounded", "[core]") {
    const sectan::power_law r{0.4, 2.2};
    for (auto [lo, hi] : {std::pair{1.0, 1.5}, std::pair{3.0, 3.01}, std::pair{5.0, 9.0}}) {
        const auto c = sectan::detail::make_cell(r, lo, hi, 0.0, 0.0, true);
        REQUIRE(c.q2 != 0.0);
        for (int i = 0; i <= 200; ++i) {
            const double y = c.padded_lo() + (c.padded_hi() - c.padded_lo()) * i / 200.0;
            const long double ry = 0.4L * std::pow(static_cast<long double>(y), 2.2L);
            const long double q = (static_cast<long double>(c.q2) * y + c.q1) * y;
            CHECK(q + c.q_below <= ry);
            CHECK(ry <= q + c.q_above);
        }
        CHECK(c.strip(1e9) < sectan::detail::make_cell(r, lo, hi, 0.0).strip(1e9)); // tighter than the lines
    }
    CHECK(sectan::detail::make_cell(r, 0.0, 0.1, 0.0, 0.0, true).q2 == 0.0); // R''' unbounded at 0: lines
    CHECK(sectan::detail::make_cell(r, 1.0, 1.5, 0.0, 0.0, false).q2 == 0.0); // linear order: lines
}

TEST_CASE("Riccati partition: the same cells whatever order they are built in", "[core]") {
    sectan::options o;
    o.width_tol = 1e-6;
    o.order = sectan::bracket_order::riccati;
    const sectan::power_law r{0.4, 2.2};
    auto [a, b] = engines_grown_both_ways(r, o, true);
    REQUIRE(a.cells().size() == b.cells().size());
    int quadratic = 0, linear = 0;
    for (std::size_t i = 0; i < a.cells().size(); ++i) {
        const auto &x = a.cells().cells()[i], &y = b.cells().cells()[i];
        CHECK(x.lo == y.lo);
        CHECK(x.hi == y.hi);
        CHECK(x.q2 == y.q2);
        CHECK(x.q_above == y.q_above);
        CHECK(x.q_below == y.q_below);
        (x.q2 != 0.0 ? quadratic : linear) += 1;
    }
    CHECK(quadratic > 0);
    CHECK(linear > 0); // near 0 R''' = d l (l-1)(l-2) y^(l-3) is unbounded
}

TEST_CASE("y^2 under the Riccati order: exact up to rounding, one segment per forcing piece", "[core]") {
    // y' + 0.5 y^2 = F on 8 pieces, equilibria sqrt(2 F) in [2.9, 5.7], start 4: the bounds stay in
    // the start cell, so they never switch.
    const std::vector<double> times = {0, 1, 2, 3, 4, 5, 6, 7}, values = {8, 4.5, 16, 6, 12, 5, 10, 7};
    const sectan::forcing::piecewise_constant<double> f(times, values);
    const sectan::power_law r{0.5, 2.0};
    for (double tol : {1e-2, 1e-6, 1e-10}) {
        sectan::options o;
        o.width_tol = tol;
        o.order = sectan::bracket_order::riccati;
        const auto sol = sectan::solve(r, f, 0.0, 4.0, 8.0, o);
        INFO("width_tol = " << tol << ", max_width = " << sol.max_width());
        CHECK(segments_of(sol) == times.size());
        CHECK(sol.max_width() <= 1e-11); // the cell's rounding pads (~1e-12 of y), not width_tol
        // Inside: the exact solution, piece by piece in quad precision (tanh form).
        double y = 4.0;
        quad yq = 4.0;
        for (std::size_t k = 0; k < times.size(); ++k) {
            for (int i = 1; i <= 10; ++i) {
                const double tau = 0.1 * i, t = times[k] + tau;
                const quad v = sectan_test::riccati_reference(0.5, 0.0, values[k], static_cast<double>(yq), tau);
                y = static_cast<double>(v);
                if (t <= 8.0) {
                    CHECK(sol.lower(t) <= y + 1e-15 * y);
                    CHECK(y - 1e-15 * y <= sol.upper(t));
                }
            }
            yq = sectan_test::riccati_reference(0.5, 0.0, values[k], static_cast<double>(yq), 1.0);
        }
        (void)y;
    }
    sectan::options lin;
    lin.width_tol = 1e-6;
    CHECK(segments_of(sectan::solve(r, f, 0.0, 4.0, 8.0, lin)) > 100); // the linear order needs many cells
}

TEST_CASE("Riccati order falls back to the linear order, bit for bit, where it does not apply", "[core]") {
    sectan::options lin, ric;
    lin.width_tol = ric.width_tol = 1e-5;
    ric.order = sectan::bracket_order::riccati;
    const sectan::forcing::piecewise_constant<double> f({0.0, 1.0, 2.0}, {3.0, 1.0, 5.0});
    auto same = [](const auto& a, const auto& b) {
        REQUIRE(a.segments(sectan::bound::lower).size() == b.segments(sectan::bound::lower).size());
        for (double t = 0; t <= 3.0; t += 0.0625) {
            CHECK(a.lower(t) == b.lower(t));
            CHECK(a.upper(t) == b.upper(t));
        }
        CHECK(a.max_width() == b.max_width());
    };
    // a resistance without the R''' bound
    same(sectan::solve(plain_square{}, f, 0.0, 1.0, 3.0, lin), sectan::solve(plain_square{}, f, 0.0, 1.0, 3.0, ric));
    // forcing that is not constant on pieces
    const auto g = sectan::forcing::constant<double>{2.0} + sectan::forcing::sinusoid<double>{0.5, 3.0, 0.0};
    const sectan::power_law r{1.0, 2.2};
    same(sectan::solve(r, g, 0.0, 1.0, 3.0, lin), sectan::solve(r, g, 0.0, 1.0, 3.0, ric));
    // long double takes the Riccati order too; float-free scalars such as ceres::Jet never do
    sectan::options o = ric;
    const auto sl = sectan::solve(sectan::power_law<long double>{1.0L, 2.2L},
                                  sectan::forcing::piecewise_constant<long double>({0.0L, 1.0L}, {3.0L, 1.0L}), 0.0L, 1.0L, 2.0L, o);
    CHECK(sl.max_width() <= 1e-5L);
}

TEST_CASE("Riccati order: brackets overlap the linear order's, and the segment exponent is ~1/3", "[core]") {
    // The tanker-hour shape: u' + (d/m) u^2.2 = T(t)/m, piecewise-constant thrust.
    const sectan::forcing::piecewise_constant<double> f({0, 600, 1200, 1800, 2400, 3000}, {6e-3, 3e-3, 8e-3, 1e-3, 5e-3, 4e-3});
    const sectan::power_law r{1e-4, 2.2};
    std::vector<double> tols = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
    std::vector<double> seg_lin, seg_ric;
    for (double tol : tols) {
        sectan::options lin, ric;
        lin.width_tol = ric.width_tol = tol;
        ric.order = sectan::bracket_order::riccati;
        const auto a = sectan::solve(r, f, 0.0, 3.0, 3600.0, lin);
        const auto b = sectan::solve(r, f, 0.0, 3.0, 3600.0, ric);
        CHECK(b.max_width() <= tol);
        for (double t = 0; t <= 3600.0; t += 37.0) {
            CHECK(std::max(a.lower(t), b.lower(t)) <= std::min(a.upper(t), b.upper(t))); // both contain y(t)
        }
        seg_lin.push_back(static_cast<double>(segments_of(a)));
        seg_ric.push_back(static_cast<double>(segments_of(b)));
        std::printf("tanker l = 2.2, width_tol %.0e: segments linear %6.0f, riccati %5.0f\n", tol, seg_lin.back(), seg_ric.back());
    }
    const double el = test_fit::log_slope(tols, seg_lin), er = test_fit::log_slope(tols, seg_ric);
    std::printf("segment exponent (segments ~ width_tol^-e): linear %.3f, riccati %.3f\n", el, er);
    CHECK(er < 0.4);
    CHECK(el > 0.4);
}
