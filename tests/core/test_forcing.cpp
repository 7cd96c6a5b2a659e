// Forcing families: values, the closed-form response(a, tk, tau) against an independent
// quadrature of integral_0^tau exp(-a (tau - s)) F(tk + s) ds (long double, composite 5-point
// Gauss-Legendre on panels much finer than every time scale), range_on enclosures, break_times,
// and the resampling of a plain callable.
#include "sectan_catch.hpp"

#include "enclosure_check.hpp"

#include <sectan/sectan.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using Catch::Matchers::WithinAbs;
namespace sf = sectan::forcing;

namespace {

using ld = long double;

/// integral_0^tau exp(-a (tau - s)) g(tk + s) ds, with panels finer than 1/8 of every time scale.
template <class G>
ld quadrature(const G& g, ld a, ld tk, ld tau, ld rate_scale) {
    constexpr ld x1 = 0.538469310105683091036314420700L, w1 = 0.478628670499366468041291514836L;
    constexpr ld x2 = 0.906179845938663992797626878299L, w2 = 0.236926885056189087514264040720L;
    constexpr ld w0 = 0.568888888888888888888888888889L;
    const ld span = (std::abs(a) + rate_scale) * tau;
    const int n = std::max(16, static_cast<int>(std::ceil(16 * span)));
    const ld h = tau / n;
    ld sum = 0;
    for (int i = 0; i < n; ++i) {
        const ld m = (i + 0.5L) * h, r = h / 2;
        auto f = [&](ld s) { return std::exp(-a * (tau - s)) * ld(g(tk + s)); };
        sum += r * (w0 * f(m) + w1 * (f(m - r * x1) + f(m + r * x1)) + w2 * (f(m - r * x2) + f(m + r * x2)));
    }
    return sum;
}

/// |F| * I0 on the window: the size the response's error is relative to.
template <class G>
ld scale_of(const G& g, ld a, ld tk, ld tau) {
    ld m = 0;
    for (int i = 0; i <= 200; ++i) m = std::max(m, std::abs(ld(g(tk + tau * i / 200))));
    const ld i0 = a * tau == 0 ? tau : -std::expm1(-a * tau) / a;
    return m * i0;
}

/// response(a, tk, tau) of the double model against the quadrature of its long double twin
/// (or of the same callable when `twin` evaluates in double).
template <class F, class Twin>
void check_response(const std::string& name, const F& f, const Twin& twin, ld rate_scale, double tk0 = 0.0) {
    for (double a : {0.0, 1e-12, 1e-6, 0.5, 3.0, 50.0, 1e3, -0.7, -3.0}) {
        for (double tau : {1e-9, 1e-3, 0.4, 2.5}) {
            for (double tk : {tk0, tk0 + 0.37}) {
                if (a < 0 && -a * tau > 8) continue;
                const ld q = quadrature(twin, a, tk, tau, rate_scale);
                const ld s = scale_of(twin, a, tk, tau);
                const double got = f.response(a, tk, tau);
                INFO(name << ": a = " << a << ", tk = " << tk << ", tau = " << tau << ", quadrature = " << double(q) << ", scale = " << double(s));
                CHECK(std::abs(ld(got) - q) <= 1e-12L * s + 1e-300L);
            }
        }
    }
}

/// range_on(t1, t2) contains the sampled values of f on [t1, t2].
template <class F>
void check_range(const std::string& name, const F& f, double t1, double t2) {
    check_encloses(name, f.range_on(t1, t2), [&](double t) { return double(f(t)); }, t1, t2, 4000);
}

} // namespace

TEST_CASE("forcing values", "[core]") {
    CHECK(sf::constant{2.5}(7.0) == 2.5);
    const sf::polynomial<double> p{{1.0, -2.0, 0.5}, 1.0}; // 1 - 2 (t-1) + 0.5 (t-1)^2
    CHECK_THAT(p(3.0), WithinAbs(1 - 4 + 2, 1e-15));
    CHECK_THAT((sf::sinusoid{2.0, 3.0, 0.5})(0.7), WithinAbs(2 * std::sin(2.1 + 0.5), 1e-15));
    CHECK_THAT((sf::exponential{1.5, -0.4})(2.0), WithinAbs(1.5 * std::exp(-0.8), 1e-15));
    const sf::piecewise_constant<double> pc{{1.0, 2.0, 3.0}, {5.0, 6.0, 7.0}};
    CHECK(pc(0.0) == 5.0); // values[0] before times[0]
    CHECK(pc(1.0) == 5.0);
    CHECK(pc(1.999) == 5.0);
    CHECK(pc(2.0) == 6.0); // held on [times[i], times[i+1])
    CHECK(pc(3.0) == 7.0);
    CHECK(pc(99.0) == 7.0);
    const sf::piecewise_linear<double> pl{{1.0, 2.0, 4.0}, {0.0, 2.0, -2.0}};
    CHECK(pl(0.0) == 0.0);
    CHECK_THAT(pl(1.5), WithinAbs(1.0, 1e-15));
    CHECK_THAT(pl(3.0), WithinAbs(0.0, 1e-15));
    CHECK(pl(5.0) == -2.0);
    const auto s = sf::constant{1.0} + 2.0 * sf::sinusoid{1.0, 1.0} + sf::exponential{1.0, 0.0} * 3.0;
    CHECK_THAT(s(0.5), WithinAbs(1 + 2 * std::sin(0.5) + 3, 1e-15));
}

TEST_CASE("response(a, tk, tau) of every closed form against quadrature", "[core]") {
    SECTION("constant") { check_response("constant", sf::constant{2.5}, sf::constant<ld>{2.5L}, 0); }
    SECTION("polynomial, degree 3 and 7, with t_ref") {
        check_response("poly3", sf::polynomial<double>{{1.0, -2.0, 0.5, 0.25}, 0.7}, sf::polynomial<ld>{{1.0L, -2.0L, 0.5L, 0.25L}, 0.7L}, 1);
        const std::vector<double> c = {0.3, -1.0, 0.8, 0.1, -0.2, 0.05, 0.01, -0.003};
        const std::vector<ld> cl(c.begin(), c.end());
        check_response("poly7", sf::polynomial<double>{c, -0.5}, sf::polynomial<ld>{cl, -0.5L}, 2, 1.1);
    }
    SECTION("sinusoid, slow and fast (omega = 300)") {
        check_response("sin", sf::sinusoid{1.3, 2.0, 0.4}, sf::sinusoid<ld>{1.3L, 2.0L, 0.4L}, 2);
        check_response("sin fast", sf::sinusoid{0.7, 300.0, 1.0}, sf::sinusoid<ld>{0.7L, 300.0L, 1.0L}, 300);
        check_response("sin omega 0", sf::sinusoid{0.7, 0.0, 1.0}, sf::sinusoid<ld>{0.7L, 0.0L, 1.0L}, 0);
    }
    SECTION("exponential, including rate = -a") {
        check_response("exp decay", sf::exponential{1.5, -0.8}, sf::exponential<ld>{1.5L, -0.8L}, 0.8);
        check_response("exp growth", sf::exponential{1.0, 0.3}, sf::exponential<ld>{1.0L, 0.3L}, 0.3);
        for (double a : {0.5, 3.0, -0.7}) {
            // Resonance: integrand A e^{r tk} e^{-a tau}... the closed form is A e^{r (tk + tau)} tau.
            const sf::exponential<double> f{2.0, -a};
            for (double tau : {1e-6, 0.3, 2.0}) {
                const double tk = 0.4;
                const ld q = quadrature(sf::exponential<ld>{2.0L, ld(-a)}, a, tk, tau, std::abs(a));
                CHECK(std::abs(ld(f.response(a, tk, tau)) - q) <= 1e-12L * std::abs(q));
                CHECK_THAT(f.response(a, tk, tau), WithinAbs(2.0 * std::exp(-a * (tk + tau)) * tau, 1e-13 * tau * 2 * std::exp(std::abs(a) * 3)));
            }
        }
    }
    SECTION("piecewise constant and linear, inside one piece, before the first and after the last time") {
        const std::vector<double> ts = {0.0, 1.0, 4.0}, vs = {1.0, 3.0, -2.0};
        const std::vector<ld> tl(ts.begin(), ts.end()), vl(vs.begin(), vs.end());
        const sf::piecewise_constant<double> pc{ts, vs};
        const sf::piecewise_linear<double> pl{ts, vs};
        const sf::piecewise_constant<ld> pcl{tl, vl};
        const sf::piecewise_linear<ld> pll{tl, vl};
        for (auto [tk, tau] : {std::pair{1.2, 2.5}, std::pair{0.1, 0.85}, std::pair{-3.0, 2.9}, std::pair{4.0, 3.0}, std::pair{5.5, 1e-7}}) {
            for (double a : {0.0, 1e-9, 0.8, 40.0, -1.5}) {
                INFO("tk = " << tk << ", tau = " << tau << ", a = " << a);
                const ld s = scale_of(pcl, a, tk, tau) + scale_of(pll, a, tk, tau);
                CHECK(std::abs(ld(pc.response(a, tk, tau)) - quadrature(pcl, a, tk, tau, 1)) <= 1e-12L * s);
                CHECK(std::abs(ld(pl.response(a, tk, tau)) - quadrature(pll, a, tk, tau, 1)) <= 1e-12L * s);
            }
        }
    }
    SECTION("sums and scalings") {
        const auto f = sf::constant{1.0} + sf::sinusoid{2.0, 5.0, 0.3} + 1.5 * sf::exponential{1.0, -0.5};
        const auto fl = sf::constant<ld>{1.0L} + sf::sinusoid<ld>{2.0L, 5.0L, 0.3L} + 1.5L * sf::exponential<ld>{1.0L, -0.5L};
        check_response("sum", f, fl, 5);
        check_response("scaled", sf::polynomial<double>{{0.0, 1.0}} * -2.0, sf::polynomial<ld>{{0.0L, 1.0L}} * -2.0L, 1);
    }
}

TEST_CASE("range_on encloses the sampled values", "[core]") {
    check_range("constant", sf::constant{-1.5}, 0.0, 3.0);
    check_range("polynomial", sf::polynomial<double>{{1.0, -2.0, 0.5, 0.25}, 0.7}, -1.0, 3.0);
    check_range("polynomial narrow", sf::polynomial<double>{{1.0, -2.0, 0.5, 0.25}, 0.7}, 1.1, 1.1001);
    const sf::sinusoid<double> s{1.3, 2.0, 0.4};
    check_range("sinusoid peak inside", s, 0.0, 1.0);
    check_range("sinusoid monotone", s, 0.9, 1.4);
    check_range("sinusoid negative amplitude", sf::sinusoid{-0.8, 7.0, 2.0}, 0.3, 0.9);
    check_range("sinusoid fast", sf::sinusoid{0.7, 300.0, 1.0}, 0.0, 0.05);
    const auto full = s.range_on(0.0, 10.0);
    CHECK_THAT(full.lo, WithinAbs(-1.3, 1e-12));
    CHECK_THAT(full.hi, WithinAbs(1.3, 1e-12));
    check_range("exponential", sf::exponential{-2.0, 0.9}, -1.0, 2.0);
    const sf::piecewise_linear<double> pl{{0.0, 1.0, 4.0}, {1.0, 3.0, -2.0}};
    check_range("piecewise_linear piece", pl, 1.5, 3.5);
    check_range("piecewise_linear held", pl, 4.5, 9.0);
    check_range("piecewise_constant piece", sf::piecewise_constant<double>{{0.0, 1.0}, {2.0, -1.0}}, 1.0, 5.0);
    check_range("sum", sf::constant{1.0} + sf::sinusoid{2.0, 5.0, 0.3} + 1.5 * sf::exponential{1.0, -0.5}, 0.0, 2.0);
    check_range("scaled", -3.0 * sf::sinusoid{1.0, 1.0}, 0.0, 2.0);
}

TEST_CASE("break_times: the jumps of F or F' strictly inside (t0, t1)", "[core]") {
    const sf::piecewise_constant<double> pc{{1.0, 2.0, 3.0}, {5.0, 6.0, 7.0}};
    // values[0] also holds before times[0], so times[0] is not a jump.
    CHECK(sectan::break_times(pc, 0.0, 2.5) == std::vector<double>{2.0});
    CHECK(sectan::break_times(pc, 0.0, 10.0) == std::vector<double>{2.0, 3.0});
    CHECK(sectan::break_times(pc, 2.0, 3.0).empty()); // strictly inside
    const sf::piecewise_linear<double> pl{{1.0, 2.0, 4.0}, {0.0, 2.0, -2.0}};
    CHECK(sectan::break_times(pl, 0.0, 5.0) == std::vector<double>{1.0, 2.0, 4.0});
    CHECK(sectan::break_times(pl, 1.0, 4.0) == std::vector<double>{2.0});
    const auto sum = sf::piecewise_constant<double>{{0.5, 1.5}, {1.0, 2.0}} + 2.0 * sf::piecewise_linear<double>{{1.0, 2.0}, {0.0, 1.0}};
    CHECK(sectan::break_times(sum, 0.0, 3.0) == std::vector<double>{1.0, 1.5, 2.0});
    CHECK(sectan::break_times(sf::constant{1.0} + sf::sinusoid{1.0, 2.0}, 0.0, 100.0).empty());
    CHECK(sectan::break_times(sf::polynomial<double>{{1.0, 2.0}}, 0.0, 100.0).empty());
    auto lambda = [](double t) { return t < 1 ? 0.0 : 1.0; };
    CHECK(sectan::break_times(lambda, 0.0, 2.0).empty()); // plain callables: none known
}

TEST_CASE("a plain callable is resampled with a band that covers the interpolation error", "[core]") {
    auto f = [](double t) { return 1.0 + std::sin(3 * t) * std::exp(-t / 2) + 0.1 * t * t; };
    for (double tol : {1e-4, 1e-8}) {
        const sf::sampled<double> s(f, 0.0, 4.0, tol);
        double worst = 0;
        for (int i = 0; i <= 20000; ++i) {
            const double t = 4.0 * i / 20000;
            const double err = std::abs(s(t) - f(t));
            worst = std::max(worst, err / std::max(s.band(t), 1e-300));
            REQUIRE(err <= s.band(t));
            REQUIRE(s.band(t) <= tol);
        }
        // The response of the resampled model is the response of F within band * I0, on
        // every panel (a panel boundary is a break of the model).
        CHECK(s.panels() > 1);
        CHECK(sectan::break_times(s, 0.0, 4.0).size() == s.panels() - 1);
        int panels = 0;
        for (double tk = 0.0; tk < 4.0 && panels < 40; tk = s.next_break(tk), ++panels) {
            const double tau = std::min(s.next_break(tk), 4.0) - tk;
            for (double a : {0.0, 0.7, 20.0}) {
                const ld q = quadrature(f, a, tk, tau, 3);
                const ld i0 = a == 0 ? tau : -std::expm1(-a * tau) / a;
                INFO("tk = " << tk << ", tau = " << tau << ", a = " << a);
                CHECK(std::abs(ld(s.response(a, tk, tau)) - q) <= ld(s.band(tk)) * i0 + 1e-13L * scale_of(f, a, tk, tau));
            }
        }
        INFO("tol = " << tol << ": worst error / band = " << worst);
        CHECK(worst < 1.0);
    }
}
