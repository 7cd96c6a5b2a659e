// sectan::fleet gives bit for bit what N single steppers with the same anchor give: every ship,
// every step, both bounds, whatever path (vectorised pass 1 or scalar pass 2) the fleet took.
// The fleet steps in blocks of fleet::block ships with per-ship caches of the step factors, so
// the cases below cover fleet sizes around the block size, ships that hold on an edge (sliding
// mode) or on the domain floor, crossings every step, a partition that grows while stepping, a
// change of dt, negative speeds (signed_power_law), the three floating-point types, and bad input
// leaving the fleet untouched, each with both layouts of the step factors (per ship, per cell).
#include "sectan_catch.hpp"

#include <sectan/sectan.hpp> // first: the core before the stepping headers
#include <sectan/fleet.hpp>
#include <sectan/stepper.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

namespace {

constexpr double d_per_m = 7.9e-5, f_full = 5.0e-3;

struct outcome {
    long mismatches = 0;
    long slow = 0;   // ship-bounds that took the full logic (slow_last_step)
    long scalar = 0; // ships redone by pass 2 (scalar_last_step)
    long steps = 0;
};

/// Steps a fleet and N steppers (same resistance, y0, options) with forcing(k, i) and dt(k), and
/// counts the ship-steps where either bound differs in any bit. Steppers see exactly what the
/// fleet's ship i sees. Runs once per layout of the fleet (a Catch GENERATE inside).
template <class T, class R>
outcome compare(const R& r, const Eigen::Array<T, Eigen::Dynamic, 1>& y0, const sectan::options& o, int steps,
                const std::function<T(int, int)>& forcing, const std::function<T(int)>& dt, bool prebuild = true,
                const std::type_identity_t<std::function<void(const sectan::stepper<T, R>&)>>& observe = {}) {
    // Both layouts of the step factors, whatever the fleet size.
    const auto layout = GENERATE(sectan::fleet_layout::per_ship, sectan::fleet_layout::per_cell);
    CAPTURE(layout == sectan::fleet_layout::per_cell ? "per_cell" : "per_ship");
    sectan::fleet<T, R> fl(r, y0, o, T(0), layout);
    CHECK(fl.layout() == layout);
    std::vector<sectan::stepper<T, R>> ships;
    for (Eigen::Index i = 0; i < y0.size(); ++i) ships.emplace_back(r, y0(i), o);
    if (prebuild) {
        fl.prebuild(T(0), T(12));
        for (auto& s : ships) s.prebuild(T(0), T(12));
    }
    outcome out;
    Eigen::Array<T, Eigen::Dynamic, 1> f(y0.size());
    for (int k = 0; k < steps; ++k) {
        for (Eigen::Index i = 0; i < y0.size(); ++i) f(i) = forcing(k, static_cast<int>(i));
        const T h = dt(k);
        fl.step(h, f);
        out.slow += fl.slow_last_step();
        out.scalar += fl.scalar_last_step();
        // Every slow bound belongs to a ship that pass 2 redid.
        if (fl.slow_last_step() > 2 * fl.scalar_last_step() || fl.scalar_last_step() > fl.size()) ++out.mismatches;
        for (Eigen::Index i = 0; i < y0.size(); ++i) {
            auto& s = ships[static_cast<std::size_t>(i)];
            s.step(h, f(i));
            if (observe) observe(s);
            if (fl.lower()(i) != s.lower() || fl.upper()(i) != s.upper()) ++out.mismatches;
        }
        if (fl.time() != ships[0].time()) ++out.mismatches;
    }
    out.steps = steps;
    return out;
}

} // namespace

TEST_CASE("fleet equals N single steppers exactly", "[stepper]") {
    const int n = 400;
    sectan::options o;
    o.width_tol = GENERATE(1e-3, 1e-5);
    o.anchor = 3.0;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> speed(0.0, 9.0), level(0.0, 1.0);
    Eigen::ArrayXd y0(n);
    for (int i = 0; i < n; ++i) y0(i) = speed(rng);
    std::vector<double> levels(static_cast<std::size_t>(n) * 12);
    for (auto& l : levels) l = f_full * level(rng);
    // New engine orders for everyone every 250 steps; a change of dt refreshes the cached factors.
    const auto res = compare<double>(
        sectan::power_law{d_per_m, 2.0}, y0, o, 3000, [&](int k, int i) { return levels[static_cast<std::size_t>((k / 250) * n + i)]; },
        [](int k) { return k < 1500 ? 0.1 : 0.2; });
    CHECK(res.mismatches == 0);
    CHECK(res.slow > 0);
}

TEST_CASE("fleet equals steppers at every fleet size around the block size", "[stepper]") {
    const int n = GENERATE(1, 2, 3, sectan::fleet<double, sectan::power_law<double>>::block - 1,
                           sectan::fleet<double, sectan::power_law<double>>::block,
                           sectan::fleet<double, sectan::power_law<double>>::block + 1, 2 * sectan::fleet<double, sectan::power_law<double>>::block + 37);
    CAPTURE(n);
    sectan::options o;
    o.width_tol = 1e-3;
    o.anchor = 4.0;
    Eigen::ArrayXd y0(n);
    for (int i = 0; i < n; ++i) y0(i) = 0.5 + 7.0 * std::fmod(0.618034 * i, 1.0);
    // Each ship's own slowly varying thrust: most steps take pass 1, crossings take pass 2.
    const auto res = compare<double>(
        sectan::power_law{d_per_m, 2.0}, y0, o, 1500,
        [](int k, int i) { return f_full * (0.5 + 0.45 * std::sin(0.003 * k + 0.7 * i)); }, [](int) { return 0.1; });
    CHECK(res.mismatches == 0);
}

TEST_CASE("fleet equals steppers through edge holds and crossings every step", "[stepper]") {
    // Explicit edges every 0.25 m/s, R = 0.05 u^2 (a time constant of seconds). A third of the
    // ships get the thrust inside the sliding window of their lower bound at an edge (between the
    // lines of the two cells at the switching level): the bound reaches the edge and holds there,
    // which pass 1 must leave to the scalar path. Another third alternate across an edge (a crossing
    // every step), the rest move freely and change orders.
    const int block = sectan::fleet<double, sectan::power_law<double>>::block;
    const int n = 2 * block + 11;
    const sectan::power_law<double> r{0.05, 2.0};
    sectan::options o;
    for (double e = 0.0; e <= 12.0; e += 0.25) o.edges.push_back(e);
    sectan::detail::partition<double, sectan::power_law<double>> part(r, o.edges, 3600.0);
    (void)part.start(1.0, 0.0);
    Eigen::ArrayXd y0(n);
    std::vector<double> slide(static_cast<std::size_t>(n)), balance(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        const int k = part.locate(1.1 + 0.25 * (i % 30)); // the cell below an edge
        const auto& below = part.at(k);
        const auto& above = part.at(part.up(k));
        const double level = below.level_up();
        slide[static_cast<std::size_t>(i)] = 0.5 * (below.line(sectan::bound::lower, level) + above.line(sectan::bound::lower, level));
        balance[static_cast<std::size_t>(i)] = r.value(below.hi);
        y0(i) = i % 3 == 1 ? below.hi - 1e-4 : below.lo + 0.3 * (below.hi - below.lo);
    }
    long holding = 0;
    const auto res = compare<double>(
        r, y0, o, 2500,
        [&](int k, int i) {
            const auto j = static_cast<std::size_t>(i);
            switch (i % 3) {
            case 0: return slide[j];                                                    // slides on the edge
            case 1: return (k & 1) ? balance[j] + 2e-3 : balance[j] - 2e-3;            // across and back
            default: return balance[j] * (k < 1200 ? 0.7 : 1.2) * (1.0 + 1e-3 * (i % 7)); // free
            }
        },
        [](int) { return 0.1; }, /*prebuild*/ true, [&](const sectan::stepper<double, sectan::power_law<double>>& s) {
            holding += s.checkpoint().lower.holding ? 1 : 0;
        });
    CHECK(res.mismatches == 0);
    CHECK(res.slow > 0);
    CHECK(holding > 100 * 1000); // many ships hold for many steps
    CHECK(res.scalar >= holding);  // a holding ship is redone by pass 2 every step
}

TEST_CASE("fleet equals steppers for bounds between a switching level and its float", "[stepper]") {
    // Pass 1 compares with the levels rounded inward to float; within ~1e-11 of an edge a bound
    // lies between the exact level and its float. Ships start just above an edge and drift down
    // through the lower level of their cell (or up, through the upper level of the cell below):
    // the fleet must take the scalar path there (a float rounded the wrong way would let pass 1
    // miss the crossing of the exact level) and still give the steppers' results bit for bit.
    const int n = 64;
    const sectan::power_law<double> r{0.05, 2.0};
    sectan::options o;
    for (double e = 0.0; e <= 12.0; e += 0.25) o.edges.push_back(e);
    sectan::detail::partition<double, sectan::power_law<double>> part(r, o.edges, 3600.0);
    (void)part.start(1.0, 0.0);
    const double pad = part.at(part.locate(2.3)).pad_lo;
    Eigen::ArrayXd y0(n);
    std::vector<double> force(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        const bool down = i % 2 == 0;
        const double edge = 2.25 + 0.25 * (i % 8);
        y0(i) = edge + (down ? 1.0 : -1.0) * pad * (0.1 + 0.05 * (i % 16));
        // Off balance by a drift of about pad / 60 per step of 0.1 s.
        force[static_cast<std::size_t>(i)] = r.value(y0(i)) + (down ? -1.0 : 1.0) * pad / 6.0 * (1.0 + 0.1 * (i % 5));
    }
    const auto res = compare<double>(
        r, y0, o, 400, [&](int, int i) { return force[static_cast<std::size_t>(i)]; }, [](int) { return 0.1; });
    CHECK(res.mismatches == 0);
    CHECK(res.slow > 0); // the crossings of the exact levels
}

TEST_CASE("fleet equals steppers on the domain floor and away from it", "[stepper]") {
    // R = u^2.2 (defined for u >= 0 only): ships at rest without thrust hold on the floor u = 0
    // (domain hold, in the cell at the bottom of the domain, which pass 1 leaves to the scalar
    // path); others coast down towards it; then every ship gets some thrust and leaves.
    const int n = 150;
    const sectan::power_law<double> r{1.0, 2.2};
    sectan::options o;
    o.width_tol = 1e-3;
    o.anchor = 0.1;
    Eigen::ArrayXd y0 = Eigen::ArrayXd::LinSpaced(n, 0.0, 0.4);
    for (int i = 0; i < n; i += 3) y0(i) = 0.0;
    long floor_hold = 0;
    const auto res = compare<double>(
        r, y0, o, 3000, [](int k, int i) { return k < 1500 + 5 * i ? 0.0 : 1e-3 * (1 + i % 4); }, [](int) { return 0.1; },
        /*prebuild*/ false,
        [&](const sectan::stepper<double, sectan::power_law<double>>& s) { floor_hold += s.checkpoint().lower.domain_hold ? 1 : 0; });
    CHECK(res.mismatches == 0);
    CHECK(floor_hold > 50 * 1000);
}

TEST_CASE("fleet equals steppers while the partition grows, and after a change of dt", "[stepper]") {
    // No prebuild: the ships coast down from 3-6 m/s, then accelerate to 6-9 m/s, creating cells
    // below and above the ones they started in (the fleet's table of step factors follows the
    // partition at both ends), with dt changing on the way.
    const int n = 150;
    const double d = 0.01;
    sectan::options o;
    o.width_tol = 1e-4;
    o.anchor = 4.5;
    Eigen::ArrayXd y0 = Eigen::ArrayXd::LinSpaced(n, 3.0, 6.0);
    std::size_t cells_before = 0, cells_after = 0;
    {
        sectan::fleet probe(sectan::power_law{d, 2.0}, y0, o);
        cells_before = probe.intervals();
    }
    const auto res = compare<double>(
        sectan::power_law{d, 2.0}, y0, o, 2400, [&](int k, int i) { return k < 800 ? 0.0 : d * std::pow(6.0 + 0.02 * i, 2.0); },
        [](int k) { return k < 600 ? 0.1 : (k < 1500 ? 0.25 : 0.05); }, /*prebuild*/ false,
        [&](const sectan::stepper<double, sectan::power_law<double>>& s) { cells_after = std::max(cells_after, s.intervals()); });
    CHECK(res.mismatches == 0);
    CHECK(cells_after > cells_before + 10);
}

TEST_CASE("fleet equals steppers going astern (signed_power_law, negative speeds)", "[stepper]") {
    const int n = 200;
    sectan::options o;
    o.width_tol = 1e-3;
    o.anchor = 0.5;
    Eigen::ArrayXd y0 = Eigen::ArrayXd::LinSpaced(n, -3.0, 5.0);
    const auto res = compare<double>(
        sectan::signed_power_law{d_per_m, 2.0}, y0, o, 2000,
        [](int k, int i) { return f_full * std::sin(0.002 * k + 0.05 * i); }, [](int) { return 0.1; });
    CHECK(res.mismatches == 0);
    CHECK(res.slow > 0);
}

TEMPLATE_TEST_CASE("fleet equals steppers in every floating-point type", "[stepper]", float, double, long double) {
    using T = TestType;
    const int n = 140;
    sectan::options o;
    o.width_tol = std::is_same_v<T, float> ? 1e-2 : 1e-4;
    o.anchor = 3.0;
    Eigen::Array<T, Eigen::Dynamic, 1> y0 = Eigen::Array<T, Eigen::Dynamic, 1>::LinSpaced(n, T(0.2), T(8.0));
    const auto res = compare<T>(
        sectan::power_law<T>{T(d_per_m), T(2)}, y0, o, 1500,
        [](int k, int i) { return T(f_full * (0.5 + 0.4 * std::cos(0.004 * k + 0.3 * i))); }, [](int) { return T(0.1); });
    CHECK(res.mismatches == 0);
}

TEST_CASE("fleet: bad input", "[stepper]") {
    sectan::options o;
    o.width_tol = 1e-3;
    Eigen::ArrayXd y0 = Eigen::ArrayXd::Constant(4, 1.0);
    sectan::fleet fl(sectan::power_law{1e-4, 2.0}, y0, o);
    CHECK_THROWS_AS(fl.step(0.0, Eigen::ArrayXd::Zero(4)), sectan::invalid_argument);
    CHECK_THROWS_WITH(fl.step(0.1, Eigen::ArrayXd::Zero(3)), SECTAN_CATCH_CONTAINS("3 forcing values for 4 ships"));
    Eigen::ArrayXd bad = Eigen::ArrayXd::Zero(4);
    bad(2) = std::nan("");
    CHECK_THROWS_AS(fl.step(0.1, bad), sectan::invalid_argument);
    bad(2) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(fl.step(0.1, bad), sectan::invalid_argument);
    bad(2) = -std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(fl.step(0.1, bad), sectan::invalid_argument);
    CHECK_THROWS_AS(sectan::fleet(sectan::power_law{1e-4, 2.0}, Eigen::ArrayXd(0), o), sectan::invalid_argument);
}

TEST_CASE("fleet: a non-finite forcing anywhere leaves every ship untouched", "[stepper]") {
    // The check runs before any ship moves, also when the bad value is in the last block.
    const int n = 3 * sectan::fleet<double, sectan::power_law<double>>::block + 5;
    sectan::options o;
    o.width_tol = 1e-3;
    Eigen::ArrayXd y0 = Eigen::ArrayXd::LinSpaced(n, 1.0, 6.0);
    sectan::fleet fl(sectan::power_law{d_per_m, 2.0}, y0, o);
    Eigen::ArrayXd f = Eigen::ArrayXd::Constant(n, 2e-3);
    for (int k = 0; k < 10; ++k) fl.step(0.1, f);
    const Eigen::ArrayXd lo = fl.lower(), hi = fl.upper();
    const double t = fl.time();
    for (const int at : {0, n / 2, n - 1}) {
        Eigen::ArrayXd bad = f;
        bad(at) = std::nan("");
        CHECK_THROWS_AS(fl.step(0.1, bad), sectan::invalid_argument);
        CHECK((fl.lower() == lo).all());
        CHECK((fl.upper() == hi).all());
        CHECK(fl.time() == t);
    }
    // And stepping on gives what it would have given without the failed calls.
    sectan::fleet ref(sectan::power_law{d_per_m, 2.0}, y0, o);
    for (int k = 0; k < 20; ++k) ref.step(0.1, f);
    for (int k = 0; k < 10; ++k) fl.step(0.1, f);
    CHECK((fl.lower() == ref.lower()).all());
    CHECK((fl.upper() == ref.upper()).all());
}

TEST_CASE("fleet: a non-finite forcing of a ship that pass 2 steps every time leaves every ship untouched", "[stepper]") {
    // Ship 1 holds on the domain floor (R = u^2.2 at rest, no thrust): it is on the fleet's list
    // of ships pass 1 never flags, and the check of the forcing that runs first must still see it.
    sectan::options o;
    o.width_tol = 1e-3;
    o.anchor = 0.1;
    Eigen::ArrayXd y0 = Eigen::ArrayXd::LinSpaced(6, 0.0, 0.5);
    y0(1) = 0.0;
    sectan::fleet fl(sectan::power_law{1.0, 2.2}, y0, o);
    Eigen::ArrayXd f = Eigen::ArrayXd::Constant(6, 0.05);
    f(1) = 0.0;
    for (int k = 0; k < 5; ++k) fl.step(0.1, f);
    REQUIRE(fl.scalar_last_step() >= 1);
    REQUIRE(fl.lower()(1) == 0.0);
    const Eigen::ArrayXd lo = fl.lower(), hi = fl.upper();
    f(1) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(fl.step(0.1, f), SECTAN_CATCH_CONTAINS("force(1) = nan"));
    CHECK((fl.lower() == lo).all());
    CHECK((fl.upper() == hi).all());
}

TEST_CASE("fleet: the forcing may be the fleet's own bounds", "[stepper]") {
    // Pass 1 steps the bounds in place; step(dt, lower()) must still read every forcing as it was
    // when called, also for the ships pass 2 redoes.
    const int n = 2 * sectan::fleet<double, sectan::power_law<double>>::block + 9;
    sectan::options o;
    o.width_tol = 1e-3;
    o.anchor = 2.0;
    const Eigen::ArrayXd y0 = Eigen::ArrayXd::LinSpaced(n, 0.5, 6.0);
    const auto layout = GENERATE(sectan::fleet_layout::per_ship, sectan::fleet_layout::per_cell);
    sectan::fleet a(sectan::power_law{0.5, 2.0}, y0, o, 0.0, layout), b(sectan::power_law{0.5, 2.0}, y0, o, 0.0, layout);
    long scalar = 0;
    for (int k = 0; k < 300; ++k) {
        a.step(0.1, k % 2 ? a.upper() : a.lower());
        const Eigen::ArrayXd copy = k % 2 ? b.upper() : b.lower();
        b.step(0.1, copy);
        scalar += a.scalar_last_step();
    }
    CHECK((a.lower() == b.lower()).all());
    CHECK((a.upper() == b.upper()).all());
    CHECK(scalar > 0); // crossings: pass 2 read the forcing of ships pass 1 had seen
}

TEST_CASE("fleet: the automatic layout is per ship up to per_ship_limit ships, per cell above", "[stepper]") {
    using fleet_t = sectan::fleet<double, sectan::power_law<double>>;
    sectan::options o;
    o.width_tol = 1e-3;
    const sectan::power_law<double> r{d_per_m, 2.0};
    CHECK(fleet_t(r, Eigen::ArrayXd::Constant(fleet_t::per_ship_limit, 3.0), o).layout() == sectan::fleet_layout::per_ship);
    CHECK(fleet_t(r, Eigen::ArrayXd::Constant(fleet_t::per_ship_limit + 1, 3.0), o).layout() == sectan::fleet_layout::per_cell);
    CHECK(fleet_t(r, Eigen::ArrayXd::Constant(5, 3.0), o, 0.0, sectan::fleet_layout::per_cell).layout() == sectan::fleet_layout::per_cell);
}

TEST_CASE("fleet state(): a fleet rebuilt from its values continues bit for bit", "[stepper]") {
    // Edge holds (explicit edges, thrust in the sliding window), floor holds (R = u^2.2 at rest
    // without thrust) and free ships; the state is taken mid-run, while many of them hold.
    const auto layout = GENERATE(sectan::fleet_layout::per_ship, sectan::fleet_layout::per_cell);
    const bool edges = GENERATE(false, true);
    CAPTURE(edges, layout == sectan::fleet_layout::per_cell);
    const int n = 2 * sectan::fleet<double, sectan::power_law<double>>::block + 11;
    const sectan::power_law<double> r{0.05, edges ? 2.0 : 2.2};
    sectan::options o;
    if (edges)
        for (double e = 0.0; e <= 12.0; e += 0.25) o.edges.push_back(e);
    else
        o.width_tol = 1e-3;
    Eigen::ArrayXd y0(n);
    std::vector<double> force(static_cast<std::size_t>(n));
    sectan::detail::partition<double, sectan::power_law<double>> part(r, edges ? o.edges : std::vector<double>{0.0, 1.0}, 3600.0);
    (void)part.start(1.0, 0.0);
    for (int i = 0; i < n; ++i) {
        const auto u = static_cast<std::size_t>(i);
        y0(i) = 0.3 + 0.02 * i;
        force[u] = r.value(y0(i)) * (0.5 + 0.01 * (i % 90)); // free
        if (i % 3 != 0) continue;
        if (!edges) { // at rest without thrust: holds on the floor
            y0(i) = 0.0;
            force[u] = 0.0;
            continue;
        }
        // The lower bound reaches the edge above and slides on it (as in the test above).
        const int k = part.locate(1.1 + 0.25 * (i % 30));
        const auto& below = part.at(k);
        const auto& above = part.at(part.up(k));
        const double level = below.level_up();
        force[u] = 0.5 * (below.line(sectan::bound::lower, level) + above.line(sectan::bound::lower, level));
        y0(i) = below.lo + 0.3 * (below.hi - below.lo);
    }
    sectan::fleet<double, sectan::power_law<double>> fl(r, y0, o, 0.0, layout);
    Eigen::ArrayXd f(n);
    auto run = [&](auto& fleet, int from, int steps) {
        std::vector<double> out;
        for (int k = from; k < from + steps; ++k) {
            for (int i = 0; i < n; ++i) f(i) = k < 1500 + 3 * i ? force[static_cast<std::size_t>(i)] : force[static_cast<std::size_t>(i)] * 1.3 + 1e-3;
            fleet.step(k < 1200 ? 0.1 : 0.05, f);
            out.insert(out.end(), fleet.lower().begin(), fleet.lower().end());
            out.insert(out.end(), fleet.upper().begin(), fleet.upper().end());
        }
        return out;
    };
    (void)run(fl, 0, 1000);
    const auto s = fl.state();
    long holds = 0;
    for (const auto& b : s.lower) holds += b.holding ? 1 : 0;
    CHECK(holds >= n / 5); // with edges: 62 of the 89 ships in the sliding window hold
    CHECK(s.per_cell == (layout == sectan::fleet_layout::per_cell));
    const auto straight = run(fl, 1000, 2500);
    sectan::fleet<double, sectan::power_law<double>> back(r, o, s);
    CHECK(back.time() == s.t);
    CHECK(back.layout() == layout);
    CHECK(back.intervals() == s.partition.count);
    CHECK(run(back, 1000, 2500) == straight);
    // Ship i of the state as a stepper state: the same again.
    const int i = 3;
    auto st = sectan::stepper(r, o, sectan::stepper_state<double>{s.partition, s.lower[i], s.upper[i]});
    st.step(0.1, force[i]);
    sectan::fleet<double, sectan::power_law<double>> again(r, o, s);
    f = Eigen::Map<const Eigen::ArrayXd>(force.data(), n);
    again.step(0.1, f);
    CHECK(st.lower() == again.lower()(i));
    CHECK(st.upper() == again.upper()(i));
}

TEST_CASE("fleet state(): a state that does not fit is refused", "[stepper]") {
    const sectan::power_law<double> r{d_per_m, 2.0};
    sectan::options o;
    o.width_tol = 1e-3;
    sectan::fleet<double, sectan::power_law<double>> fl(r, Eigen::ArrayXd::LinSpaced(10, 1.0, 5.0), o);
    fl.step(0.1, Eigen::ArrayXd::Constant(10, f_full));
    auto s = fl.state();
    s.upper.pop_back();
    CHECK_THROWS_WITH((sectan::fleet<double, sectan::power_law<double>>(r, o, s)), SECTAN_CATCH_CONTAINS("10 lower and 9 upper"));
    s = fl.state();
    s.lower[4].t = 0.0;
    CHECK_THROWS_WITH((sectan::fleet<double, sectan::power_law<double>>(r, o, s)), SECTAN_CATCH_CONTAINS("fleet state: lower(4): t = 0"));
    s = fl.state();
    std::swap(s.lower[2].y, s.upper[2].y);
    s.lower[2].y += 1e-9;
    CHECK_THROWS_WITH((sectan::fleet<double, sectan::power_law<double>>(r, o, s)), SECTAN_CATCH_CONTAINS("ship 2"));
    s = fl.state();
    sectan::options other = o;
    other.width_tol = 1e-2;
    CHECK_THROWS_WITH((sectan::fleet<double, sectan::power_law<double>>(r, other, s)), SECTAN_CATCH_CONTAINS("partition state"));
}
