// sectan::mixed_fleet (issue 15, item 3): ships of different hulls R_i = d_i y^l in one normalised
// fleet. Its brackets must contain the true speed of every hull (l = 2: the piecewise Riccati
// closed form; l = 2.2: CVODE at rtol 1e-12, restarted at every change of the forcing) for many
// random hulls, start speeds and forcing; stay within width_tol; overlap per-hull steppers'
// brackets; be the normalised fleet's bracket mapped back with exactly the documented allowance;
// and bad input gets a clear error that names it.
#include "sectan_catch.hpp"

#include <sectan/cvode.hpp>
#include <sectan/sectan.hpp> // first: the core before the stepping headers
#include <sectan/fleet/mixed.hpp>
#include <sectan/stepper.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

using array = Eigen::ArrayXd;
constexpr double dt = 0.1;
constexpr int hold = 150; // steps between changes of the forcing

/// y(s) for y' = F - d y^2 from y(0) = y0 with F >= 0 constant (Riccati closed forms).
double riccati(double y0, double f, double d, double s) {
    if (f == 0.0) return y0 / (1.0 + d * y0 * s);
    const double yinf = std::sqrt(f / d), k = d * yinf;
    if (y0 == yinf) return yinf;
    if (y0 < yinf) return yinf * std::tanh(k * s + std::atanh(y0 / yinf));
    return yinf / std::tanh(k * s + std::atanh(yinf / y0));
}

struct scenario {
    double l;
    int n, steps;
    array d, y0;
    std::vector<array> levels; // one per forcing period
    scenario(double exponent, int ships, int step_count, unsigned seed) : l(exponent), n(ships), steps(step_count) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        d.resize(n);
        y0.resize(n);
        for (int i = 0; i < n; ++i) d(i) = 7.9e-5 * std::exp2(8.0 * unit(rng) - 4.0); // a factor 256
        for (int p = 0; p <= steps / hold; ++p) {
            array f(n);
            for (int i = 0; i < n; ++i) f(i) = (p % 4 == 3 && i % 5 == 0) ? 0.0 : 5e-3 * (0.05 + 0.95 * unit(rng)); // some stop
            levels.push_back(f);
        }
        for (int i = 0; i < n; ++i) y0(i) = i % 7 == 0 ? 0.0 : 15.0 * unit(rng);
    }
    [[nodiscard]] const array& force(int k) const { return levels[static_cast<std::size_t>(k / hold)]; }
    /// The true speed of ship i after `steps` steps.
    [[nodiscard]] double truth(int i, int upto) const {
        if (l == 2.0) {
            double y = y0(i);
            for (int k = 0; k < upto; k += hold) y = riccati(y, force(k)(i), d(i), dt * std::min(hold, upto - k));
            return y;
        }
        sectan::forcing::piecewise_constant<double> f;
        for (int k = 0; k < upto; k += hold) {
            f.times.push_back(dt * k);
            f.values.push_back(force(k)(i));
        }
        sectan::cvode::options o;
        o.rtol = 1e-12;
        o.atol = 1e-14;
        o.max_steps = 1'000'000;
        const std::vector<double> t = {dt * upto};
        return sectan::cvode::solve(sectan::power_law<double>{d(i), l}, f, 0.0, y0(i), t, o)[0];
    }
};

} // namespace

TEST_CASE("mixed_fleet brackets contain the true speed of random hulls and meet width_tol") {
    const double l = GENERATE(2.0, 2.2);
    const auto order = GENERATE(sectan::bracket_order::linear, sectan::bracket_order::riccati); // the inner fleet's order
    CAPTURE(l, order == sectan::bracket_order::riccati);
    const scenario s(l, 300, 900, l == 2.0 ? 21u : 22u);
    sectan::options o;
    o.width_tol = 1e-3;
    o.order = order;
    sectan::mixed_fleet<double> fl(s.d, l, s.y0, o);
    long missed = 0, wide = 0, checks = 0;
    for (int k = 0; k < s.steps; ++k) {
        fl.step(dt, s.force(k));
        if ((k + 1) % 300 != 0) continue;
        const array lo = fl.lower(), hi = fl.upper();
        for (int i = 0; i < s.n; ++i) {
            const double y = s.truth(i, k + 1), margin = 1e-10 * (1.0 + y); // the reference's own error
            ++checks;
            if (!(lo(i) <= y + margin && y - margin <= hi(i))) {
                if (missed++ < 3) UNSCOPED_INFO("ship " << i << " d " << s.d(i) << ": " << y << " not in [" << lo(i) << ", " << hi(i) << "]");
            }
            if (!(hi(i) - lo(i) <= 1e-3)) ++wide;
        }
    }
    CHECK(checks == 3 * s.n);
    CHECK(missed == 0);
    CHECK(wide == 0);
    CHECK(fl.normalised_width_tol() == Catch::Approx(1e-3 * std::pow(s.d.minCoeff(), 1.0 / (l - 1.0))).epsilon(1e-12));
    CHECK(fl.normalised().state().partition.order == order);
}

TEST_CASE("mixed_fleet is the normalised fleet mapped back with the allowance, and overlaps per-hull steppers") {
    const scenario s(2.0, 64, 600, 5u);
    sectan::options o;
    o.width_tol = 1e-3;
    sectan::mixed_fleet<double> fl(s.d, 2.0, s.y0, o);
    // Per-hull steppers (own partitions in y) and the normalised stepper of each ship (z = y / c,
    // forcing F / c, the mixed fleet's width_tol): the fleet equals the latter bit for bit.
    std::vector<sectan::stepper<double, sectan::power_law<double>>> hull, norm;
    sectan::options oz;
    oz.width_tol = fl.normalised_width_tol();
    oz.anchor = s.y0(0) * (1.0 / fl.scale()(0)); // the fleet's partition starts at ship 0's z0
    for (int i = 0; i < s.n; ++i) {
        hull.emplace_back(sectan::power_law<double>{s.d(i), 2.0}, s.y0(i), o);
        norm.emplace_back(sectan::power_law<double>{1.0, 2.0}, s.y0(i) * (1.0 / fl.scale()(i)), oz);
    }
    const double u = std::numeric_limits<double>::epsilon();
    for (int k = 0; k < s.steps; ++k) {
        fl.step(dt, s.force(k));
        for (int i = 0; i < s.n; ++i) {
            hull[static_cast<std::size_t>(i)].step(dt, s.force(k)(i));
            norm[static_cast<std::size_t>(i)].step(dt, s.force(k)(i) * (1.0 / fl.scale()(i)));
        }
    }
    const array lo = fl.lower(), hi = fl.upper();
    long overlap = 0, mapped = 0;
    for (int i = 0; i < s.n; ++i) {
        const auto& h = hull[static_cast<std::size_t>(i)];
        const auto& z = norm[static_cast<std::size_t>(i)];
        overlap += h.upper() >= lo(i) && h.lower() <= hi(i);
        CHECK(fl.normalised().lower()(i) == z.lower());
        CHECK(fl.normalised().upper()(i) == z.upper());
        // The allowance: positive, and tiny (one for all ships, from the largest z and G: ~1e-12 m/s
        // for the largest c here after 600 steps).
        const double c = fl.scale()(i), a = fl.allowance();
        CHECK(a > 0.0);
        CHECK(c * a <= 1e-10 * (1.0 + hi(i)));
        // Mapped back outward by c A plus the hull-map pad, no more.
        const double lo_exact = c * (z.lower() - a), hi_exact = c * (z.upper() + a);
        const double slack = 8 * u * (std::abs(lo_exact) + std::abs(hi_exact)) + 1e-300;
        mapped += lo(i) <= lo_exact && lo(i) >= lo_exact - slack && hi(i) >= hi_exact && hi(i) <= hi_exact + slack;
    }
    CHECK(overlap == s.n);
    CHECK(mapped == s.n);
}

TEST_CASE("mixed_fleet from power laws, at rest with the engine stopped, and after bad steps") {
    using law = sectan::power_law<double>;
    sectan::options o;
    o.width_tol = 1e-3;
    std::vector<law> hulls = {{7.9e-5, 2.0}, {3.1e-5, 2.0}, {2.4e-4, 2.0}};
    sectan::mixed_fleet<double> fl(hulls, array::Zero(3), o);
    const array zero = array::Zero(3);
    for (int k = 0; k < 200; ++k) fl.step(dt, zero); // at rest: the bracket stays at 0 (up to the allowance)
    CHECK((fl.lower() <= 0.0).all());
    CHECK((fl.upper() >= 0.0).all());
    CHECK((fl.width() <= 1e-3).all());
    const array before = fl.upper();
    array bad = array::Constant(3, 1e-3);
    bad(1) = std::nan("");
    CHECK_THROWS_WITH(fl.step(dt, bad), SECTAN_CATCH_CONTAINS("mixed_fleet::step: force(1) = nan"));
    CHECK_THROWS_WITH(fl.step(dt, array::Zero(2)), SECTAN_CATCH_CONTAINS("2 forcing values for 3 ships"));
    CHECK_THROWS_AS(fl.step(-dt, zero), sectan::invalid_argument);
    CHECK((fl.upper() == before).all()); // nothing moved
    // A finite forcing whose F/c is not (1/c = d for l = 2).
    sectan::mixed_fleet<double> big(array::Constant(2, 8.0), 2.0, array::Zero(2), o);
    array huge = array::Zero(2);
    huge(1) = std::numeric_limits<double>::max();
    CHECK_THROWS_WITH(big.step(dt, huge), SECTAN_CATCH_CONTAINS("force(1) = 1.797") && SECTAN_CATCH_CONTAINS("F/c overflows"));
    CHECK((big.upper() <= 1e-300).all()); // at 0 up to the start allowance: nothing moved
}

TEST_CASE("mixed_fleet refuses bad hulls, exponents, start values and options with the parameter named") {
    using law = sectan::power_law<double>;
    sectan::options o;
    o.width_tol = 1e-3;
    const array y0 = array::Constant(3, 5.0);
    auto make = [&](const array& d, double l, const array& y, const sectan::options& opt) { sectan::mixed_fleet<double> f(d, l, y, opt); };
    array d(3);
    d << 7.9e-5, 1e-4, 2e-4;
    CHECK_NOTHROW(make(d, 2.0, y0, o));
    array neg = d;
    neg(2) = -1e-4;
    CHECK_THROWS_WITH(make(neg, 2.0, y0, o), SECTAN_CATCH_CONTAINS("mixed_fleet: d(2) = -0.0001"));
    array zero = d;
    zero(0) = 0.0;
    CHECK_THROWS_WITH(make(zero, 2.0, y0, o), SECTAN_CATCH_CONTAINS("d(0) = 0"));
    array nan = d;
    nan(1) = std::nan("");
    CHECK_THROWS_WITH(make(nan, 2.0, y0, o), SECTAN_CATCH_CONTAINS("d(1) = nan"));
    CHECK_THROWS_WITH(make(d, 1.0, y0, o), SECTAN_CATCH_CONTAINS("mixed_fleet: l = 1"));
    CHECK_THROWS_WITH(make(d, std::nan(""), y0, o), SECTAN_CATCH_CONTAINS("mixed_fleet: l = nan"));
    array ybad = y0;
    ybad(1) = std::nan("");
    CHECK_THROWS_WITH(make(d, 2.0, ybad, o), SECTAN_CATCH_CONTAINS("y0(1) = nan"));
    ybad(1) = -2.0;
    CHECK_THROWS_WITH(make(d, 2.0, ybad, o), SECTAN_CATCH_CONTAINS("y0(1) = -2"));
    CHECK_THROWS_WITH(make(d, 2.0, array::Constant(2, 5.0), o), SECTAN_CATCH_CONTAINS("2 start values y0 for 3 hulls"));
    CHECK_THROWS_WITH(make(array(0), 2.0, array(0), o), SECTAN_CATCH_CONTAINS("no ships"));
    sectan::options e;
    e.edges = {0.0, 1.0, 2.0};
    CHECK_THROWS_WITH(make(d, 2.0, y0, e), SECTAN_CATCH_CONTAINS("explicit edges"));
    sectan::options bad_tol;
    bad_tol.width_tol = -1.0;
    CHECK_THROWS_AS(make(d, 2.0, y0, bad_tol), sectan::invalid_argument);
    // One power_law per ship: the exponents must agree.
    const std::vector<law> mixed_l = {{7.9e-5, 2.0}, {1e-4, 2.0}, {2e-4, 2.2}};
    CHECK_THROWS_WITH((sectan::mixed_fleet<double>(mixed_l, y0, o)), SECTAN_CATCH_CONTAINS("hull 2 has l = 2.2") && SECTAN_CATCH_CONTAINS("but hull 0 has l = 2: a mixed-hull fleet needs one shared exponent"));
}

// (float is left out: the normalised tolerance, min_i width_tol / c_i, is finer than float cells
// resolve at these speeds, as for a float stepper at that tolerance.)
TEMPLATE_TEST_CASE("mixed_fleet in long double contains the Riccati solution", "", long double) {
    using T = TestType;
    using arr = Eigen::Array<T, Eigen::Dynamic, 1>;
    const scenario s(2.0, 40, 600, 9u);
    sectan::options o;
    o.width_tol = 1e-2;
    const arr d = s.d.cast<T>(), y0 = s.y0.cast<T>();
    sectan::mixed_fleet<T> fl(d, T(2), y0, o);
    std::vector<arr> levels;
    for (const auto& l : s.levels) levels.push_back(l.cast<T>());
    long missed = 0;
    for (int k = 0; k < s.steps; ++k) fl.step(T(dt), levels[static_cast<std::size_t>(k / hold)]);
    const arr lo = fl.lower(), hi = fl.upper();
    // The truth for the forcing and start values as rounded to T (what the fleet was given).
    for (int i = 0; i < s.n; ++i) {
        double y = double(y0(i));
        for (int k = 0; k < s.steps; k += hold) y = riccati(y, double(levels[std::size_t(k / hold)](i)), double(d(i)), double(T(dt)) * hold);
        const double margin = 1e-10 * (1.0 + y); // the double truth's own error
        missed += !(double(lo(i)) <= y + margin && y - margin <= double(hi(i)));
    }
    CHECK(missed == 0);
    CHECK((fl.width() <= T(1e-2)).all());
}
