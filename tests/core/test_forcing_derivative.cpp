// Enclosures of F' and F'' (engine/forcing_derivative.hpp) and their use by the crossing search:
// each local model's enclosure contains the derivative computed in long double from the model's
// own parameters, a user model's derivative_range_on is called and keeps the bracket, and a NaN
// from it is refused by name.
#include "sectan_catch.hpp"

#include "enclosure_check.hpp"
#include "example1.hpp"

#include <sectan/engine/forcing_derivative.hpp>
#include <sectan/sectan.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace sf = sectan::forcing;
using sectan::detail::forcing_derivative_known;
using sectan::detail::forcing_derivative_on;

namespace {

using ld = long double;

/// forcing_derivative_on<K>(g, t1, t2) contains d(t) (the exact K-th derivative, in long double)
/// at 2,001 times of [t1, t2], and is not absurdly wider than their hull.
template <int K, class G, class D>
void check_derivative(const std::string& name, const G& g, D d, double t1, double t2) {
    check_encloses(name + " F^(" + std::to_string(K) + ")", forcing_derivative_on<K>(g, t1, t2), [&](double t) { return ld(d(t)); }, t1, t2, 2000);
}

/// The value of a polynomial's K-th derivative, in long double.
ld polynomial_derivative(const std::vector<double>& c, double t_ref, int k, double t) {
    const ld x = ld(t) - ld(t_ref);
    ld p = 0;
    for (std::size_t n = c.size(); n-- > static_cast<std::size_t>(k);) {
        ld f = 1;
        for (int j = 0; j < k; ++j) f *= ld(n - static_cast<std::size_t>(j));
        p = p * x + f * ld(c[n]);
    }
    return p;
}

/// A plain ForcingModel around a polynomial (no local(): the engine sees it through forcing_ref),
/// with or without derivative_range_on; `calls` counts its uses.
template <bool WithSlope>
struct user_polynomial {
    using scalar_type = double;
    sf::polynomial<double> p;
    int* calls = nullptr;
    bool nan = false;
    [[nodiscard]] double operator()(double t) const { return p(t); }
    [[nodiscard]] double response(double a, double tk, double tau) const { return p.response(a, tk, tau); }
    [[nodiscard]] sectan::range<double> range_on(double t1, double t2) const { return p.range_on(t1, t2); }
    [[nodiscard]] double next_break(double t) const { return p.next_break(t); }
    [[nodiscard]] double band(double t) const { return p.band(t); }
    [[nodiscard]] sectan::range<double> derivative_range_on(double t1, double t2) const
        requires WithSlope
    {
        ++*calls;
        if (nan) return {std::numeric_limits<double>::quiet_NaN(), 0.0};
        return forcing_derivative_on<1>(p, t1, t2);
    }
};

} // namespace

TEST_CASE("forcing_derivative_on: F' and F'' of every local model contain the exact derivatives", "[core]") {
    SECTION("polynomial (through its local model, as the engine sees it)") {
        const std::vector<double> c{1.0, -2.0, 0.5, 0.25, -0.03};
        const sf::polynomial<double> p{c, 0.7};
        for (auto [t1, t2] : {std::pair{-1.0, 3.0}, std::pair{1.1, 1.1001}, std::pair{2.5, 2.5}}) {
            const auto g = p.local(t1);
            check_derivative<1>("polynomial", g, [&](double t) { return polynomial_derivative(c, 0.7, 1, t); }, t1, t2);
            check_derivative<2>("polynomial", g, [&](double t) { return polynomial_derivative(c, 0.7, 2, t); }, t1, t2);
        }
    }
    SECTION("sinusoid: peaks inside, monotone, negative amplitude, fast, large phase") {
        struct sin_case {
            double amp, omega, phase, t1, t2;
        };
        for (const sin_case s : {sin_case{1.3, 2.0, 0.4, 0.0, 1.0}, sin_case{1.3, 2.0, 0.4, 0.9, 1.4}, sin_case{-0.8, 7.0, 2.0, 0.3, 0.9},
                                 sin_case{0.7, 300.0, 1.0, 0.0, 0.05}, sin_case{2.0, 0.5, 40.0, -3.0, 3.0}, sin_case{1.0, 1.0, 0.0, 0.0, 20.0}}) {
            const sf::sinusoid<double> f{s.amp, s.omega, s.phase};
            const ld a = s.amp, w = s.omega, ph = s.phase;
            check_derivative<1>("sinusoid", f, [&](double t) { return a * w * std::cos(w * ld(t) + ph); }, s.t1, s.t2);
            check_derivative<2>("sinusoid", f, [&](double t) { return -a * w * w * std::sin(w * ld(t) + ph); }, s.t1, s.t2);
        }
    }
    SECTION("constant, linear, a sampled-thrust table's line") {
        check_derivative<1>("constant", sf::constant{-1.5}, [](double) { return ld(0); }, 0.0, 3.0);
        check_derivative<1>("linear", sf::linear{2.0, -3.0, 0.5}, [](double) { return ld(-3); }, -1.0, 4.0);
        check_derivative<2>("linear", sf::linear{2.0, -3.0, 0.5}, [](double) { return ld(0); }, -1.0, 4.0);
        const sf::piecewise_linear<double> pl{{0.0, 1.0, 4.0}, {1.0, 3.0, -2.0}};
        const auto line = pl.local(2.0);
        check_derivative<1>("piecewise_linear piece", line, [&](double) { return ld(line.slope); }, 1.5, 3.5);
    }
    SECTION("a resampled callable's cubic pieces") {
        auto f = [](double t) { return 1.0 + std::sin(3 * t) * std::exp(-t / 2) + 0.1 * t * t; };
        const sf::sampled<double> s(f, 0.0, 4.0, 1e-6);
        int pieces = 0;
        for (double tk = 0.0; tk < 4.0 && pieces < 30; tk = s.next_break(tk), ++pieces) {
            const auto g = s.local(tk);
            const double t2 = std::min(s.next_break(tk), 4.0);
            const ld c1 = g.c[1], c2 = g.c[2], c3 = g.c[3];
            auto d1 = [&](double t) {
                const ld x = ld(t) - ld(g.t0);
                return c1 + (2 * c2 + 3 * c3 * x) * x;
            };
            auto d2 = [&](double t) { return 2 * c2 + 6 * c3 * (ld(t) - ld(g.t0)); };
            check_derivative<1>("sampled piece", g, d1, tk, t2);
            check_derivative<2>("sampled piece", g, d2, tk, t2);
            check_derivative<1>("sampled piece, inner slab", g, d1, tk + (t2 - tk) / 3, tk + (t2 - tk) / 2);
        }
        CHECK(pieces > 3);
    }
    SECTION("sums and scalings") {
        const auto sum = sf::constant{1.0} + sf::sinusoid{2.0, 5.0, 0.3};
        check_derivative<1>("sum", sum, [](double t) { return 10 * std::cos(5 * ld(t) + 0.3L); }, 0.0, 2.0);
        const auto scaled = -3.0 * sf::sinusoid{1.0, 1.0};
        check_derivative<1>("scaled", scaled, [](double t) { return -3 * std::cos(ld(t)); }, 0.0, 2.0);
        check_derivative<2>("scaled", scaled, [](double t) { return 3 * std::sin(ld(t)); }, 0.0, 2.0);
    }
}

TEST_CASE("forcing_derivative_known: which local models the crossing search encloses y' for", "[core]") {
    STATIC_REQUIRE(forcing_derivative_known<1, sf::constant<double>>());
    STATIC_REQUIRE(forcing_derivative_known<1, sf::sinusoid<double>>());
    STATIC_REQUIRE(forcing_derivative_known<1, sectan::detail::polynomial_at<double>>());
    STATIC_REQUIRE(forcing_derivative_known<1, sf::sampled<double>::piece>());
    STATIC_REQUIRE(forcing_derivative_known<1, sectan::detail::table_line<double>>());
    STATIC_REQUIRE(forcing_derivative_known<1, decltype(sf::constant{1.0} + 2.0 * sf::sinusoid{1.0, 1.0})>());
    STATIC_REQUIRE(forcing_derivative_known<1, sectan::detail::forcing_ref<user_polynomial<true>>>());
    STATIC_REQUIRE(forcing_derivative_known<2, sf::sampled<double>::piece>());
    // Unknown: an exponential (no enclosure written), a sum with one, a user model without the member.
    STATIC_REQUIRE(!forcing_derivative_known<1, sf::exponential<double>>());
    STATIC_REQUIRE(!forcing_derivative_known<1, decltype(sf::constant{1.0} + sf::exponential{1.0, 1.0})>());
    STATIC_REQUIRE(!forcing_derivative_known<1, sectan::detail::forcing_ref<user_polynomial<false>>>());
    STATIC_REQUIRE(!forcing_derivative_known<2, sectan::detail::forcing_ref<user_polynomial<true>>>());
}

TEST_CASE("crossing search: a user model's derivative_range_on is used and keeps the bracket", "[core]") {
    // Example 1 through two user models that differ only in derivative_range_on.
    const sf::polynomial<double> p{{1.0, 0.0, 1.0}};
    for (double tol : {1e-2, 1e-4}) {
        sectan::options o;
        o.width_tol = tol;
        int calls = 0;
        const auto with = sectan::solve(sectan::power_law{1.0, 2.0}, user_polynomial<true>{p, &calls}, 0.0, 4.0, 4.0, o);
        const auto without = sectan::solve(sectan::power_law{1.0, 2.0}, user_polynomial<false>{p}, 0.0, 4.0, 4.0, o);
        INFO("width_tol " << tol << ": derivative_range_on called " << calls << " times");
        CHECK(calls > 0);
        for (int i = 0; i <= 400; ++i) {
            const double t = 4.0 * i / 400, y = example1::exact(t);
            INFO("t = " << t);
            REQUIRE(with.lower(t) <= y);
            REQUIRE(y <= with.upper(t));
        }
        CHECK(with.max_width() <= tol);
        // The crossings are Newton's roots either way: the same segments.
        for (auto b : {sectan::bound::lower, sectan::bound::upper}) CHECK(with.segments(b).size() == without.segments(b).size());
    }
    SECTION("a NaN enclosure is refused, naming the member") {
        int calls = 0;
        user_polynomial<true> bad{p, &calls};
        bad.nan = true;
        sectan::options o;
        o.width_tol = 1e-3;
        REQUIRE_THROWS_AS(sectan::solve(sectan::power_law{1.0, 2.0}, bad, 0.0, 4.0, 4.0, o), sectan::forcing_error);
        REQUIRE_THROWS_WITH(sectan::solve(sectan::power_law{1.0, 2.0}, bad, 0.0, 4.0, 4.0, o), SECTAN_CATCH_CONTAINS("derivative_range_on"));
    }
}
