// The engine: adaptive mode meets width_tol, the bracket holds the analytic solution, vectorised
// evaluation equals scalar evaluation, long double works, and the structure of a solution
// (segments, switches, intervals) is consistent.
#include "example1.hpp"
#include "sectan_catch.hpp"
#include "two_orders.hpp"

#include <sectan/sectan.hpp>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>
#include <vector>

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

sectan::options tol(double t) {
    sectan::options o;
    o.width_tol = t;
    return o;
}

long double exact_ld(long double t) {
    return t + 4.0L * std::exp(-t * t) / (1.0L + 2.0L * std::sqrt(std::numbers::pi_v<long double>) * std::erf(t));
}

} // namespace

TEST_CASE("adaptive mode: width <= width_tol and the analytic solution inside, width_tol in {1e-2, 1e-4, 1e-6}", "[core]") {
    const double width_tol = GENERATE(1e-2, 1e-4, 1e-6);
    INFO("width_tol = " << width_tol);
    const sectan::power_law r{1.0, 2.0};
    auto check = [&](const auto& sol) {
        CHECK(sol.max_width() <= width_tol);
        double sampled = 0;
        for (int i = 0; i <= 20000; ++i) {
            const double t = 4.0 * i / 20000;
            const double lo = sol.lower(t), hi = sol.upper(t), ex = example1::exact(t);
            sampled = std::max(sampled, hi - lo);
            if (!(lo <= ex && ex <= hi)) FAIL("exact solution outside at t = " << t << ": " << lo << " " << ex << " " << hi);
        }
        CHECK(sampled <= width_tol);
        CHECK(sampled <= sol.max_width());
        // Adaptivity: the bracket is not wastefully tight (within a factor 20 of the request).
        CHECK(sampled >= width_tol / 20);
    };
    SECTION("closed-form polynomial forcing") {
        check(sectan::solve(r, sectan::forcing::polynomial<double>{{1.0, 0.0, 1.0}}, 0.0, 4.0, 4.0, tol(width_tol)));
    }
    SECTION("the README lambda (resampled with an error band)") {
        check(sectan::solve(r, [](double t) { return t * t + 1; }, 0.0, 4.0, 4.0, tol(width_tol)));
    }
}

TEST_CASE("adaptive mode: cells scale like h^2 (THEORY item 4): 100x tighter tolerance, ~10x more cells", "[core]") {
    const sectan::power_law r{1.0, 2.0};
    const sectan::forcing::polynomial<double> f{{1.0, 0.0, 1.0}};
    const auto a = sectan::solve(r, f, 0.0, 4.0, 4.0, tol(1e-3));
    const auto b = sectan::solve(r, f, 0.0, 4.0, 4.0, tol(1e-5));
    const double ratio = double(b.intervals().size()) / double(a.intervals().size());
    CHECK(ratio > 5);
    CHECK(ratio < 20);
}

TEST_CASE("vectorised evaluation with Eigen arrays equals scalar evaluation", "[core]") {
    const auto sol = sectan::solve(sectan::power_law{1.0, 2.0}, sectan::forcing::polynomial<double>{{1.0, 0.0, 1.0}}, 0.0, 4.0, 4.0, tol(1e-4));
    const Eigen::ArrayXd ts = Eigen::ArrayXd::LinSpaced(5001, 0.0, 4.0);
    const Eigen::ArrayXd lo = sol.lower(ts), hi = sol.upper(ts), mid = sol.mid(ts), w = sol.width(ts);
    REQUIRE(lo.size() == ts.size());
    for (Eigen::Index i = 0; i < ts.size(); ++i) {
        REQUIRE(lo(i) == sol.lower(ts(i)));
        REQUIRE(hi(i) == sol.upper(ts(i)));
        REQUIRE(mid(i) == sol.mid(ts(i)));
        REQUIRE(w(i) == sol.width(ts(i)));
    }
    // Unsorted input, repeated times, a fixed-size array and an expression.
    Eigen::Array<double, 6, 1> odd;
    odd << 3.9, 0.1, 2.0, 2.0, 0.0, 4.0;
    const Eigen::ArrayXd lo_odd = sol.lower(odd);
    for (Eigen::Index i = 0; i < odd.size(); ++i) CHECK(lo_odd(i) == sol.lower(odd(i)));
    const Eigen::ArrayXd up_expr = sol.upper(ts * 0.5);
    for (Eigen::Index i = 0; i < ts.size(); i += 97) CHECK(up_expr(i) == sol.upper(ts(i) * 0.5));
    // Times outside [t0, t_end] are rejected by both.
    Eigen::ArrayXd bad(2);
    bad << 1.0, 4.5;
    CHECK_THROWS_AS(sol.lower(bad), sectan::invalid_argument);
    CHECK_THROWS_AS(sol.lower(-0.1), sectan::invalid_argument);
}

TEST_CASE("long double: a solve with T = long double works and agrees with double", "[core]") {
    using ld = long double;
    sectan::options o;
    o.width_tol = 1e-6;
    const auto sl = sectan::solve(sectan::power_law<ld>{1.0L, 2.0L}, sectan::forcing::polynomial<ld>{{1.0L, 0.0L, 1.0L}}, 0.0L, 4.0L, 4.0L, o);
    const auto sd = sectan::solve(sectan::power_law{1.0, 2.0}, sectan::forcing::polynomial<double>{{1.0, 0.0, 1.0}}, 0.0, 4.0, 4.0, o);
    static_assert(std::is_same_v<decltype(sl.lower(1.0L)), ld>);
    CHECK(sl.max_width() <= 1e-6L);
    for (int i = 0; i <= 400; ++i) {
        const ld t = 4.0L * i / 400;
        const ld ex = exact_ld(t);
        REQUIRE(sl.lower(t) <= ex);
        REQUIRE(ex <= sl.upper(t));
        // Both bracket the same solution within 1e-6.
        CHECK(std::abs(double(sl.mid(t)) - sd.mid(double(t))) <= 1e-6);
    }
    // Explicit edges: the paper's switching times again, in long double.
    sectan::options e;
    e.edges = {1.2, 2.0, 4.0};
    const auto se = sectan::solve(sectan::power_law<ld>{1.0L, 2.0L}, sectan::forcing::polynomial<ld>{{1.0L, 0.0L, 1.0L}}, 0.0L, 4.0L, 4.0L, e);
    std::vector<ld> lower_switches;
    for (const auto& ev : se.switches())
        if (ev.which == sectan::bound::lower && ev.kind == sectan::event_kind::crossing) lower_switches.push_back(ev.t);
    REQUIRE(lower_switches.size() == 2);
    CHECK(std::abs(lower_switches[0] - 0.269769L) < 1e-5L);
    CHECK(std::abs(lower_switches[1] - 2.012906L) < 1e-5L);
    CHECK(std::abs(se.width(0.5L) - 0.1106L) < 1e-4L);
    // A plain long double lambda is resampled too.
    const auto sf = sectan::solve(sectan::power_law<ld>{1.0L, 2.0L}, [](ld t) { return t * t + 1; }, 0.0L, 4.0L, 4.0L, o);
    for (int i = 0; i <= 40; ++i) {
        const ld t = 0.1L * i;
        CHECK(sf.lower(t) <= exact_ld(t));
        CHECK(exact_ld(t) <= sf.upper(t));
    }
}

TEST_CASE("solution structure: segments tile [t0, t_end], events match segment boundaries, intervals are ordered", "[core]") {
    const auto sol = sectan::solve(sectan::power_law{1.0, 2.0}, sectan::forcing::polynomial<double>{{1.0, 0.0, 1.0}}, 0.0, 4.0, 4.0, tol(1e-3));
    CHECK(sol.t0() == 0.0);
    CHECK(sol.t_end() == 4.0);
    for (auto b : {sectan::bound::lower, sectan::bound::upper}) {
        const auto& segs = sol.segments(b);
        REQUIRE(!segs.empty());
        CHECK(segs.front().t_start == 0.0);
        CHECK(segs.front().y_start == 4.0);
        CHECK(segs.back().t_end == 4.0);
        for (std::size_t i = 1; i < segs.size(); ++i) {
            CHECK(segs[i].t_start == segs[i - 1].t_end);
            CHECK(segs[i].t_start < segs[i].t_end);
        }
        for (const auto& s : segs) {
            if (s.kind != sectan::motion::moving) continue;
            CHECK(s.lo < s.hi);
            // The segment's value stays near its own sub-interval (within the switching hysteresis).
            for (int k = 0; k <= 8; ++k) {
                const double t = s.t_start + (s.t_end - s.t_start) * k / 8;
                const double y = b == sectan::bound::lower ? sol.lower(std::min(t, 4.0)) : sol.upper(std::min(t, 4.0));
                if (k < 8) {
                    CHECK(y >= s.lo - 1e-6);
                    CHECK(y <= s.hi + 1e-6);
                }
            }
        }
    }
    double t_prev = 0;
    for (const auto& e : sol.switches()) {
        CHECK(e.t >= t_prev);
        t_prev = e.t;
        CHECK_THAT(e.y, WithinAbs(e.edge, 1e-6));
    }
    const auto& cells = sol.intervals();
    REQUIRE(cells.size() >= 2);
    for (std::size_t i = 1; i < cells.size(); ++i) CHECK(cells[i].lo == cells[i - 1].hi);
    for (const auto& c : cells) {
        CHECK(c.kind == sectan::curvature::convex);
        for (int k = 0; k <= 4; ++k) {
            const double y = c.lo + (c.hi - c.lo) * k / 4;
            CHECK(c.slope * y + c.intercept_above >= y * y);
            CHECK(c.slope * y + c.intercept_below <= y * y);
        }
    }
}

TEST_CASE("explicit edges: a partition that is refined gives a tighter bracket", "[core]") {
    const sectan::power_law r{1.0, 2.0};
    const sectan::forcing::polynomial<double> f{{1.0, 0.0, 1.0}};
    sectan::options coarse, fine;
    coarse.edges = {1.0, 4.0};
    fine.edges = {1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0};
    const auto a = sectan::solve(r, f, 0.0, 4.0, 4.0, coarse);
    const auto b = sectan::solve(r, f, 0.0, 4.0, 4.0, fine);
    CHECK(b.max_width() < a.max_width() / 4);
    for (double t = 0.25; t <= 4.0; t += 0.25) CHECK(b.width(t) <= a.width(t) + 1e-12);
}

TEST_CASE("a ship going astern: signed_power_law splits at 0 and brackets through the reversal", "[core]") {
    // y' = -2 - y|y|, y(0) = 1 (closed form: tan down to 0, then -sqrt2 tanh).
    const double s = std::sqrt(2.0), ts = std::atan(1 / s) / s;
    auto ex = [=](double t) { return t <= ts ? s * std::tan(std::atan(1 / s) - s * t) : -s * std::tanh(s * (t - ts)); };
    const auto sol = sectan::solve(sectan::signed_power_law{1.0, 2.0}, sectan::forcing::constant{-2.0}, 0.0, 1.0, 3.0, tol(1e-4));
    bool has_zero_edge = false;
    for (const auto& c : sol.intervals()) {
        has_zero_edge = has_zero_edge || c.lo == 0.0;
        CHECK(c.kind != sectan::curvature::mixed);
        CHECK(c.kind == (c.lo >= 0 ? sectan::curvature::convex : sectan::curvature::concave));
    }
    CHECK(has_zero_edge);
    for (double t = 0; t <= 3.0; t += 0.01) {
        CHECK(sol.lower(t) <= ex(t));
        CHECK(ex(t) <= sol.upper(t));
    }
    CHECK(sol.upper(3.0) < -1.4);
}

TEST_CASE("a user resistance with mixed curvature but split_points() and second_derivative_bound()", "[core]") {
    // R = y - 0.3 y^2 + y^3 / 2 (increasing), inflection at y = 0.2: concave below, convex above.
    struct cubic {
        double value(double y) const { return y - 0.3 * y * y + y * y * y / 2; }
        double derivative(double y) const { return 1 - 0.6 * y + 1.5 * y * y; }
        // R'' = 3 y - 0.6: decided against the split point itself, not by rounding 3 * 0.2.
        sectan::curvature curvature_on(double lo, double hi) const {
            if (lo >= 0.2) return sectan::curvature::convex;
            if (hi <= 0.2) return sectan::curvature::concave;
            return sectan::curvature::mixed;
        }
        std::vector<double> split_points() const { return {0.2}; }
    };
    static_assert(sectan::Resistance<cubic>);
    const auto sol = sectan::solve(cubic{}, sectan::forcing::constant{0.0}, 0.0, 1.0, 3.0, tol(1e-4));
    bool split_edge = false;
    for (const auto& c : sol.intervals()) split_edge = split_edge || c.lo == 0.2 || c.hi == 0.2;
    CHECK(split_edge);
    CHECK(sol.max_width() <= 1e-4);
    CHECK(sol.lower(3.0) < 0.2); // it coasted through the inflection point
}

// ---- regressions for engine bugs the property test found (BUG 1: the extended explicit grid was
// not bit-consistent, so a start on the last edge lay outside its cell and cells a few ulp wide
// appeared; BUG 2: power_sum lost the sign of R'' where a term is +inf at y = 0).

TEST_CASE("regression BUG 1: explicit edges, start exactly on the last edge moving down", "[core][bug]") {
    sectan::options o;
    o.edges = {1.7997444738921557, 3.1706762978587242, 3.8585975361311262};
    const double y0 = 3.8585975361311262;
    // y' = -y^2: y = y0 / (1 + y0 t).
    REQUIRE_NOTHROW(sectan::solve(sectan::power_law{1.0, 2.0}, sectan::forcing::constant{0.0}, 0.0, y0, 1.0, o));
    const auto sol = sectan::solve(sectan::power_law{1.0, 2.0}, sectan::forcing::constant{0.0}, 0.0, y0, 1.0, o);
    for (double t = 0; t <= 1.0; t += 0.01) {
        CHECK(sol.lower(t) <= y0 / (1 + y0 * t));
        CHECK(y0 / (1 + y0 * t) <= sol.upper(t));
    }
    // The start cell contains y0, and neighbouring cells share their edges exactly.
    const auto& cells = sol.intervals();
    CHECK(sol.segments(sectan::bound::lower).front().lo <= y0);
    for (std::size_t i = 1; i < cells.size(); ++i) CHECK(cells[i].lo == cells[i - 1].hi);
    for (const auto& c : cells) CHECK(c.hi - c.lo > 0.1);
}

TEST_CASE("regression BUG 1: explicit edges, coasting down through cells beyond the last edge", "[core][bug]") {
    sectan::options o;
    o.edges = {0.93828409134849533, 1.1746336647874183};
    const double y0 = 2.7675351778350876;
    REQUIRE_NOTHROW(sectan::solve(sectan::power_law{1.0, 2.0}, sectan::forcing::constant{0.0}, 0.0, y0, 3.0, o));
    const auto sol = sectan::solve(sectan::power_law{1.0, 2.0}, sectan::forcing::constant{0.0}, 0.0, y0, 3.0, o);
    for (const auto& c : sol.intervals()) CHECK_THAT(c.hi - c.lo, WithinRel(1.1746336647874183 - 0.93828409134849533, 1e-9));
}

TEST_CASE("regression BUG 2: power_sum with non-integer powers is convex on [0, h] (R'' -> +inf at 0)", "[core][bug]") {
    const sectan::power_sum<double> p{{1.0, 1.5}, {1.0, 2.5}};
    CHECK(p.curvature_on(0.0, 1.0) == sectan::curvature::convex);
    CHECK(p.curvature_on(0.5, 1.0) == sectan::curvature::convex);
    sectan::options e;
    e.edges = {0.5, 1.0};
    CHECK_NOTHROW(sectan::solve(p, sectan::forcing::constant{1.0}, 0.0, 0.3, 1.0, e));
    CHECK_NOTHROW(sectan::solve(p, sectan::forcing::constant{1.0}, 0.0, 0.0, 1.0, tol(1e-3)));
}

// Regression (BUG 3, fixed): a start from rest while the thrust ramps up
// from 0. F >= 0 = R(0) always, so the true solution never leaves y >= 0, but the engine reports
// a domain_error at t = 0 ("F = 0 is below R(0) = 0").
TEST_CASE("regression BUG 3: start from rest, y0 = 0, with thrust ramping up from F(0) = 0", "[core][bug]") {
    for (double l : {0.5, 1.5}) {
        INFO("l = " << l);
        const sectan::power_law r{1.0, l};
        CHECK_NOTHROW(sectan::solve(r, sectan::forcing::polynomial<double>{{0.0, 1.0}}, 0.0, 0.0, 2.0, tol(1e-3)));
        CHECK_NOTHROW(sectan::solve(r, sectan::forcing::piecewise_linear<double>{{0.0, 1.0}, {0.0, 1.0}}, 0.0, 0.0, 2.0, tol(1e-3)));
        CHECK_NOTHROW(sectan::solve(r, [](double t) { return t; }, 0.0, 0.0, 2.0, tol(1e-3)));
    }
    // Control: a small positive thrust at t = 0 works, and brackets a rising solution.
    const auto sol = sectan::solve(sectan::power_law{1.0, 1.5}, sectan::forcing::polynomial<double>{{0.001, 1.0}}, 0.0, 0.0, 2.0, tol(1e-3));
    CHECK(sol.lower(2.0) > 1.0);
}

// Regression (BUG 5, fixed): going astern -> ahead through 0 with l < 1
// (R' unbounded at 0): the cells next to 0 get a padding of ~1e-17 and the crossing time cannot
// be located that finely ("cannot locate the time the upper bound crosses y = 1.35e-17").
TEST_CASE("regression BUG 5: signed_power_law with l < 1 accelerating through 0 from astern", "[core][bug]") {
    const sectan::signed_power_law r{2.5985651927099176, 0.67085037021151361};
    const sectan::forcing::constant f{1.8490416144707735};
    REQUIRE_NOTHROW(sectan::solve(r, f, 0.0, -1.6490413872993746, 3.6428576838065796, tol(1e-5)));
    const auto sol = sectan::solve(r, f, 0.0, -1.6490413872993746, 3.6428576838065796, tol(1e-5));
    // The equilibrium R(y) = F: y* = (F / d)^(1/l) > 0; the solution approaches it from below.
    const double y_star = std::pow(1.8490416144707735 / 2.5985651927099176, 1 / 0.67085037021151361);
    CHECK(sol.lower(3.6) <= y_star);
    CHECK(sol.upper(3.6) >= sol.lower(3.6));
    CHECK(sol.upper(3.6) > 0.9 * y_star);
}

TEST_CASE("constant forcing: the closed-form crossing times equal the general search's and the analytic ones", "[core]") {
    // Under constant forcing a bound y' = g - a y moves monotonically to g/a, so the engine takes
    // its crossing time from log1p in closed form; forcing::linear with slope 0 is the same forcing
    // without piece_value(), which goes through the general Newton-and-enclosure search.
    const sectan::power_law r{2.6e4 / 6e7, 2.0}; // the ship of the benchmarks, unit mass
    const double thrust = 1.6e6 / 6e7;
    const auto closed = sectan::solve(r, sectan::forcing::constant<double>{thrust}, 0.0, 0.0, 1800.0, tol(1e-4));
    const auto general = sectan::solve(r, sectan::forcing::linear<double>{thrust, 0.0}, 0.0, 0.0, 1800.0, tol(1e-4));
    REQUIRE(closed.switches().size() == general.switches().size());
    REQUIRE(closed.switches().size() > 20);
    for (std::size_t i = 0; i < closed.switches().size(); ++i) {
        const auto& c = closed.switches()[i];
        const auto& g = general.switches()[i];
        INFO("switch " << i << " at t = " << c.t);
        CHECK(c.which == g.which);
        CHECK(c.to_cell == g.to_cell);
        CHECK_THAT(c.t, WithinAbs(g.t, 1e-9 * (1 + std::abs(g.t))));
    }
    // Each moving segment ends where its own linear ODE reaches the level it crossed:
    // t = t_s + log((y_s - y_eq) / (y_e - y_eq)) / a with y_eq = (F - intercept) / a.
    for (const auto b : {sectan::bound::lower, sectan::bound::upper}) {
        const auto& segs = closed.segments(b);
        for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
            const auto& s = segs[i];
            if (s.kind != sectan::motion::moving || !(s.y_end > s.y_start) || !(s.slope > 0)) continue; // a = 0: y is linear in t
            const double y_eq = (thrust - s.intercept) / s.slope;
            const double t = s.t_start + std::log((s.y_start - y_eq) / (s.y_end - y_eq)) / s.slope;
            INFO("segment " << i << " [" << s.t_start << ", " << s.t_end << "]");
            CHECK_THAT(s.t_end, WithinAbs(t, 1e-6 * (s.t_end - s.t_start) + 1e-9));
        }
    }
    CHECK(closed.max_width() <= 1e-4);
    CHECK_THAT(closed.max_width(), WithinRel(general.max_width(), 1e-6));
}

TEST_CASE("times within a few ulps outside [t0, t_end] are taken as that end; farther ones are refused", "[core]") {
    // An end time computed another way: T * 200 / 200.0 is one ulp past t_end = 0.7 * 3.
    const double t_end = 0.7 * 3;
    const double t_past = t_end * 200 / 200.0 == t_end ? std::nextafter(t_end, 10.0) : t_end * 200 / 200.0;
    REQUIRE(t_past > t_end);
    const auto sol = sectan::solve(sectan::power_law{1.0, 2.0}, [](double t) { return t * t + 1; }, 0.1, 4.0, t_end, tol(1e-3));
    CHECK(sol.lower(t_past) == sol.lower(t_end));
    CHECK(sol.upper(t_past) == sol.upper(t_end));
    const double t_before = std::nextafter(std::nextafter(0.1, 0.0), 0.0); // two ulps before t0
    CHECK(sol.lower(t_before) == sol.lower(0.1));
    CHECK(sol.upper(t_before) == sol.upper(0.1));
    // Arrays: the clamped times alone, the rest walked as before.
    Eigen::ArrayXd ts(4);
    ts << t_before, 1.0, 2.0, t_past;
    const Eigen::ArrayXd lo = sol.lower(ts), hi = sol.upper(ts);
    CHECK(lo(0) == sol.lower(0.1));
    CHECK(lo(1) == sol.lower(1.0));
    CHECK(hi(2) == sol.upper(2.0));
    CHECK(hi(3) == sol.upper(t_end));
    // end_slack() is the limit: 4 ulps of the larger end.
    CHECK(sol.end_slack() == 4 * std::numeric_limits<double>::epsilon() * t_end);
    const double far = t_end + 2 * sol.end_slack();
    CHECK_THROWS_AS(sol.lower(far), sectan::invalid_argument);
    CHECK_THROWS_WITH(sol.upper(0.1 - 1e-9), SECTAN_CATCH_CONTAINS("is outside the solved interval"));
    Eigen::ArrayXd bad(2);
    bad << 1.0, far;
    CHECK_THROWS_AS(sol.lower(bad), sectan::invalid_argument);
}

TEST_CASE("solution parts: from_parts(parts()) evaluates to the same bits, a resampled callable too", "[core]") {
    const sectan::power_law<double> r{1.0, 2.0};
    const auto check = [](const auto& sol) {
        using S = std::decay_t<decltype(sol)>;
        const S back = S::from_parts(sol.parts());
        CHECK(back.max_width() == sol.max_width());
        CHECK(back.switches().size() == sol.switches().size());
        CHECK(back.intervals().size() == sol.intervals().size());
        const Eigen::ArrayXd ts = Eigen::ArrayXd::LinSpaced(997, sol.t0(), sol.t_end());
        for (Eigen::Index i = 0; i < ts.size(); ++i) {
            REQUIRE(back.lower(ts(i)) == sol.lower(ts(i)));
            REQUIRE(back.upper(ts(i)) == sol.upper(ts(i)));
        }
        CHECK((back.lower(ts) == sol.lower(ts)).all());
        CHECK((back.upper(ts) == sol.upper(ts)).all());
    };
    check(sectan::solve(r, sectan::forcing::polynomial<double>{{1.0, 0.0, 1.0}}, 0.0, 4.0, 4.0, tol(1e-3)));
    check(sectan::solve(r, sectan::forcing::piecewise_constant<double>{{0.0, 1.0, 2.5}, {3.0, 0.2, 2.0}}, 0.0, 1.0, 4.0, tol(1e-4)));
    // A callable is resampled: the solution keeps the panels, not the callable.
    const auto sampled = sectan::solve(r, [](double t) { return 1.0 + std::sin(3.0 * t); }, 0.0, 0.5, 4.0, tol(1e-3));
    check(sampled);
    const auto& f = sampled.forcing();
    const sectan::forcing::sampled<double> again(f.panel_data(), f.t_end());
    for (double t : {0.0, 0.3, 1.7, 3.999, 4.0}) CHECK(again(t) == f(t));
}

TEST_CASE("solution parts: broken parts get a clear error", "[core]") {
    const auto sol = sectan::solve(sectan::power_law<double>{1.0, 2.0}, sectan::forcing::constant<double>{2.0}, 0.0, 0.5, 4.0, tol(1e-3));
    using S = std::decay_t<decltype(sol)>;
    auto p = sol.parts();
    REQUIRE(p.lower.size() > 1);
    p.lower[1].t_start += 1e-3;
    CHECK_THROWS_WITH(S::from_parts(p), SECTAN_CATCH_CONTAINS("lower segment 1"));
    p = sol.parts();
    p.upper.back().t_end = 3.0;
    CHECK_THROWS_WITH(S::from_parts(p), SECTAN_CATCH_CONTAINS("upper segment"));
    p = sol.parts();
    p.upper.clear();
    CHECK_THROWS_WITH(S::from_parts(p), SECTAN_CATCH_CONTAINS("no upper segments"));
    p = sol.parts();
    p.max_width = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(S::from_parts(p), SECTAN_CATCH_CONTAINS("max_width = nan"));
    CHECK_THROWS_WITH(sectan::forcing::sampled<double>({}, 1.0), SECTAN_CATCH_CONTAINS("no panels"));
}

TEST_CASE("adaptive cells: the same whatever order they are built in, and sized to the strip target", "[core]") {
    // Cells grown from the seat's both sides in opposite orders are the same cells; each one's
    // strip is within the target (0.9 width_tol) and, away from the domain's end, uses >= 0.9 of
    // it (grow_from solves strip(h) = 0.95 target), so no cell is narrower than it needs to be.
    for (const double l : {2.0, 2.2, 3.0}) {
        sectan::options o;
        o.width_tol = 1e-4;
        const sectan::power_law r{0.4, l};
        auto [a, b] = engines_grown_both_ways(r, o, false);
        REQUIRE(a.cells().size() == b.cells().size());
        const double target = 0.9 * 1e-4;
        double least = 1.0;
        for (std::size_t i = 0; i < a.cells().size(); ++i) {
            const auto &x = a.cells().cells()[i], &y = b.cells().cells()[i];
            INFO("l = " << l << ", cell [" << x.lo << ", " << x.hi << "]");
            CHECK(x.lo == y.lo);
            CHECK(x.hi == y.hi);
            CHECK(x.above == y.above);
            CHECK(x.below == y.below);
            const double used = x.strip(100.0) / target;
            CHECK(used <= 1.0);
            // The seat's cell (width_at: halving/doubling) and the one at the domain's end are not grow_from's.
            if (x.lo > 0.0 && !(x.lo <= 3.0 && x.hi >= 3.0)) least = std::min(least, used);
        }
        INFO("l = " << l);
        CHECK(least >= 0.9);
    }
}

TEST_CASE("widened line: valid on an overshoot beyond the padded cell, refused across a curvature change", "[core]") {
    // engine/widen.hpp: the line of a cell, moved by the allowance / i0, must keep its inequality
    // with R wherever the flow went; checked at many points of the covered range.
    const sectan::signed_power_law r{1.2947471473038412, 0.89029289687207447}; // concave for y > 0
    const auto c = sectan::detail::make_cell(r, 2e-5, 5e-5, -std::numeric_limits<double>::infinity(), 2.6e-4);
    const double pad = c.pad_hi, dt = 0.01;
    for (const double over : {0.5, 1.0, 3.0}) {
        const sectan::range<double> reach{c.lo, c.padded_hi() + over * pad};
        for (const auto side : {sectan::bound::lower, sectan::bound::upper}) {
            const double a = sectan::detail::widened_allowance(r, c, side, reach, dt);
            REQUIRE(a >= 0.0);
            const double delta = a / sectan::detail::decay_and_integral(c.slope, dt).i0;
            int violations = 0;
            for (int i = 0; i <= 1000; ++i) {
                const double y = reach.lo + (reach.hi + a - reach.lo) * i / 1000.0;
                const double line = c.slope * y + c.intercept(side), ry = r.value(y);
                violations += side == sectan::bound::lower ? line + delta < ry : line - delta > ry;
            }
            INFO("overshoot " << over << " pad, side " << (side == sectan::bound::lower ? "lower" : "upper") << ", delta " << delta);
            CHECK(violations == 0);
        }
    }
    // Inside the padded cell nothing is added.
    CHECK(sectan::detail::widened_allowance(r, c, sectan::bound::lower, {c.lo, c.padded_hi()}, dt) == 0.0);
    // An overshoot below a cell just above the split point 0 reaches the other curvature (mixed
    // on the extension): refused (NaN), the engine then keeps its old refusal.
    const auto z = sectan::detail::make_cell(r, 1e-14, 5e-5, -std::numeric_limits<double>::infinity(), 2.6e-4);
    REQUIRE(z.padded_lo() > 0.0);
    CHECK(std::isnan(sectan::detail::widened_allowance(r, z, sectan::bound::upper, {-1e-15, z.hi}, dt)));
}
