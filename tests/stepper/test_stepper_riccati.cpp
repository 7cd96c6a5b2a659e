// The Riccati order in stepper and fleet (issue 15, item 2): the cached Moebius step
// (engine/moebius.hpp) brackets the CVODE reference for random power laws and forcing, keeps a
// pure y^2 bracket at rounding level, equals the two-tracker reference and N steppers bit for
// bit, leaves the stepper as small as it was, and its state round trip keeps the order.
#include "sectan_catch.hpp"

#include <sectan/cvode.hpp>
#include <sectan/sectan.hpp> // first: the core before the stepping headers
#include <sectan/fleet.hpp>
#include <sectan/stepper.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

using law = sectan::power_law<double>;

sectan::options riccati(double tol) {
    sectan::options o;
    o.width_tol = tol;
    o.order = sectan::bracket_order::riccati;
    return o;
}

/// The stepper's path as two trackers: try_moebius_step in a Riccati cell, try_constant_step
/// otherwise, then advance (what stepper::step runs when its inline state does not apply).
struct reference_stepper {
    sectan::detail::engine<double, law> engine;
    sectan::detail::tracker<double, law> lo, hi;
    sectan::detail::tracker<double, law>::step_cache lo_c, hi_c;
    sectan::detail::moebius_cache<double> lo_m, hi_m;
    reference_stepper(const law& r, double y0, const sectan::options& o) : engine(sectan::detail::make_engine<double>(r, o, 3600.0, 0, true)) {
        const int k = engine.start(y0, 0.0);
        lo = engine.bound_at(sectan::bound::lower, 0.0, y0, k);
        hi = engine.bound_at(sectan::bound::upper, 0.0, y0, k);
    }
    bool fast(sectan::detail::tracker<double, law>& tr, sectan::detail::tracker<double, law>::step_cache& c,
              sectan::detail::moebius_cache<double>& m, double dt, double f) {
        if (engine.cells().at(tr.cell_index()).q2 != 0.0) return sectan::detail::try_moebius_step(tr, engine.cells(), dt, f, m);
        return tr.try_constant_step(dt, f, c);
    }
    void step(double dt, double f) {
        if (!fast(lo, lo_c, lo_m, dt, f)) lo.advance(sectan::forcing::constant<double>{f}, lo.time() + dt);
        if (!fast(hi, hi_c, hi_m, dt, f)) hi.advance(sectan::forcing::constant<double>{f}, hi.time() + dt);
    }
};

/// A random run: forcing levels held for a random number of steps, dt fixed.
struct run_spec {
    law r{1, 2};
    double y0 = 0, dt = 0.1, tol = 1e-3;
    std::vector<double> force; // one per step
};

run_spec random_run(std::mt19937& rng, int steps) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    run_spec s;
    s.r = law{0.05 + 2.0 * unit(rng), 1.3 + 1.7 * unit(rng)};
    const double dts[] = {0.05, 0.1, 0.25, 1.0};
    const double tols[] = {1e-3, 1e-5, 1e-7};
    s.dt = dts[rng() % 4];
    s.tol = tols[rng() % 3];
    const double f_max = s.r.value(4.0);
    s.y0 = 4.0 * unit(rng);
    while (static_cast<int>(s.force.size()) < steps) {
        // Not down to 0: coasting towards y = 0 at dt = 1 s meets the engine's "cannot locate the
        // time ... finely enough" refusal in every order and in solve alike (issue 15's targets).
        const double level = f_max * (0.03 + 0.97 * unit(rng));
        const int hold = 1 + static_cast<int>(rng() % 60);
        for (int k = 0; k < hold; ++k) s.force.push_back(level);
    }
    s.force.resize(static_cast<std::size_t>(steps));
    return s;
}

/// Calls fn(spec) for `runs` random runs of `steps` steps drawn from `seed`.
template <class Fn>
void for_random_runs(unsigned seed, int runs, int steps, Fn&& fn) {
    std::mt19937 rng(seed);
    for (int run = 0; run < runs; ++run) {
        const run_spec s = random_run(rng, steps);
        CAPTURE(run, s.r.d, s.r.l, s.y0, s.dt, s.tol);
        fn(s);
    }
}

} // namespace

TEST_CASE("Riccati-order stepper brackets CVODE for random power laws and forcing", "[stepper][riccati]") {
    long checked = 0, riccati_runs = 0;
    for_random_runs(2026, 40, 300, [&](const run_spec& s) {
        sectan::stepper st(s.r, s.y0, riccati(s.tol));
        riccati_runs += st.state().partition.order == sectan::bracket_order::riccati;
        // CVODE through the same pieces: forcing[k] on [k dt, (k + 1) dt).
        sectan::forcing::piecewise_constant<double> f;
        std::vector<double> times;
        for (std::size_t k = 0; k < s.force.size(); ++k) {
            f.times.push_back(static_cast<double>(k) * s.dt);
            f.values.push_back(s.force[k]);
            times.push_back(static_cast<double>(k + 1) * s.dt);
        }
        const auto ref = sectan::cvode::solve(s.r, f, 0.0, s.y0, times);
        double widest = 0;
        for (std::size_t k = 0; k < s.force.size(); ++k) {
            st.step(s.dt, s.force[k]);
            const double slack = 1e-10 * (1.0 + std::abs(ref[k])); // CVODE at rtol 1e-12
            REQUIRE(st.lower() <= ref[k] + slack);
            REQUIRE(ref[k] <= st.upper() + slack);
            widest = std::max(widest, st.width());
            ++checked;
        }
        CHECK(widest <= s.tol);
    });
    CHECK(checked == 40 * 300);
    CHECK(riccati_runs == 40); // power laws have an R''' bound: the order applies to every run
}

TEST_CASE("Riccati-order stepper: a pure y^2 bracket stays at rounding level over 10^4 steps", "[stepper][riccati]") {
    // KVLCC2-sized hull per unit mass; the forcing changes every 500 steps through many cells.
    const law r{7.9e-5, 2.0};
    for (const double tol : {1e-3, 1e-6}) {
        CAPTURE(tol);
        sectan::stepper st(r, 3.0, riccati(tol));
        sectan::stepper lin(r, 3.0, [&] {
            sectan::options o;
            o.width_tol = tol;
            return o;
        }());
        double widest = 0, widest_lin = 0, top = 0;
        for (int k = 0; k < 10000; ++k) {
            const double f = 5e-3 * (0.2 + 0.8 * ((k / 500) % 4) / 3.0);
            st.step(1.0, f);
            lin.step(1.0, f);
            widest = std::max(widest, st.width());
            widest_lin = std::max(widest_lin, lin.width());
            top = std::max(top, st.upper());
        }
        INFO("widest Riccati " << widest << ", linear " << widest_lin << ", speeds up to " << top);
        CHECK(top > 5.0);
        // Rounding level, whatever width_tol: each step adds an allowance of a few dozen ulps of
        // the speed, and the bracket forgets it at the contraction rate 2 sqrt(d F) >= 2 sqrt(d
        // F_min) a second, so it holds what about 1 / (rate dt) steps added. Measured 1.9e-10
        // and 2.5e-10 (top 6.9 m/s, 1 / (rate dt) ~ 1,800 steps): 10^3 ulps a remembered step.
        const double rate = 2.0 * std::sqrt(r.d * 1e-3);
        CHECK(widest <= 1e3 * std::numeric_limits<double>::epsilon() * top / (rate * 1.0));
        CHECK(st.width() <= widest);
        CHECK(widest_lin > 100 * widest); // the linear order's strip is far wider
    }
}

TEST_CASE("Riccati-order stepper equals the two-tracker reference and itself bit for bit", "[stepper][riccati]") {
    long bad = 0, steps = 0;
    for_random_runs(99, 20, 400, [&](const run_spec& s) {
        const auto o = riccati(s.tol);
        sectan::stepper a(s.r, s.y0, o), b(s.r, s.y0, o);
        reference_stepper ref(s.r, s.y0, o);
        for (std::size_t k = 0; k < s.force.size(); ++k) {
            a.step(s.dt, s.force[k]);
            b.step(s.dt, s.force[k]);
            ref.step(s.dt, s.force[k]);
            bad += a.lower() != ref.lo.value() || a.upper() != ref.hi.value() || a.time() != ref.lo.time();
            bad += a.lower() != b.lower() || a.upper() != b.upper();
            ++steps;
        }
    });
    CHECK(steps == 20 * 400);
    CHECK(bad == 0);
}

TEST_CASE("Riccati-order stepper keeps its compact size", "[stepper][riccati]") {
    // The Moebius coefficients sit behind the cold pointer: the inline state is the linear one's.
    CHECK(sizeof(sectan::stepper<double, law>) == 88);
}

TEST_CASE("Riccati-order state round trip continues bit for bit and refuses the other order", "[stepper][riccati]") {
    for_random_runs(5, 10, 600, [&](const run_spec& s) {
        const auto o = riccati(s.tol);
        sectan::stepper a(s.r, s.y0, o);
        for (std::size_t k = 0; k < 300; ++k) a.step(s.dt, s.force[k]);
        const auto st = a.state();
        CHECK(st.partition.order == sectan::bracket_order::riccati);
        sectan::stepper b(s.r, o, st);
        for (std::size_t k = 300; k < s.force.size(); ++k) {
            a.step(s.dt, s.force[k]);
            b.step(s.dt, s.force[k]);
            REQUIRE(a.lower() == b.lower());
            REQUIRE(a.upper() == b.upper());
            REQUIRE(a.time() == b.time());
        }
        sectan::options lin = o;
        lin.order = sectan::bracket_order::linear;
        CHECK_THROWS_WITH(sectan::stepper(s.r, lin, st), SECTAN_CATCH_CONTAINS("riccati bracket order"));
    });
}

TEST_CASE("bracket_order::automatic picks the order as solve does", "[stepper][riccati]") {
    const law r{1.0, 2.2};
    sectan::options o;
    o.order = sectan::bracket_order::automatic;
    o.width_tol = 1e-3;
    CHECK(sectan::stepper(r, 1.0, o).state().partition.order == sectan::bracket_order::linear);
    o.width_tol = 1e-5;
    CHECK(sectan::stepper(r, 1.0, o).state().partition.order == sectan::bracket_order::riccati);
    o.order = sectan::bracket_order::linear;
    CHECK(sectan::stepper(r, 1.0, o).state().partition.order == sectan::bracket_order::linear);
}

TEST_CASE("Riccati-order fleet equals N steppers bit for bit, and its state round trip", "[stepper][riccati]") {
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const law r{7.9e-5, 2.2};
    const int n = 300;
    for (const double tol : {1e-3, 1e-6}) {
        sectan::options o = riccati(tol);
        o.anchor = 5.0;
        Eigen::ArrayXd y0(n), f(n);
        for (int i = 0; i < n; ++i) y0(i) = 9.0 * unit(rng);
        sectan::fleet fl(r, y0, o);
        std::vector<sectan::stepper<double, law>> ships;
        for (int i = 0; i < n; ++i) ships.emplace_back(r, y0(i), o);
        long bad = 0;
        for (int k = 0; k < 400; ++k) {
            if (k % 50 == 0)
                for (int i = 0; i < n; ++i) f(i) = r.value(10.0) * unit(rng);
            fl.step(0.1, f);
            for (int i = 0; i < n; ++i) {
                ships[static_cast<std::size_t>(i)].step(0.1, f(i));
                bad += fl.lower()(i) != ships[static_cast<std::size_t>(i)].lower() || fl.upper()(i) != ships[static_cast<std::size_t>(i)].upper();
            }
        }
        CHECK(bad == 0);
        CHECK((fl.width() <= tol).all());
        const auto st = fl.state();
        CHECK(st.partition.order == sectan::bracket_order::riccati);
        sectan::fleet back(r, o, st);
        for (int k = 0; k < 100; ++k) {
            fl.step(0.1, f);
            back.step(0.1, f);
        }
        CHECK((fl.lower() == back.lower()).all());
        CHECK((fl.upper() == back.upper()).all());
    }
}
