// Hand-built containment cases, and every reproducer the campaign has found (kept for good).
#include "containment_check.hpp"
#include "cvode_test_problems.hpp"
#include "sectan_catch.hpp"

#include <sectan/cvode.hpp>
#include <sectan/sectan.hpp>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace {

std::vector<double> grid(double a, double b, int n) {
    std::vector<double> t(n);
    for (int i = 0; i < n; ++i) t[i] = a + (b - a) * i / (n - 1);
    return t;
}

// Checks the bracket against the CVODE reference (with its error estimate) at `times`.
template <class R, class F>
void require_contained(const R& r, const F& f, double t0, double y0, const std::vector<double>& times,
                       const sectan::options& o) {
    sectan::cvode::options co = containment::reference_options();
    const auto ref = sectan::cvode::reference(r, f, t0, y0, times, co);
    const auto sol = sectan::solve(r, f, t0, y0, times.back(), o);
    for (std::size_t i = 0; i < times.size(); ++i) {
        INFO("t = " << times[i] << ": lower = " << sol.lower(times[i]) << ", reference = " << ref.values[i]
                    << ", upper = " << sol.upper(times[i]) << ", eps = " << ref.error_bound[i]);
        CHECK(sol.lower(times[i]) - ref.error_bound[i] <= ref.values[i]);
        CHECK(ref.values[i] <= sol.upper(times[i]) + ref.error_bound[i]);
    }
}

} // namespace

TEST_CASE("the paper's Example 1 with edges {1.2, 2, 4} brackets the reference", "[cvode][property]") {
    sectan::options o;
    o.edges = {1.2, 2.0, 4.0};
    const auto times = grid(0.0, 4.0, 401);
    require_contained(sectan::power_law{1.0, 2.0}, [](double t) { return t * t + 1; }, 0.0, 4.0, times, o);
    // and the reference agrees with the analytic solution within its own estimate
    sectan::cvode::options co = containment::reference_options();
    const auto ref = sectan::cvode::reference(sectan::power_law{1.0, 2.0}, [](double t) { return t * t + 1; }, 0.0, 4.0,
                                              times, co);
    for (std::size_t i = 0; i < times.size(); ++i)
        CHECK(std::abs(ref.values[i] - sectan_test::example1_exact(times[i])) <= ref.error_bound[i]);
}

TEST_CASE("the engine-order ship run brackets the reference in adaptive mode", "[cvode][property]") {
    const sectan_test::ship_run ship;
    std::vector<double> per_mass;
    for (const double T : ship.thrust) per_mass.push_back(T / ship.mass);
    const sectan::forcing::piecewise_constant<double> thrust{ship.order_times, per_mass};
    for (const double tol : {1e-2, 1e-4}) {
        sectan::options o;
        o.width_tol = tol;
        require_contained(sectan::power_law{ship.d / ship.mass, 2.0}, thrust, 0.0, ship.u0, grid(0.0, 3600.0, 721), o);
    }
}

TEST_CASE("campaign problems replayed by seed and index", "[cvode][property]") {
    // One problem of each adversarial family from the default seed (indices found by scanning the
    // generator), plus every problem a campaign run has reported (4439: refused, width_tol not
    // reached; 191811 ... 369332: power_sum cells a few 1e-6 wide whose rounded secant slope fell
    // outside [R'(lo), R'(hi)], "cannot find the tangent point", in the 1,000,000-problem run).
    sectan::cvode::solver cv;
    const std::uint64_t seed = 20261214;
    std::vector<std::uint64_t> indices;
    for (const char* family : {"graze", "start_on_edge", "equilibrium_on_edge", "approach_zero", "many_switches"}) {
        for (std::uint64_t i = 0; i < 1000; ++i)
            if (containment::make_problem(seed, i).family == family) {
                indices.push_back(i);
                break;
            }
    }
    REQUIRE(indices.size() == 5);
    for (const std::uint64_t i : {4439, 191811, 205418, 341059, 349137, 369332}) indices.push_back(i);
    for (const auto i : indices) {
        const auto p = containment::make_problem(seed, i);
        const auto v = containment::check(p, cv);
        INFO(containment::describe(p) << v.detail);
        CHECK(v.result == containment::status::ok);
        CHECK(v.checks == p.times.size());
    }
}

TEST_CASE("regression: crossings the bound passes in less than one rounding unit of t", "[cvode][property][regression]") {
    // Concave signed power laws near y = 0 with width_tol ~ 1e-6: the cell padding (~1e-14) is
    // smaller than what the bound moves in one ulp of t (|y'| ulp(t)), so no representable time
    // puts it within pad/4 of the level. These six were refused ("cannot locate the time the
    // lower bound crosses y = ... finely enough") until the crossing search learnt to end such a
    // segment one ulp past the level on a widened line (engine/widen.hpp).
    sectan::cvode::solver cv;
    for (const std::uint64_t i : {28342, 28584, 48684, 50321, 71593, 75327}) {
        const auto p = containment::make_problem(20261214, i);
        const auto v = containment::check(p, cv);
        INFO("problem " << i << ": " << containment::describe(p) << v.detail);
        CHECK(v.result == containment::status::ok);
        CHECK(v.checks == p.times.size());
    }
}

TEST_CASE("regression: Riccati order, crossings finer than a rounding unit of t run on the cell's lines",
          "[cvode][property][regression]") {
    // Concave signed power laws (l = 0.36 .. 0.51) under engine orders, width_tol ~ 1e-6, Riccati
    // order: the quadratic bound crosses a small cell near 0 at t ~ 9 .. 36 faster than 3 pad/8 per
    // ulp of t. The Riccati million (session 10) refused these five ("cannot locate the time the
    // lower bound crosses y = 0.000151 near t = 35.68 finely enough"); such a segment now runs on
    // the cell's lines, whose crossing search widens a line over the overshoot.
    sectan::cvode::solver cv;
    for (const std::uint64_t i : {388206, 443561, 506318, 582785, 994290}) {
        const auto p = containment::make_problem(20261214, i);
        const auto v = containment::check(p, cv, sectan::bracket_order::riccati);
        INFO("problem " << i << ": " << containment::describe(p) << v.detail);
        CHECK(v.result == containment::status::ok);
        CHECK(v.checks == p.times.size());
        CHECK(v.quadratic_segments > 0);
    }
}

TEST_CASE("regression: a convex signed power law driven through zero by a sinusoid at width_tol 2.4e-6",
          "[cvode][property][regression]") {
    // The issue-15 family (d = 4.81, l = 2.249, amplitude 1-5): 17 of 324 sinusoids of a scan
    // (amplitude 1..5, omega 0.3..4.37, phase 0, 0.9, 1.8) were refused before the widened
    // crossings, e.g. these three ("cannot locate the time the lower bound crosses y = -6.1e-15
    // near t = 9.36", "... upper bound crosses y = -8.4e-4 near t = 8.42").
    sectan::options o;
    o.width_tol = 2.4e-6;
    for (const auto& [w, ph] : {std::pair{4.37, 0.9}, std::pair{4.37, 1.8}, std::pair{4.0, 1.8}})
        require_contained(sectan::signed_power_law{4.81, 2.249}, sectan::forcing::sinusoid<double>{5.0, w, ph}, 0.0, 0.0,
                          grid(0.0, 10.0, 201), o);
}

// Reduced from campaign failures (seed 20261214). Each is a valid problem on which the engine
// must produce a bracket that contains the reference.
TEST_CASE("regression: coasting through an outermost edge with a concave signed power law",
          "[cvode][property][regression]") {
    // From problem 2338 (approach_zero): the engine asked for a tangent point on the one-ulp
    // interval [0.3, 0.3 + ulp] and threw "cannot find the tangent point".
    sectan::options o;
    o.edges = {0.1, 0.3};
    // Coasting (F = 0) reaches rest at t = 0.4^0.7 / 0.7 = 0.75 and stays there; CVODE cannot
    // follow that (R'(0) is infinite), so the closed form y^0.7 = 0.4^0.7 - 0.7 t is the reference.
    const auto sol = sectan::solve(sectan::signed_power_law{1.0, 0.3}, sectan::forcing::constant<double>{0.0}, 0.0,
                                   0.4, 3.0, o);
    for (const double t : grid(0.0, 3.0, 61)) {
        const double y = std::pow(std::max(std::pow(0.4, 0.7) - 0.7 * t, 0.0), 1 / 0.7);
        INFO("t = " << t << ": lower = " << sol.lower(t) << ", exact = " << y << ", upper = " << sol.upper(t));
        CHECK(sol.lower(t) <= y + 1e-15);
        CHECK(y <= sol.upper(t) + 1e-15);
    }
    require_contained(sectan::signed_power_law{1.0, 0.3}, sectan::forcing::constant<double>{0.01}, 0.0, 0.4,
                      grid(0.0, 3.0, 61), o);
}

TEST_CASE("regression: a signed power law driven through zero speed by a sinusoid",
          "[cvode][property][regression]") {
    // From problem 96 (generic): "cannot locate the time the lower bound crosses y = -1e-15 ...
    // finely enough" at the split point 0.
    sectan::options o;
    o.width_tol = 5.8e-5;
    require_contained(sectan::signed_power_law{1.7, 1.2}, sectan::forcing::sinusoid<double>{13.4, 2.4, 3.9}, 1.0, 0.7,
                      grid(1.0, 3.9, 59), o);
}

TEST_CASE("regression: reversing the engine drives a signed power law astern through 0",
          "[cvode][property][regression]") {
    // From problem 7841 (generic), reduced: "cannot locate the time the upper bound crosses
    // y = -1.4e-17 ... finely enough" as the bounds cross the split point 0.
    sectan::options o;
    o.width_tol = 1e-6;
    require_contained(sectan::signed_power_law{1.0, 1.05}, sectan::forcing::constant<double>{-1.0}, 0.0, 1.0,
                      grid(0.0, 2.0, 81), o);
    o.width_tol = 1e-5;
    require_contained(sectan::signed_power_law{2.0, 1.05}, sectan::forcing::constant<double>{-8.5}, 1.0, 0.77,
                      grid(1.0, 1.6, 61), o);
}

TEST_CASE("regression: a convex power sum whose R'' is unbounded at y = 0", "[cvode][property][regression]") {
    // From problem 531 (generic): y + y^1.5 is convex on [0, inf) (R'' = 0.75 / sqrt(y) > 0), but
    // curvature_on(0, 0.5) reports mixed and the engine throws "R'' is unbounded on [0, 0.5]".
    const sectan::power_sum<double> r{{1.0, 1.0}, {1.0, 1.5}};
    CHECK(r.curvature_on(0.0, 0.5) == sectan::curvature::convex);
    sectan::options o;
    o.edges = {0.0, 0.5, 1.0};
    require_contained(r, sectan::forcing::constant<double>{0.2}, 0.0, 1.0, grid(0.0, 5.0, 51), o);
    sectan::options adaptive;
    adaptive.width_tol = 1e-2;
    require_contained(r, sectan::forcing::constant<double>{0.0}, 0.0, 1.0, grid(0.0, 5.0, 51), adaptive);
}

TEST_CASE("regression: a power sum concave from 0 up to its inflection point", "[cvode][property][regression]") {
    // From problem 7883 (generic), reduced: R = sqrt(y) + 0.05 y^2 has R'' < 0 on [0, 1.842) (and
    // unbounded at 0), R'' > 0 above; the engine threw "R'' is unbounded on [0, 1.842...]".
    const sectan::power_sum<double> r{{1.0, 0.5}, {0.05, 2.0}};
    REQUIRE(r.split_points().size() == 1);
    sectan::options o;
    o.width_tol = 0.05;
    require_contained(r, sectan::forcing::constant<double>{1.0}, 0.0, 3.0, grid(0.0, 10.0, 101), o);
}

TEST_CASE("regression: a resampled thrust ramp from rest with a concave signed power law (R'(0) infinite)",
          "[cvode][property][regression]") {
    // From problem 4439 (generic): "width_tol not reached after 10 refinements (certified width
    // 5.4e-3)". The band of a resampled callable was derived from R'(y0), infinite at y0 = 0 for
    // l < 1: the 16 initial panels were kept, with a band of 1e-2 on the ramp, and no refinement of
    // the partition could bring the bracket below width_tol = 3.9e-4.
    const sectan::signed_power_law<double> r{0.70945104937732673, 0.73155287108524192};
    const auto thrust = [](double t) {
        return 2.0322428480876922 * (1 - 0.67274699842055052 * std::tanh(6.7847002924773498 * (t + 1.8150546086145203)));
    };
    const double t0 = -3.7358216834444544, t_end = -0.76173487146508778;
    sectan::options o;
    o.width_tol = 0.00039079254247346604;
    // At rest (R'(0) infinite: the 1 / (t_end - t0) floor is used), and just above rest, where
    // R'(y0) is finite (2e80 at 1e-300, 135 at 1e-9) but far above the rate the bounds meet on the
    // ramp (0.36): the engine measures that rate on its cells and resamples.
    for (const double y0 : {0.0, 1e-300, 1e-9}) {
        INFO("y0 = " << y0);
        const auto sol = sectan::solve(r, thrust, t0, y0, t_end, o);
        CHECK(sol.max_width() <= *o.width_tol);
        require_contained(r, thrust, t0, y0, grid(t0, t_end, 61), o);
    }
    // The same for a convex resistance slowing down from far above its cruise speed (R'(100) = 100,
    // 0.17 at the end): this one failed the same way.
    const sectan::power_law<double> drag{0.5, 2.0};
    const auto weak = [](double t) { return 0.01 * (1 + 0.5 * std::tanh(3 * (t - 20))); };
    sectan::options p;
    p.width_tol = 1e-4;
    const auto sol = sectan::solve(drag, weak, 0.0, 100.0, 40.0, p);
    CHECK(sol.max_width() <= *p.width_tol);
    require_contained(drag, weak, 0.0, 100.0, grid(0.0, 40.0, 81), p);
}
