// sectan::stepper keeps its constant-step state inline and the rest behind one pointer (issue 15,
// item 3). That must not change a bit: every step of every bound is compared with the plain
// reference loop (two detail::tracker, each try_constant_step then advance, which is what the
// stepper was before the split), over hulls, forcings that hold still, cross edges, change every
// few steps, hold on an edge and touch the domain floor, dt changes, closed-form forcing steps,
// set_resistance, checkpoint/restore and copies, in float, double and long double.
#include "sectan_catch.hpp"

#include <sectan/sectan.hpp> // first: the core before the stepping headers
#include <sectan/stepper.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

namespace {

/// The stepper as two trackers and their caches (the reference).
template <class T, class R>
struct reference_stepper {
    sectan::detail::engine<T, R> engine;
    sectan::detail::tracker<T, R> lo, hi;
    typename sectan::detail::tracker<T, R>::step_cache lo_c, hi_c;
    reference_stepper(const R& r, T y0, const sectan::options& o) : engine(sectan::detail::make_engine<T>(r, o, T(3600))) {
        const int k = engine.start(y0, T(0));
        lo = engine.bound_at(sectan::bound::lower, T(0), y0, k);
        hi = engine.bound_at(sectan::bound::upper, T(0), y0, k);
    }
    void step(T dt, T f) {
        if (!lo.try_constant_step(dt, f, lo_c)) lo.advance(sectan::forcing::constant<T>{f}, lo.time() + dt);
        if (!hi.try_constant_step(dt, f, hi_c)) hi.advance(sectan::forcing::constant<T>{f}, hi.time() + dt);
    }
};

template <class T>
std::string hex(T v) {
    char b[64];
    std::snprintf(b, sizeof b, "%La", static_cast<long double>(v));
    return b;
}

/// Steps both with forcing(k) and dt(k); returns the number of steps where any bit differs.
template <class T, class R>
long mismatches(const R& r, T y0, const sectan::options& o, int steps, const std::function<T(int)>& forcing,
                const std::function<T(int)>& dt) {
    sectan::stepper<T, R> s(r, y0, o);
    reference_stepper<T, R> ref(r, y0, o);
    long bad = 0;
    for (int k = 0; k < steps; ++k) {
        s.step(dt(k), forcing(k));
        ref.step(dt(k), forcing(k));
        if (s.lower() != ref.lo.value() || s.upper() != ref.hi.value() || s.time() != ref.lo.time()) {
            if (bad++ < 3)
                UNSCOPED_INFO("step " << k << ": stepper [" << hex(s.lower()) << ", " << hex(s.upper()) << "] reference ["
                                      << hex(ref.lo.value()) << ", " << hex(ref.hi.value()) << "]");
        }
    }
    return bad;
}

template <class T>
void hulls_and_forcings() {
    using law = sectan::power_law<T>;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int hull = 0; hull < 6; ++hull) {
        const T d = T(7.9e-5 * std::exp2(4.0 * unit(rng) - 2.0));
        const T l = hull % 3 == 2 ? T(2.2) : T(2);
        const T full = T(5e-3);
        sectan::options o;
        o.width_tol = hull % 2 || sizeof(T) == sizeof(float) ? 1e-3 : 1e-4; // float cannot resolve 1e-4 cells at 7 m/s
        CAPTURE(hull, double(d), double(l));
        // Levels that change every 37 steps (moves through many cells), at dt 0.1 and 0.25.
        std::vector<T> levels;
        for (int k = 0; k < 40; ++k) levels.push_back(full * T(0.05 + 0.95 * unit(rng)));
        const T y0 = T(std::pow(double(levels[0] / d), 1.0 / double(l)));
        CHECK(mismatches<T>(law{d, l}, y0, o, 1500, [&](int k) { return levels[std::size_t(k / 37) % levels.size()]; },
                            [](int k) { return T(k < 700 ? 0.1 : 0.25); }) == 0);
        // From rest with the engine stopped and restarted: the domain floor (l = 2.2) or y < 0.
        CHECK(mismatches<T>(law{d, l}, T(0), o, 600, [&](int k) { return (k / 50) % 2 ? full : T(0); },
                            [](int) { return T(0.5); }) == 0);
        // A new random level every step (the cached factors stay, the end values jump).
        CHECK(mismatches<T>(law{d, l}, y0, o, 800, [&](int k) { return levels[std::size_t(k * 7919) % levels.size()]; },
                            [](int k) { return T(k % 3 == 0 ? 0.1 : 0.2); }) == 0);
    }
    // Explicit edges with the bound started just below one and forcing alternating across it:
    // a crossing every step, and holds on the edge (sliding mode) when the force sits at the balance.
    sectan::options e;
    for (double x = 0.0; x <= 20.0; x += 0.25) e.edges.push_back(x);
    const law r{T(7.9e-5), T(2)};
    const T bal = r.value(T(5));
    CHECK(mismatches<T>(r, T(5) - T(1e-4), e, 400, [&](int k) { return k % 2 ? bal - T(1e-5) : bal + T(1e-5); },
                        [](int) { return T(0.1); }) == 0);
    CHECK(mismatches<T>(r, T(5), e, 300, [&](int k) { return k < 100 ? bal : bal * T(1.5); }, [](int) { return T(0.1); }) == 0);
}

} // namespace

TEST_CASE("stepper equals the two-tracker reference bit for bit (double)") { hulls_and_forcings<double>(); }
TEST_CASE("stepper equals the two-tracker reference bit for bit (float)") { hulls_and_forcings<float>(); }
TEST_CASE("stepper equals the two-tracker reference bit for bit (long double)") { hulls_and_forcings<long double>(); }

TEST_CASE("stepper copies, checkpoints, forcing models and set_resistance keep the inline state in step") {
    using law = sectan::power_law<double>;
    sectan::options o;
    o.width_tol = 1e-3;
    sectan::stepper<double, law> a(law{7.9e-5, 2.0}, 6.0, o);
    for (int k = 0; k < 300; ++k) a.step(0.1, 4e-3);
    const auto cp = a.checkpoint();
    CHECK(cp.lower.y == a.lower());
    CHECK(cp.upper.y == a.upper());
    CHECK(cp.lower.t == a.time());
    sectan::stepper<double, law> b = a; // a copy steps on exactly as the original
    for (int k = 0; k < 300; ++k) {
        a.step(0.1, k < 150 ? 2e-3 : 5e-3);
        b.step(0.1, k < 150 ? 2e-3 : 5e-3);
    }
    CHECK(a.lower() == b.lower());
    CHECK(a.upper() == b.upper());
    const double lo = a.lower(), hi = a.upper(), t = a.time();
    b.restore(cp); // back 300 steps, then the same 300 steps again
    for (int k = 0; k < 300; ++k) b.step(0.1, k < 150 ? 2e-3 : 5e-3);
    CHECK(b.lower() == lo);
    CHECK(b.upper() == hi);
    CHECK(b.time() == t);
    // A closed-form forcing step and the linear-forcing step go through the trackers.
    a.step(1.0, sectan::forcing::sinusoid<double>{1e-3, 0.3, 0.0});
    a.step(0.5, 3e-3, 4e-3);
    CHECK(a.time() == Catch::Approx(t + 1.5));
    CHECK(a.lower() <= a.upper());
    a.set_resistance(law{9e-5, 2.0});
    CHECK(a.lower() <= a.upper());
    for (int k = 0; k < 100; ++k) a.step(0.1, 4e-3);
    CHECK(a.upper() - a.lower() <= 1e-3);
    // Bad input leaves the state as it was.
    const double l2 = a.lower();
    CHECK_THROWS_AS(a.step(0.1, std::nan("")), sectan::invalid_argument);
    CHECK_THROWS_AS(a.step(-0.1, 1e-3), sectan::invalid_argument);
    CHECK(a.lower() == l2);
}
