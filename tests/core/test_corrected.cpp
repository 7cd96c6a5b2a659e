// The corrected bracket order (options.order = bracket_order::corrected, engine/defect.hpp):
// Example 1 against its exact solution, a containment campaign on random smooth problems
// against the independent integrator of reference.hpp, the fallbacks, the parts round trip, and
// the measured step exponent (a printout and a bound on counts, not a timing).
#include "example1.hpp"
#include "log_slope.hpp"
#include "reference.hpp"
#include "sectan_catch.hpp"

#include <sectan/sectan.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace {

using real = reference::real;

sectan::options corrected(double tol) {
    sectan::options o;
    o.width_tol = tol;
    o.order = sectan::bracket_order::corrected;
    return o;
}

// No second_derivative / third_derivative_bound: the corrected order is unavailable.
struct plain_square {
    double value(double y) const { return y * y; }
    double derivative(double y) const { return 2 * y; }
    sectan::curvature curvature_on(double, double) const { return sectan::curvature::convex; }
};

} // namespace

TEST_CASE("corrected order: Example 1 contains the exact solution and meets width_tol", "[core]") {
    const sectan::power_law r{1.0, 2.0};
    const sectan::forcing::polynomial<double> poly{{1.0, 0.0, 1.0}};
    const auto lambda = [](double t) { return t * t + 1; };
    for (double tol : {1e-3, 1e-5, 1e-7, 1e-9}) {
        const auto a = sectan::solve(r, poly, 0.0, 4.0, 4.0, corrected(tol));
        const auto b = sectan::solve(r, lambda, 0.0, 4.0, 4.0, corrected(tol));
        CHECK(!a.corrected_steps().empty());
        CHECK(!b.corrected_steps().empty());
        CHECK(a.max_width() <= tol);
        CHECK(b.max_width() <= tol);
        double widest = 0;
        auto contains = [&](const auto& s, double t, double y) {
            const double slack = 1e-13 * (1 + std::abs(y)); // exact() itself rounds
            INFO("width_tol " << tol << ", t = " << t);
            CHECK(s.lower(t) <= y + slack);
            CHECK(y - slack <= s.upper(t));
            widest = std::max(widest, s.upper(t) - s.lower(t));
        };
        for (int i = 0; i <= 400; ++i) {
            const double t = 4.0 * i / 400, y = example1::exact(t);
            contains(a, t, y);
            contains(b, t, y);
        }
        CHECK(widest <= tol);
        // Vectorised evaluation is the intersection too.
        Eigen::ArrayXd ts = Eigen::ArrayXd::LinSpaced(97, 0.0, 4.0);
        const Eigen::ArrayXd lo = a.lower(ts), hi = a.upper(ts);
        for (Eigen::Index i = 0; i < ts.size(); ++i) {
            CHECK(lo(i) == a.lower(ts(i)));
            CHECK(hi(i) == a.upper(ts(i)));
        }
    }
}

TEST_CASE("corrected order: random smooth problems, the reference solution lies in every bracket", "[core][property]") {
    // power_law d y^l (l in [1.6, 3.5]) and signed_power_law, forcing polynomial, constant +
    // sinusoid, or a plain lambda (resampled); width_tol 1e-3 .. 1e-8; speeds kept away from 0
    // (R''' of y^l is unbounded there for l < 3: the order falls back, tested below).
    // SECTAN_CORRECTED_COUNT / SECTAN_CORRECTED_SEED in the environment run other campaigns.
    const char* count_env = std::getenv("SECTAN_CORRECTED_COUNT");
    const char* seed_env = std::getenv("SECTAN_CORRECTED_SEED");
    const int count = count_env != nullptr && *count_env != '\0' ? std::atoi(count_env) : 240;
    std::mt19937_64 rng(seed_env != nullptr && *seed_env != '\0' ? std::strtoull(seed_env, nullptr, 10) : 20261218);
    auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    int problems = 0, violations = 0, ran_corrected = 0, over_tol = 0;
    for (int n = 0; n < count; ++n) {
        const double d = std::exp(uni(std::log(0.2), std::log(5.0))), l = uni(1.6, 3.5);
        const double t_end = uni(0.5, 8.0), tol = std::pow(10.0, -uni(3.0, 8.0));
        const int kind = n % 3;
        const double c = uni(1.0, 6.0), A = uni(0.1, 0.9) * c, w = uni(0.2, 4.0), ph = uni(0, 6.28), s1 = uni(-0.3, 0.5);
        const double y0 = std::pow(c / d, 1 / l) * uni(0.3, 2.5);
        auto fval = [&](double t) {
            if (kind == 0) return c + s1 * t + 0.05 * t * t;
            return c + A * std::sin(w * t + ph);
        };
        const bool is_signed = n % 4 == 3;
        auto rval = [&](real y) { return real(d) * std::pow(std::abs(y), real(l)) * (y < 0 ? -1 : 1); };
        std::vector<double> ts;
        for (int i = 0; i < 30; ++i) ts.push_back(uni(0.0, t_end));
        ts.push_back(t_end);
        std::sort(ts.begin(), ts.end());
        const auto ref = reference::integrate([&](real t, real y) { return real(fval(double(t))) - rval(y); }, real(0), real(y0),
                                              std::vector<real>(ts.begin(), ts.end()), {});
        auto check = [&](const auto& sol) {
            ++problems;
            ran_corrected += sol.corrected_steps().empty() ? 0 : 1;
            over_tol += sol.max_width() <= tol ? 0 : 1;
            for (std::size_t i = 0; i < ts.size(); ++i) {
                const real lo = sol.lower(ts[i]), hi = sol.upper(ts[i]);
                if (!(lo - ref[i].eps <= ref[i].y && ref[i].y <= hi + ref[i].eps)) {
                    ++violations;
                    std::printf("violation: problem %d (kind %d, d %.17g, l %.17g, y0 %.17g, t_end %.17g, tol %.3g) t = %.17g: "
                                "%.17g <= %.17Lg <= %.17g\n",
                                n, kind, d, l, y0, t_end, tol, ts[i], double(lo), ref[i].y, double(hi));
                    break;
                }
            }
        };
        auto run = [&](const auto& res) {
            if (kind == 0) {
                check(sectan::solve(res, sectan::forcing::polynomial<double>{{c, s1, 0.05}}, 0.0, y0, t_end, corrected(tol)));
            } else if (kind == 1) {
                const auto f = sectan::forcing::constant<double>{c} + sectan::forcing::sinusoid<double>{A, w, ph};
                check(sectan::solve(res, f, 0.0, y0, t_end, corrected(tol)));
            } else {
                check(sectan::solve(res, [&](double t) { return fval(t); }, 0.0, y0, t_end, corrected(tol)));
            }
        };
        if (is_signed)
            run(sectan::signed_power_law{d, l});
        else
            run(sectan::power_law{d, l});
    }
    std::printf("corrected campaign: %d problems, %d ran the corrected order, %d over width_tol, %d violations\n", problems,
                ran_corrected, over_tol, violations);
    CHECK(violations == 0);
    CHECK(over_tol == 0);
    CHECK(ran_corrected >= problems * 9 / 10); // the campaign exercises the order, not its fallback
}

TEST_CASE("corrected order falls back to the linear order, bit for bit, where it does not apply", "[core]") {
    const auto f = [](double t) { return t * t + 1; };
    sectan::options lin;
    lin.width_tol = 1e-5;
    // No R'' members.
    const auto a = sectan::solve(plain_square{}, f, 0.0, 4.0, 4.0, lin);
    const auto b = sectan::solve(plain_square{}, f, 0.0, 4.0, 4.0, corrected(1e-5));
    CHECK(b.corrected_steps().empty());
    for (double t = 0; t <= 4.0; t += 0.125) {
        CHECK(a.lower(t) == b.lower(t));
        CHECK(a.upper(t) == b.upper(t));
    }
    // Coasting to rest with l = 0.5 (y = (1 - t/2)^2, at rest from t = 2): R''' is unbounded at
    // 0, no step can be validated there; the linear order answers, and meets width_tol.
    const sectan::power_law r{1.0, 0.5};
    const auto c = sectan::solve(r, sectan::forcing::constant<double>{0.0}, 0.0, 1.0, 4.0, corrected(1e-4));
    auto lin2 = lin;
    lin2.width_tol = 1e-4;
    const auto e = sectan::solve(r, sectan::forcing::constant<double>{0.0}, 0.0, 1.0, 4.0, lin2);
    CHECK(c.corrected_steps().empty());
    CHECK(c.max_width() <= 1e-4);
    CHECK(c.lower(1.5) == e.lower(1.5));
    // Explicit edges: the linear order.
    sectan::options ex = corrected(1e-5);
    ex.width_tol.reset();
    ex.edges = {1.2, 2.0, 4.0};
    CHECK(sectan::solve(sectan::power_law{1.0, 2.0}, f, 0.0, 4.0, 4.0, ex).corrected_steps().empty());
}

TEST_CASE("corrected order: the automatic rule, and parts round trip with the corrected steps", "[core]") {
    const sectan::power_law r{1.0, 2.0};
    const sectan::forcing::polynomial<double> f{{1.0, 0.0, 1.0}};
    sectan::options au;
    au.order = sectan::bracket_order::automatic;
    au.width_tol = 1e-2;
    CHECK(sectan::solve(r, f, 0.0, 4.0, 4.0, au).corrected_steps().empty());
    au.width_tol = 1e-3;
    const auto s = sectan::solve(r, f, 0.0, 4.0, 4.0, au);
    CHECK(!s.corrected_steps().empty());
    using S = std::remove_cvref_t<decltype(s)>;
    const S back = S::from_parts(s.parts());
    for (double t = 0; t <= 4.0; t += 0.0625) {
        CHECK(back.lower(t) == s.lower(t));
        CHECK(back.upper(t) == s.upper(t));
    }
    auto p = s.parts();
    p.corrected[1].t_start += 1e-3;
    CHECK_THROWS_WITH(S::from_parts(p), SECTAN_CATCH_CONTAINS("corrected step 1"));
}

TEST_CASE("corrected order: steps grow like width_tol^-1/3, against the linear order's ^-1/2", "[core]") {
    // Example 1 with the forcing as a lambda (resampled), the benchmark's workload.
    const sectan::power_law r{1.0, 2.0};
    const auto f = [](double t) { return t * t + 1; };
    const std::vector<double> tols = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9};
    std::vector<double> n_lin, n_cor;
    for (double tol : tols) {
        sectan::options lin;
        lin.width_tol = tol;
        const auto a = sectan::solve(r, f, 0.0, 4.0, 4.0, lin);
        const auto b = sectan::solve(r, f, 0.0, 4.0, 4.0, corrected(tol));
        REQUIRE(!b.corrected_steps().empty());
        n_lin.push_back(double(std::max(a.segments(sectan::bound::lower).size(), a.segments(sectan::bound::upper).size())));
        n_cor.push_back(double(b.corrected_steps().size()));
        std::printf("example 1 (lambda), width_tol %.0e: segments linear %6.0f, corrected steps %5.0f (+ %zu coarse segments)\n",
                    tol, n_lin.back(), n_cor.back(), b.segments(sectan::bound::upper).size());
    }
    const double el = test_fit::log_slope(tols, n_lin), ec = test_fit::log_slope(tols, n_cor);
    std::printf("step exponent (count ~ width_tol^-e): linear %.3f, corrected %.3f\n", el, ec);
    CHECK(el > 0.4);
    CHECK(ec < 0.4);
}
