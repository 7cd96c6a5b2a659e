// Every error of issue 2 item 6: the right class of the sectan::error hierarchy, and a message
// that names the parameter and its value (or the time, for the forcing).
#include "sectan_catch.hpp"

#include <sectan/sectan.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace sf = sectan::forcing;
#define CONTAINS(text) SECTAN_CATCH_CONTAINS(text)

namespace {

const double nan_v = std::numeric_limits<double>::quiet_NaN();
const double inf = std::numeric_limits<double>::infinity();
const sectan::power_law<double> y2{1.0, 2.0};
const sf::constant<double> one{1.0};

sectan::options tol(double t) {
    sectan::options o;
    o.width_tol = t;
    return o;
}
sectan::options edges(std::vector<double> e) {
    sectan::options o;
    o.edges = std::move(e);
    return o;
}

/// A resistance whose curvature is never definite and that offers no way around it.
struct wavy {
    double value(double y) const { return 2 * y + std::sin(3 * y); }
    double derivative(double y) const { return 2 + 3 * std::cos(3 * y); }
    sectan::curvature curvature_on(double, double) const { return sectan::curvature::mixed; }
};

/// A forcing model that breaks down (NaN) from t = 2 on. Strict: its enclosure is NaN already on
/// windows that end at the break t = 2 (where F itself is NaN); otherwise only from t = 2 on.
template <bool Strict>
struct failing_model {
    using scalar_type = double;
    double operator()(double t) const { return t < 2 ? 1.0 : nan_v; }
    double response(double a, double tk, double tau) const { return tk < 2 ? sectan::detail::decay_integral(a, tau) : nan_v; }
    sectan::range<double> range_on(double t1, double t2) const {
        const bool bad = Strict ? t2 >= 2 : t1 >= 2;
        return bad ? sectan::range<double>{nan_v, nan_v} : sectan::range<double>{1.0, 1.0};
    }
    double next_break(double t) const { return t < 2 ? 2.0 : inf; }
    double band(double) const { return 0; }
};

/// The number after "t = " in a message.
double reported_t(const std::string& what) {
    const auto at = what.find("t = ");
    return at == std::string::npos ? nan_v : std::stod(what.substr(at + 4));
}

} // namespace

TEST_CASE("errors: exponent l in {0, 1}", "[core]") {
    REQUIRE_THROWS_AS(sectan::solve(sectan::power_law{1.0, 0.0}, one, 0.0, 1.0, 1.0), sectan::invalid_argument);
    REQUIRE_THROWS_WITH(sectan::solve(sectan::power_law{1.0, 0.0}, one, 0.0, 1.0, 1.0), CONTAINS("power_law.l = 0"));
    REQUIRE_THROWS_WITH(sectan::solve(sectan::power_law{1.0, 1.0}, one, 0.0, 1.0, 1.0), CONTAINS("power_law.l = 1"));
    REQUIRE_THROWS_AS(sectan::solve(sectan::signed_power_law{1.0, 1.0}, one, 0.0, 1.0, 1.0), sectan::invalid_argument);
    REQUIRE_THROWS_WITH(sectan::solve(sectan::signed_power_law{1.0, 1.0}, one, 0.0, 1.0, 1.0), CONTAINS("signed_power_law.l = 1"));
    REQUIRE_THROWS_WITH(sectan::solve(sectan::signed_power_law{1.0, 0.0}, one, 0.0, 1.0, 1.0), CONTAINS("signed_power_law.l = 0"));
}

TEST_CASE("errors: d == 0", "[core]") {
    REQUIRE_THROWS_AS(sectan::solve(sectan::power_law{0.0, 2.0}, one, 0.0, 1.0, 1.0), sectan::invalid_argument);
    REQUIRE_THROWS_WITH(sectan::solve(sectan::power_law{0.0, 2.0}, one, 0.0, 1.0, 1.0), CONTAINS("power_law.d = 0"));
    REQUIRE_THROWS_WITH(sectan::solve(sectan::signed_power_law{0.0, 2.0}, one, 0.0, 1.0, 1.0), CONTAINS("signed_power_law.d = 0"));
}

TEST_CASE("errors: non-finite inputs", "[core]") {
    REQUIRE_THROWS_AS(sectan::solve(y2, one, nan_v, 1.0, 1.0), sectan::invalid_argument);
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, nan_v, 1.0, 1.0), CONTAINS("t0 = nan"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, 0.0, inf, 1.0), CONTAINS("y0 = inf"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, 0.0, 1.0, -inf), CONTAINS("t_end = -inf"));
    REQUIRE_THROWS_WITH(sectan::solve(sectan::power_law{nan_v, 2.0}, one, 0.0, 1.0, 1.0), CONTAINS("power_law.d = nan"));
    REQUIRE_THROWS_WITH(sectan::solve(sectan::power_law{1.0, inf}, one, 0.0, 1.0, 1.0), CONTAINS("power_law.l = inf"));
    REQUIRE_THROWS_AS(sectan::solve(y2, sf::constant{nan_v}, 0.0, 1.0, 1.0), sectan::invalid_argument);
    REQUIRE_THROWS_WITH(sectan::solve(y2, sf::constant{nan_v}, 0.0, 1.0, 1.0), CONTAINS("forcing::constant.value = nan"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, sf::polynomial<double>{{1.0, inf}}, 0.0, 1.0, 1.0), CONTAINS("coeffs[1] = inf"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, sf::sinusoid{1.0, nan_v}, 0.0, 1.0, 1.0), CONTAINS("omega = nan"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, sf::exponential{1.0, inf}, 0.0, 1.0, 1.0), CONTAINS("rate = inf"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, sf::piecewise_linear<double>{{0.0, 1.0}, {1.0, nan_v}}, 0.0, 1.0, 1.0),
                        CONTAINS("entry 1") && CONTAINS("value = nan"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, one + 2.0 * sf::constant{inf}, 0.0, 1.0, 1.0), CONTAINS("value = inf"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, 0.0, 1.0, 1.0, edges({1.0, nan_v})), CONTAINS("options.edges[1] = nan"));
    REQUIRE_THROWS_WITH(sectan::solve(sectan::power_sum<double>{{1.0, 1.0}, {nan_v, 2.0}}, one, 0.0, 1.0, 1.0), CONTAINS("term 1") && CONTAINS("c = nan"));
}

TEST_CASE("errors: y0 outside the domain (negative y0 for a non-integer exponent)", "[core]") {
    REQUIRE_THROWS_AS(sectan::solve(sectan::power_law{1.0, 1.5}, one, 0.0, -0.5, 1.0), sectan::invalid_argument);
    REQUIRE_THROWS_WITH(sectan::solve(sectan::power_law{1.0, 1.5}, one, 0.0, -0.5, 1.0), CONTAINS("y0 = -0.5") && CONTAINS("y >= 0"));
    REQUIRE_THROWS_WITH(sectan::solve(sectan::power_sum<double>{{1.0, 1.5}}, one, 0.0, -1.0, 1.0), CONTAINS("y0 = -1"));
    // Integer exponents and the signed law are defined astern: no error.
    REQUIRE_NOTHROW(sectan::solve(sectan::power_law{1.0, 3.0}, one, 0.0, -0.5, 1.0, tol(1e-3)));
    REQUIRE_NOTHROW(sectan::solve(sectan::signed_power_law{1.0, 1.5}, one, 0.0, -0.5, 1.0, tol(1e-3)));
}

TEST_CASE("errors: t_end <= t0", "[core]") {
    REQUIRE_THROWS_AS(sectan::solve(y2, one, 2.0, 1.0, 1.0), sectan::invalid_argument);
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, 2.0, 1.0, 1.0), CONTAINS("t_end = 1") && CONTAINS("t0 = 2"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, 2.0, 1.0, 2.0), CONTAINS("t_end = 2") && CONTAINS("t0 = 2"));
}

TEST_CASE("errors: width_tol <= 0", "[core]") {
    REQUIRE_THROWS_AS(sectan::solve(y2, one, 0.0, 1.0, 1.0, tol(0.0)), sectan::invalid_argument);
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, 0.0, 1.0, 1.0, tol(0.0)), CONTAINS("options.width_tol = 0"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, 0.0, 1.0, 1.0, tol(-1e-3)), CONTAINS("options.width_tol = -0.001"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, 0.0, 1.0, 1.0, tol(nan_v)), CONTAINS("options.width_tol = nan"));
    sectan::options both = tol(1e-3);
    both.edges = {1.0, 2.0};
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, 0.0, 1.0, 1.0, both), CONTAINS("width_tol") && CONTAINS("edges"));
}

TEST_CASE("errors: a width_tol below what float resolves is refused, naming it; double solves", "[core]") {
    // The default width_tol 1e-6 is under float's finest strip at y ~ 1 (~4.6e-5: the rounding
    // margins of a cell's lines); shrinking the cell to nothing used to end in a curvature_error
    // on [1, 1]. 1e-4 solves its first pass but its refinement needs strips of 2.25e-5.
    const sectan::power_law<float> y2f{1.0f, 2.0f};
    const sf::piecewise_constant<float> ff{{0.0f, 5.0f}, {1.0f, 2.0f}};
    for (const float y0 : {1.0f, 0.9f}) {
        INFO("y0 = " << y0);
        REQUIRE_THROWS_AS(sectan::solve(y2f, ff, 0.0f, y0, 10.0f), sectan::invalid_argument);
        REQUIRE_THROWS_WITH(sectan::solve(y2f, ff, 0.0f, y0, 10.0f),
                            CONTAINS("options.width_tol = 9.9999999999999995e-07 is too small for float at y = ") && CONTAINS("width_tol must exceed"));
    }
    REQUIRE_THROWS_WITH(sectan::solve(y2f, ff, 0.0f, 1.0f, 10.0f, tol(1e-4)), // ~3 s: float's first pass at 1e-4 is slow
                        CONTAINS("options.width_tol = 0.0001 is too small for float") && CONTAINS("refinement k = 1)"));
    REQUIRE_THROWS_WITH(sectan::solve(y2f, ff, 0.0f, 1.0f, 10.0f), CONTAINS("at y = 1: its cells need strips of 8.99") &&
                                                                       CONTAINS("refinement k = 0) but none there is narrower than 4.5"));
    // The double counterpart meets the default; float at 1e-3 brackets the same solution.
    const sf::piecewise_constant<double> fd{{0.0, 5.0}, {1.0, 2.0}};
    for (const double y0 : {1.0, 0.9}) {
        const auto d = sectan::solve(y2, fd, 0.0, y0, 10.0);
        CHECK(d.max_width() <= 1e-6);
        const auto f = sectan::solve(y2f, ff, 0.0f, float(y0), 10.0f, tol(1e-3));
        CHECK(f.max_width() <= 1e-3f);
        for (int k = 0; k <= 100; ++k) {
            const float t = 0.1f * float(k);
            INFO("y0 = " << y0 << ", t = " << t);
            CHECK(double(f.lower(t)) <= d.upper(double(t)));
            CHECK(double(f.upper(t)) >= d.lower(double(t)));
            CHECK(d.lower(double(t)) <= d.upper(double(t)));
        }
    }
}

TEST_CASE("errors: edges not strictly increasing", "[core]") {
    REQUIRE_THROWS_AS(sectan::solve(y2, one, 0.0, 1.0, 1.0, edges({1.0, 2.0, 2.0})), sectan::invalid_argument);
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, 0.0, 1.0, 1.0, edges({1.0, 2.0, 2.0})), CONTAINS("edges[2] = 2") && CONTAINS("edges[1] = 2"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, 0.0, 1.0, 1.0, edges({3.0, 1.0})), CONTAINS("edges[1] = 1") && CONTAINS("edges[0] = 3"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, one, 0.0, 1.0, 1.0, edges({1.0})), CONTAINS("at least two edges"));
    // The same rule for the times of a piecewise forcing.
    REQUIRE_THROWS_WITH(sectan::solve(y2, sf::piecewise_constant<double>{{0.0, 1.0, 1.0}, {1.0, 2.0, 3.0}}, 0.0, 1.0, 1.0),
                        CONTAINS("times[2] = 1") && CONTAINS("strictly increasing"));
    REQUIRE_THROWS_WITH(sectan::solve(y2, sf::piecewise_constant<double>{{0.0, 1.0}, {1.0, 2.0, 3.0}}, 0.0, 1.0, 1.0),
                        CONTAINS("2 entries") && CONTAINS("3"));
}

TEST_CASE("errors: a forcing returning NaN/inf reports the t", "[core]") {
    SECTION("plain callable, non-finite from t = 2 on") {
        auto f = [](double t) { return t < 2 ? 1.0 : nan_v; };
        REQUIRE_THROWS_AS(sectan::solve(y2, f, 0.0, 1.0, 4.0, tol(1e-3)), sectan::forcing_error);
        try {
            (void)sectan::solve(y2, f, 0.0, 1.0, 4.0, tol(1e-3));
        } catch (const sectan::forcing_error& e) {
            const std::string what = e.what();
            INFO(what);
            CHECK(what.find("nan") != std::string::npos);
            const double t = reported_t(what);
            CHECK(t >= 2.0);
            CHECK(t <= 4.0);
        }
    }
    SECTION("plain callable, inf at t0") {
        auto f = [](double) { return inf; };
        REQUIRE_THROWS_AS(sectan::solve(y2, f, 0.5, 1.0, 4.0, tol(1e-3)), sectan::forcing_error);
        REQUIRE_THROWS_WITH(sectan::solve(y2, f, 0.5, 1.0, 4.0, tol(1e-3)), CONTAINS("inf") && CONTAINS("t = 0.5"));
    }
    SECTION("a forcing model that returns NaN from t = 2 on") {
        static_assert(sectan::ForcingModel<failing_model<false>>);
        REQUIRE_THROWS_AS(sectan::solve(y2, failing_model<false>{}, 0.0, 1.0, 4.0, tol(1e-3)), sectan::forcing_error);
        REQUIRE_THROWS_WITH(sectan::solve(y2, failing_model<false>{}, 0.0, 1.0, 4.0, tol(1e-3)), CONTAINS("t = 2"));
    }
}

// Regression (BUG 6, fixed): a NaN enclosure from range_on() is not
// detected; the engine reports "no progress ... the switching logic is stuck" (solver_error).
TEST_CASE("regression BUG 6: a forcing model whose enclosure is NaN is a forcing_error naming t", "[core][bug]") {
    REQUIRE_THROWS_AS(sectan::solve(y2, failing_model<true>{}, 0.0, 1.0, 4.0, tol(1e-3)), sectan::forcing_error);
    REQUIRE_THROWS_WITH(sectan::solve(y2, failing_model<true>{}, 0.0, 1.0, 4.0, tol(1e-3)), CONTAINS("t = "));
}

TEST_CASE("errors: finite-time blow-up", "[core]") {
    // y' = 1 + y^2, y(0) = 1: y = tan(t + pi/4) blows up at t = pi/4.
    REQUIRE_THROWS_AS(sectan::solve(sectan::power_law{-1.0, 2.0}, one, 0.0, 1.0, 2.0, tol(1e-3)), sectan::blow_up_error);
    REQUIRE_THROWS_WITH(sectan::solve(sectan::power_law{-1.0, 2.0}, one, 0.0, 1.0, 2.0, tol(1e-3)), CONTAINS("blow-up"));
    REQUIRE_THROWS_AS(sectan::solve(sectan::power_law{-1.0, 2.0}, one, 0.0, 1.0, 2.0, edges({0.0, 0.5})), sectan::blow_up_error);
    // Before the blow-up time it solves fine and brackets tan(t + pi/4).
    const auto sol = sectan::solve(sectan::power_law{-1.0, 2.0}, one, 0.0, 1.0, 0.5, tol(1e-3));
    for (double t = 0; t <= 0.5; t += 0.01) {
        CHECK(sol.lower(t) <= std::tan(t + std::atan(1.0)));
        CHECK(std::tan(t + std::atan(1.0)) <= sol.upper(t));
    }
}

TEST_CASE("errors: a user resistance whose curvature cannot be bracketed", "[core]") {
    static_assert(sectan::Resistance<wavy>);
    REQUIRE_THROWS_AS(sectan::solve(wavy{}, one, 0.0, 1.0, 1.0, tol(1e-3)), sectan::curvature_error);
    REQUIRE_THROWS_WITH(sectan::solve(wavy{}, one, 0.0, 1.0, 1.0, tol(1e-3)),
                        CONTAINS("mixed curvature") && CONTAINS("split_points") && CONTAINS("second_derivative_bound"));
    REQUIRE_THROWS_AS(sectan::solve(wavy{}, one, 0.0, 1.0, 1.0, edges({0.0, 2.0})), sectan::curvature_error);
    // The bracket of one interval says the same, and names the interval.
    REQUIRE_THROWS_AS(sectan::bracket<double>(wavy{}, 0.0, 2.0), sectan::curvature_error);
    REQUIRE_THROWS_WITH(sectan::bracket<double>(wavy{}, 0.0, 2.0), CONTAINS("[0, 2]"));
    REQUIRE_THROWS_WITH(sectan::bracket<double>(sectan::signed_power_law{1.0, 2.0}, -1.0, 1.0), CONTAINS("[-1, 1]"));
    REQUIRE_THROWS_WITH(sectan::secant<double>(y2, 2.0, 1.0), CONTAINS("[2, 1]"));
}

TEST_CASE("errors: a forcing that drives a non-integer-l solution below 0 is a domain_error", "[core]") {
    // y' = -1 - y^1.5, y(0) = 1 reaches 0 before t = 1, where F = -1 < R(0) = 0.
    REQUIRE_THROWS_AS(sectan::solve(sectan::power_law{1.0, 1.5}, sf::constant{-1.0}, 0.0, 1.0, 3.0, tol(1e-3)), sectan::domain_error);
    try {
        (void)sectan::solve(sectan::power_law{1.0, 1.5}, sf::constant{-1.0}, 0.0, 1.0, 3.0, tol(1e-3));
    } catch (const sectan::domain_error& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find("y >= 0") != std::string::npos);
        const double t = reported_t(what);
        CHECK(t > 0.3);
        CHECK(t < 1.0);
    }
    // The same forcing is fine astern.
    REQUIRE_NOTHROW(sectan::solve(sectan::signed_power_law{1.0, 1.5}, sf::constant{-1.0}, 0.0, 1.0, 3.0, tol(1e-3)));
}

TEST_CASE("errors: the hierarchy: every error is a sectan::error and one standard exception", "[core]") {
    REQUIRE_THROWS_AS(sectan::solve(y2, one, 0.0, 1.0, 0.0), sectan::error);
    REQUIRE_THROWS_AS(sectan::solve(y2, one, 0.0, 1.0, 0.0), std::invalid_argument);
    REQUIRE_THROWS_AS(sectan::solve(sectan::power_law{-1.0, 2.0}, one, 0.0, 1.0, 2.0, tol(1e-3)), std::runtime_error);
    REQUIRE_THROWS_AS(sectan::solve(wavy{}, one, 0.0, 1.0, 1.0, tol(1e-3)), std::invalid_argument);
    const auto sol = sectan::solve(y2, one, 0.0, 1.0, 1.0, tol(1e-3));
    REQUIRE_THROWS_AS(sol.lower(1.5), sectan::invalid_argument);
    REQUIRE_THROWS_WITH(sol.upper(-1.0), CONTAINS("t = -1") && CONTAINS("[0, 1]"));
    sectan::options few = tol(1e-6);
    few.max_intervals = 5;
    REQUIRE_THROWS_WITH(sectan::solve(y2, sf::polynomial<double>{{1.0, 0.0, 1.0}}, 0.0, 4.0, 4.0, few), CONTAINS("5 sub-intervals"));
}
