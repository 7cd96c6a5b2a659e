// The stepper as a value a simulator keeps: checkpoint/restore, copies and moves, the three
// floating-point types, bad input and the statuses of try_step.
#include "sectan_catch.hpp"

#include <sectan/sectan.hpp>
#include <sectan/ship/engine.hpp>
#include <sectan/stepper.hpp>

#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace {

// A hull of KVLCC2 size divided by its mass: d/m = 7.9e-5 1/m, thrust/m up to 5e-3 m/s^2.
constexpr double d_per_m = 7.9e-5;
constexpr double f_full = 5.0e-3;

double forcing_at(int k) { return f_full * (0.5 + 0.5 * std::sin(0.0021 * k)); }

template <class S>
std::vector<std::pair<double, double>> run(S& st, int from, int steps) {
    std::vector<std::pair<double, double>> out;
    for (int k = from; k < from + steps; ++k) {
        st.step(0.1, forcing_at(k));
        out.emplace_back(st.lower(), st.upper());
    }
    return out;
}

sectan::options tol(double w) {
    sectan::options o;
    o.width_tol = w;
    return o;
}

} // namespace

TEST_CASE("restore then continue equals uninterrupted stepping exactly", "[stepper]") {
    auto st = sectan::stepper(sectan::power_law{d_per_m, 2.0}, 1.0, tol(1e-3));
    (void)run(st, 0, 1000);
    const auto cp = st.checkpoint();
    const double t_cp = st.time();
    const auto straight = run(st, 1000, 5000);
    const double t_end = st.time();

    st.restore(cp);
    CHECK(st.time() == t_cp);
    const auto again = run(st, 1000, 5000);
    CHECK(again == straight); // bit for bit
    CHECK(st.time() == t_end);

    // Into another stepper, built elsewhere with another resistance and state.
    auto other = sectan::stepper(sectan::power_law{3.0 * d_per_m, 2.0}, 7.0, tol(1e-3));
    (void)run(other, 0, 10);
    other.restore(cp);
    CHECK(other.resistance().d == d_per_m);
    CHECK(run(other, 1000, 5000) == straight);
}

TEST_CASE("checkpoint holds the resistance: restore undoes set_resistance", "[stepper]") {
    auto st = sectan::stepper(sectan::power_law{d_per_m, 2.0}, 4.0, tol(1e-3));
    (void)run(st, 0, 300);
    const auto cp = st.checkpoint();
    const auto straight = run(st, 300, 2000);
    st.restore(cp);
    st.set_resistance(sectan::power_law{2.0 * d_per_m, 2.2}); // a sea-state change
    const auto rough = run(st, 300, 2000);
    CHECK(rough != straight);
    st.restore(cp);
    CHECK(run(st, 300, 2000) == straight);
}

TEST_CASE("copies and moves step independently and identically", "[stepper]") {
    using stepper_t = sectan::stepper<double, sectan::power_law<double>>;
    STATIC_REQUIRE(std::is_copy_constructible_v<stepper_t>);
    STATIC_REQUIRE(std::is_nothrow_move_constructible_v<stepper_t>);
    auto a = sectan::stepper(sectan::power_law{d_per_m, 2.0}, 2.0, tol(1e-3));
    (void)run(a, 0, 200);
    stepper_t b = a; // copy shares the append-only partition
    const double lo_a = a.lower(), hi_a = a.upper();
    const auto tb = run(b, 200, 3000); // b grows the partition (speeds up to ~8 m/s)
    CHECK(a.lower() == lo_a);
    CHECK(a.upper() == hi_a);
    CHECK(run(a, 200, 3000) == tb);

    std::vector<stepper_t> fleet;
    for (int i = 0; i < 16; ++i) fleet.push_back(a); // reallocation moves them
    stepper_t moved = std::move(fleet.back());
    fleet.pop_back();
    const auto tm = run(moved, 3200, 500);
    for (auto& s : fleet) CHECK(run(s, 3200, 500) == tm);
}

TEMPLATE_TEST_CASE("float, double and long double bracket the closed form", "[stepper]", float, double, long double) {
    using T = TestType;
    // y' = F - d y^2 from y0 < u_inf: y = u_inf tanh(atanh(y0/u_inf) + u_inf d t).
    const long double d = 0.05L, f = 0.8L, y0 = 0.5L;
    const long double u_inf = std::sqrt(f / d);
    sectan::options o;
    o.width_tol = std::is_same_v<T, float> ? 1e-2 : 1e-6;
    auto st = sectan::stepper(sectan::power_law<T>{T(d), T(2)}, T(y0), o);
    const T dt = T(0.05);
    long double worst_width = 0;
    for (int k = 1; k <= 400; ++k) {
        st.step(dt, T(f));
        const long double t = static_cast<long double>(k) * static_cast<long double>(dt);
        const long double exact = u_inf * std::tanh(std::atanh(y0 / u_inf) + u_inf * d * t);
        // float rounds d and F themselves: allow for the problem it actually solves.
        const long double slack = std::is_same_v<T, float> ? 1e-5L : 1e-13L;
        REQUIRE(static_cast<long double>(st.lower()) <= exact + slack);
        REQUIRE(exact - slack <= static_cast<long double>(st.upper()));
        worst_width = std::max(worst_width, static_cast<long double>(st.width()));
    }
    // The stepper cannot refine its partition retroactively the way solve does: width_tol is its
    // target (cells of strip width 0.9 width_tol), met in double; float's rounding allowances,
    // relatively 2^29 times larger, widen it by a few per cent (6.1 % here: the constant-step
    // allowance bounds |y| and the step's move by the cell, detail::constant_step_allowance).
    const long double allowed = std::is_same_v<T, float> ? 1.07L : 1.0000001L;
    CHECK(worst_width <= static_cast<long double>(*o.width_tol) * allowed);
    CHECK(st.width() > T(0));
}

TEST_CASE("bad input: clear errors naming the value", "[stepper]") {
    auto st = sectan::stepper(sectan::power_law{d_per_m, 2.0}, 1.0, tol(1e-3));
    CHECK_THROWS_WITH(st.step(0.0, 1e-3), SECTAN_CATCH_CONTAINS("dt = 0"));
    CHECK_THROWS_AS(st.step(-0.1, 1e-3), sectan::invalid_argument);
    CHECK_THROWS_AS(st.step(std::numeric_limits<double>::quiet_NaN(), 1e-3), sectan::invalid_argument);
    CHECK_THROWS_WITH(st.step(0.1, std::numeric_limits<double>::quiet_NaN()), SECTAN_CATCH_CONTAINS("forcing F = nan"));
    CHECK_THROWS_AS(st.step(0.1, std::numeric_limits<double>::infinity()), sectan::invalid_argument);
    CHECK_THROWS_AS(st.step(0.1, 0.0, std::numeric_limits<double>::quiet_NaN()), sectan::invalid_argument);
    CHECK(st.time() == 0.0); // nothing moved
    CHECK_THROWS_AS(sectan::stepper(sectan::power_law{d_per_m, 2.0}, std::nan(""), tol(1e-3)), sectan::invalid_argument);
    CHECK_THROWS_WITH(sectan::stepper(sectan::power_law{d_per_m, 2.5}, -1.0, tol(1e-3)), SECTAN_CATCH_CONTAINS("domain"));
    CHECK_THROWS_WITH(sectan::stepper(sectan::power_law{d_per_m, 2.0}, 1.0, tol(-1.0)), SECTAN_CATCH_CONTAINS("width_tol"));
}

TEST_CASE("try_step reports statuses instead of throwing", "[stepper]") {
    auto st = sectan::stepper(sectan::power_law{d_per_m, 2.0}, 1.0, tol(1e-3));
    STATIC_REQUIRE(noexcept(st.try_step(0.1, 0.0)));
    CHECK(st.try_step(0.1, 1e-3) == sectan::step_status::ok);
    CHECK(st.time() == Catch::Approx(0.1));
    CHECK(st.try_step(-1.0, 1e-3) == sectan::step_status::invalid_argument);
    CHECK(st.try_step(0.1, std::numeric_limits<double>::quiet_NaN()) == sectan::step_status::invalid_argument);

    // Astern thrust on a resistance defined for u >= 0 only, at rest: the ship would leave it.
    auto rest = sectan::stepper(sectan::power_law{d_per_m, 2.5}, 0.0, tol(1e-3));
    CHECK(rest.try_step(0.1, -1e-3) == sectan::step_status::domain_error);

    // y' = F + y^2 (a negative drag) blows up in finite time.
    sectan::options small = tol(1e-3);
    small.max_intervals = 200;
    auto runaway = sectan::stepper(sectan::power_law{-1.0, 2.0}, 1.0, small);
    CHECK(runaway.try_step(10.0, 1.0) == sectan::step_status::blow_up);

    // A segment limit too small for the switching a long step needs is a solver failure.
    sectan::options few = tol(1e-3);
    few.max_segments = 1;
    auto busy = sectan::stepper(sectan::power_law{d_per_m, 2.0}, 0.5, few);
    CHECK(busy.try_step(600.0, f_full) == sectan::step_status::failed);
}

TEST_CASE("step under a forcing model: linear over the step, lagged engine thrust", "[stepper]") {
    // Linear forcing over each step equals solve with the piecewise-linear forcing.
    auto st = sectan::stepper(sectan::power_law{d_per_m, 2.0}, 1.0, tol(1e-3));
    std::vector<double> ts{0.0}, fs{forcing_at(0)};
    for (int k = 0; k < 36000; ++k) {
        st.step(0.1, forcing_at(k), forcing_at(k + 1));
        ts.push_back((k + 1) * 0.1);
        fs.push_back(forcing_at(k + 1));
    }
    const auto sol = sectan::solve(sectan::power_law{d_per_m, 2.0}, sectan::forcing::piecewise_linear<double>{ts, fs}, 0.0, 1.0, 3600.0, tol(1e-3));
    // Not bit for bit: the step's linear piece and solve's piecewise-linear forcing take their
    // forcing integrals from different kernels (numeric/kernels.hpp), each rounded outward; over
    // 36,000 steps they differ by rounding only (measured 1.2e-12 lower, 7.8e-13 upper, width 1e-3).
    INFO("lower: stepper - solve = " << st.lower() - sol.lower(3600.0) << ", upper: " << st.upper() - sol.upper(3600.0));
    CHECK_THAT(st.lower(), Catch::Matchers::WithinAbs(sol.lower(3600.0), 1e-11));
    CHECK_THAT(st.upper(), Catch::Matchers::WithinAbs(sol.upper(3600.0), 1e-11));

    // A lagged engine: one relaxing piece per step gives what solve gives with the same orders
    // repeated every step (the same thrust, with breaks at the step times like the stepper's).
    sectan::ship::engine_orders<double> orders{{0.0, 900.0, 1800.0}, {f_full, 0.3 * f_full, f_full}, 0.0, 60.0};
    sectan::ship::engine_orders<double> every_step{{}, {}, 0.0, 60.0};
    for (int k = 0; k < 3600; ++k) {
        every_step.times.push_back(k * 1.0);
        every_step.thrust.push_back(k < 900 ? f_full : (k < 1800 ? 0.3 * f_full : f_full));
    }
    const sectan::ship::engine_forcing<double> engine(orders, 1.0), engine_steps(every_step, 1.0);
    for (double t : {0.5, 950.0, 1799.9, 2500.0}) CHECK_THAT(engine(t), Catch::Matchers::WithinRel(engine_steps(t), 1e-12));
    auto lag = sectan::stepper(sectan::power_law{d_per_m, 2.0}, 1.0, tol(1e-3));
    for (int k = 0; k < 3600; ++k) lag.step(1.0, engine.piece_at(k * 1.0));
    const auto ref = sectan::solve(sectan::power_law{d_per_m, 2.0}, engine_steps, 0.0, 1.0, 3600.0, tol(1e-3));
    INFO("lower " << lag.lower() - ref.lower(3600.0) << ", upper " << lag.upper() - ref.upper(3600.0));
    CHECK_THAT(lag.lower(), Catch::Matchers::WithinAbs(ref.lower(3600.0), 1e-12));
    CHECK_THAT(lag.upper(), Catch::Matchers::WithinAbs(ref.upper(3600.0), 1e-12));
}

TEST_CASE("state(): a stepper rebuilt from its values continues bit for bit", "[stepper]") {
    // Coasting down then accelerating: cells created below and above the seat.
    const sectan::power_law<double> r{d_per_m, 2.0};
    auto st = sectan::stepper(r, 4.0, tol(1e-3));
    for (int k = 0; k < 3000; ++k) st.step(0.5, 0.0);
    const auto s = st.state();
    CHECK(s.partition.first < 0);
    CHECK(s.partition.count == st.intervals());
    CHECK(s.partition.seat == 4.0);
    const auto straight = run(st, 0, 20000);

    auto back = sectan::stepper(r, tol(1e-3), s);
    CHECK(back.intervals() == s.partition.count);
    CHECK(back.time() == s.lower.t);
    CHECK(run(back, 0, 20000) == straight);
    CHECK(back.state().partition.count == st.state().partition.count);

    // After set_resistance the partition is seated anew, at the lower bound.
    auto rough = sectan::stepper(r, 2.0, tol(1e-3));
    (void)run(rough, 0, 500);
    rough.set_resistance(sectan::power_law{2.0 * d_per_m, 2.2});
    (void)run(rough, 500, 500);
    const auto rs = rough.state();
    auto rough_back = sectan::stepper(rough.resistance(), tol(1e-3), rs);
    CHECK(run(rough_back, 1000, 3000) == run(rough, 1000, 3000));
}

TEST_CASE("state(): a state that does not fit the resistance or options is refused", "[stepper]") {
    const sectan::power_law<double> r{d_per_m, 2.0};
    auto st = sectan::stepper(r, 4.0, tol(1e-3));
    (void)run(st, 0, 2000);
    const auto s = st.state();
    CHECK_THROWS_WITH(sectan::stepper(r, tol(1e-4), s), SECTAN_CATCH_CONTAINS("the resistance and options the state was taken with"));
    CHECK_THROWS_WITH(sectan::stepper(sectan::power_law{d_per_m, 2.5}, tol(1e-3), s), SECTAN_CATCH_CONTAINS("partition state"));
    auto bad = s;
    bad.upper.cell = s.partition.first + static_cast<int>(s.partition.count);
    CHECK_THROWS_WITH(sectan::stepper(r, tol(1e-3), bad), SECTAN_CATCH_CONTAINS("stepper state: upper: cell"));
    bad = s;
    bad.lower.y = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(sectan::stepper(r, tol(1e-3), bad), SECTAN_CATCH_CONTAINS("stepper state: lower.y"));
    bad = s;
    bad.upper.t += 1.0;
    CHECK_THROWS_WITH(sectan::stepper(r, tol(1e-3), bad), SECTAN_CATCH_CONTAINS("not one bracket"));
    bad = s;
    bad.partition.first = 1;
    CHECK_THROWS_WITH(sectan::stepper(r, tol(1e-3), bad), SECTAN_CATCH_CONTAINS("seat's cell 0"));
}
