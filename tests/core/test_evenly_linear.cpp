// solution::evaluate_evenly under forcing::piecewise_linear: the output recurrence y <- y E + G_m
// (G_m = G_0 + m D) on random problems (power laws l in [1.2, 3], signed and unsigned, rising and
// falling pieces, runs of 1,580 to 10^4 outputs a segment) against
//   - each segment's exact flow in long double (the bound the recurrence reproduces: its values
//     lie on the bound's side of it at the computed and at the exact time t_first + k dt; this
//     fails without the allowance),
//   - an independent long double integrator (the bracket holds the solution),
//   - lower(t)/upper(t) (within the run's allowance),
// and its errors (bad input leaves the outputs unchanged); and tables of +-1e6 through 0 (pointwise
// and evenly spaced values against their segments' exact flows, the bracket against the integrator).
#include "reference.hpp"
#include "sectan_catch.hpp"

#include <sectan/sectan.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

namespace {

using ld = long double;

/// phi_1(x) = (e^x - 1)/x and phi_2(x) = (e^x - 1 - x)/x^2, without cancellation.
ld phi(int j, ld x) {
    if (std::abs(x) > 0.5L) return j == 1 ? std::expm1(x) / x : (std::expm1(x) - x) / (x * x);
    ld sum = 0, term = j == 1 ? 1.0L : 0.5L; // x^k / (k + j)!
    for (int k = 0; k < 40; ++k) {
        sum += term;
        term *= x / ld(k + 1 + j);
    }
    return sum;
}

/// 10^4, or SECTAN_EVENLY_OUTPUTS_PER_SEGMENT (the asan preset: 300, where 10^4 takes 20 min).
Eigen::Index outputs_per_segment() {
    const char* e = std::getenv("SECTAN_EVENLY_OUTPUTS_PER_SEGMENT");
    return e && std::atol(e) >= 10 ? Eigen::Index(std::atol(e)) : Eigen::Index(10'000);
}

struct problem {
    bool is_signed;
    double d, l, y0, t_end;
    sectan::forcing::piecewise_linear<double> f;
    /// The piece [times[i], times[i+1]) holding t; times.size() before the first or after the last.
    [[nodiscard]] std::size_t piece(ld t) const {
        if (t < f.times.front()) return f.times.size();
        for (std::size_t i = 0; i + 1 < f.times.size(); ++i)
            if (t < f.times[i + 1]) return i;
        return f.times.size();
    }
    /// Slope of the exact interpolant on the piece holding t (0 where the end values are held).
    [[nodiscard]] ld slope(ld t) const {
        const std::size_t i = piece(t);
        return i == f.times.size() ? 0 : (ld(f.values[i + 1]) - f.values[i]) / (ld(f.times[i + 1]) - f.times[i]);
    }
    [[nodiscard]] ld forcing(ld t) const { // the exact interpolant, end values held
        if (t <= f.times.front()) return f.values.front();
        const std::size_t i = piece(t);
        return i == f.times.size() ? ld(f.values.back()) : ld(f.values[i]) + slope(t) * (t - f.times[i]);
    }
    [[nodiscard]] ld resistance(ld y) const {
        const ld r = d * std::pow(std::abs(y), ld(l));
        return is_signed && y < 0 ? -r : r;
    }
};

problem random_problem(std::mt19937& rng) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    problem p;
    p.is_signed = unit(rng) < 0.5;
    p.d = 0.2 + 1.8 * unit(rng);
    p.l = 1.2 + 1.8 * unit(rng);
    p.t_end = 20.0;
    const int pieces = 3 + static_cast<int>(3 * unit(rng));
    double t = 0;
    for (int i = 0; i <= pieces; ++i) {
        p.f.times.push_back(t);
        // Alternating rises and falls; through 0 for the signed law.
        const double v = (i % 2 ? 3.0 : 0.5) + 1.5 * unit(rng);
        p.f.values.push_back(p.is_signed ? v - 2.5 : v);
        t += p.t_end / pieces * (0.6 + 0.8 * unit(rng));
        if (t >= p.t_end) break;
    }
    p.y0 = p.is_signed ? 2.0 * unit(rng) - 1.0 : 2.0 * unit(rng);
    return p;
}

/// The exact flow of segment s's line under the exact forcing, at t (long double).
ld segment_exact(const problem& p, const sectan::segment<double>& s, ld t) {
    if (s.kind == sectan::motion::holding) return s.y_start;
    const ld a = s.slope, tau = t - ld(s.t_start), x = -a * tau;
    const ld g = p.forcing(s.t_start) - ld(s.intercept);
    return ld(s.y_start) * std::exp(x) + g * tau * phi(1, x) + p.slope(s.t_start) * tau * tau * phi(2, x);
}

} // namespace

TEST_CASE("evaluate_evenly under piecewise-linear forcing: the recurrence brackets the solution", "[evenly]") {
    std::mt19937 rng(151);
    const double u = std::numeric_limits<double>::epsilon();
    for (int trial = 0; trial < 12; ++trial) {
        const problem p = random_problem(rng);
        sectan::options o;
        o.width_tol = trial % 2 ? 1e-5 : 1e-3;
        o.order = sectan::bracket_order::linear;
        INFO("trial " << trial << ": signed " << p.is_signed << ", d = " << p.d << ", l = " << p.l << ", y0 = " << p.y0 << ", tol "
                      << *o.width_tol);
        const auto sol = p.is_signed ? sectan::solve(sectan::signed_power_law<double>{p.d, p.l}, p.f, 0.0, p.y0, p.t_end, o)
                                     : sectan::solve(sectan::power_law<double>{p.d, p.l}, p.f, 0.0, p.y0, p.t_end, o);
        // Runs of 10^4 outputs a segment on average (28-186 segments a bound at 1e-3), at least
        // 1,580 (318-1,897 at 1e-5, where n is capped).
        const auto& ls = sol.segments(sectan::bound::lower);
        const auto& us = sol.segments(sectan::bound::upper);
        const Eigen::Index n = std::min<Eigen::Index>(outputs_per_segment() * static_cast<Eigen::Index>(std::max(ls.size(), us.size())),
                                                      3'000'000);
        const double t_first = 0.01, dt = (p.t_end - t_first) / static_cast<double>(n - 1);
        Eigen::ArrayXd lo, hi;
        sol.evaluate_evenly(t_first, dt, n, lo, hi);
        REQUIRE(lo.size() == n);

        // Against each segment's exact flow, at the computed and the exact time.
        std::size_t kl = 0, ku = 0;
        Eigen::Index recurrence_values = 0, misses = 0;
        double worst_gap = 0;
        Eigen::Index start_l = 0, start_u = 0; // the first output in the current segments
        for (Eigen::Index k = 0; k < n; ++k) {
            const double t = sectan::numeric::multiply_add(static_cast<double>(k), dt, t_first); // as evaluate_evenly
            const ld t_exact = ld(t_first) + ld(k) * ld(dt);
            for (; kl + 1 < ls.size() && t >= ls[kl + 1].t_start; ++kl) start_l = k;
            for (; ku + 1 < us.size() && t >= us[ku + 1].t_start; ++ku) start_u = k;
            const double pl = sol.lower(t), pu = sol.upper(t);
            // A value the recurrence made (it differs from the pointwise one) also holds at the exact time.
            const bool rec_l = lo(k) != pl, rec_u = hi(k) != pu;
            recurrence_values += rec_l || rec_u;
            const bool ok = ld(lo(k)) <= segment_exact(p, ls[kl], t) && ld(hi(k)) >= segment_exact(p, us[ku], t) &&
                            (!rec_l || ld(lo(k)) <= segment_exact(p, ls[kl], t_exact)) && (!rec_u || ld(hi(k)) >= segment_exact(p, us[ku], t_exact));
            if (!ok && misses++ < 3) FAIL_CHECK("t = " << t << ": [" << lo(k) << ", " << hi(k) << "] is not on the bounds' sides of their segments' exact flows");
            // Within the run's allowance of the pointwise values: 32 u per step of the run's
            // magnitudes (y, G ~ F dt, m D ~ F' (run dt) dt), the time term and both segments' rounding.
            auto bound = [&](Eigen::Index start, double y, double rounding) {
                const double m = static_cast<double>(k - start) + 1.0;
                return 1e3 * u * m * (1.0 + std::abs(y) + 10.0 * dt * m) + 4.0 * rounding + 100.0 * sol.end_slack() * (1.0 + std::abs(y));
            };
            CHECK(std::abs(lo(k) - pl) <= bound(start_l, pl, ls[kl].rounding));
            CHECK(std::abs(hi(k) - pu) <= bound(start_u, pu, us[ku].rounding));
            worst_gap = std::max({worst_gap, std::abs(lo(k) - pl), std::abs(hi(k) - pu)});
        }
        CHECK(misses == 0);
        CHECK(recurrence_values > n / 2); // the recurrence ran
        CHECK(worst_gap < 1e-9);
        CHECK((hi - lo).maxCoeff() <= sol.max_width() + 1e-9);

        // Against an independent integrator, at every 997th output.
        std::vector<reference::real> outs;
        std::vector<Eigen::Index> at;
        for (Eigen::Index k = 0; k < n; k += 997) {
            outs.push_back(sectan::numeric::multiply_add(static_cast<double>(k), dt, t_first));
            at.push_back(k);
        }
        std::vector<reference::real> breaks(p.f.times.begin(), p.f.times.end());
        const auto ref = reference::integrate([&](ld tt, ld y) { return p.forcing(tt) - p.resistance(y); }, 0.0L, ld(p.y0), outs, breaks);
        for (std::size_t r = 0; r < ref.size(); ++r) {
            INFO("t = " << double(outs[r]));
            CHECK(ld(lo(at[r])) <= ref[r].y + ref[r].eps);
            CHECK(ld(hi(at[r])) >= ref[r].y - ref[r].eps);
        }
    }
}

TEST_CASE("evaluate_evenly under piecewise-linear forcing checks its input", "[evenly]") {
    sectan::options o;
    o.width_tol = 1e-4;
    o.order = sectan::bracket_order::linear;
    const sectan::forcing::piecewise_linear<double> f{{0.0, 2.0, 3.0}, {1.0, 4.0, 0.5}};
    const auto sol = sectan::solve(sectan::power_law<double>{1.0, 2.2}, f, 0.0, 0.5, 4.0, o);
    Eigen::ArrayXd lo, hi;
    sol.evaluate_evenly(0.0, 0.001, 4001, lo, hi);
    const Eigen::ArrayXd lo_before = lo, hi_before = hi;
    CHECK_THROWS_WITH(sol.evaluate_evenly(0.0, -0.001, 3, lo, hi), SECTAN_CATCH_CONTAINS("evaluate_evenly: dt = -0.001 must be finite and > 0"));
    CHECK_THROWS_WITH(sol.evaluate_evenly(0.0, 0.01, -2, lo, hi), SECTAN_CATCH_CONTAINS("evaluate_evenly: n = -2 must be >= 0"));
    CHECK_THROWS_WITH(sol.evaluate_evenly(0.0, 0.002, 4001, lo, hi), SECTAN_CATCH_CONTAINS("t = 8 is outside the solved interval [0, 4]"));
    CHECK((lo == lo_before).all()); // written whole or not at all
    CHECK((hi == hi_before).all());
}

namespace {

/// Values of sol (pointwise at `per_segment` interior times of every segment, and evaluate_evenly
/// at n times) on the wrong side of their segment's exact flow (segment_exact).
template <class Sol>
Eigen::Index wrong_side(const problem& p, const Sol& sol, double t0, int per_segment, Eigen::Index n) {
    Eigen::Index bad = 0;
    for (const auto b : {sectan::bound::lower, sectan::bound::upper}) {
        const ld sg = b == sectan::bound::lower ? -1.0L : 1.0L;
        for (const auto& s : sol.segments(b))
            for (int k = 1; k <= per_segment; ++k) {
                const double t = s.t_start + (s.t_end - s.t_start) * k / (per_segment + 1);
                if (!(t > s.t_start && t < s.t_end)) continue;
                const double v = b == sectan::bound::lower ? sol.lower(t) : sol.upper(t);
                bad += sg * (ld(v) - segment_exact(p, s, t)) < 0;
            }
    }
    Eigen::ArrayXd lo, hi;
    const double dt = (p.t_end - t0) / static_cast<double>(n);
    sol.evaluate_evenly(t0 + dt / 2, dt, n, lo, hi);
    const auto& ls = sol.segments(sectan::bound::lower);
    const auto& us = sol.segments(sectan::bound::upper);
    std::size_t kl = 0, ku = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
        const double t = sectan::numeric::multiply_add(static_cast<double>(k), dt, t0 + dt / 2);
        for (; kl + 1 < ls.size() && t >= ls[kl + 1].t_start; ++kl) {}
        for (; ku + 1 < us.size() && t >= us[ku + 1].t_start; ++ku) {}
        bad += ld(lo(k)) > segment_exact(p, ls[kl], t);
        bad += ld(hi(k)) < segment_exact(p, us[ku], t);
    }
    return bad;
}

} // namespace

// Table values of 1e6 where F passes through 0: local()'s line is rounded by u of the table
// values, not of F, so the segments' rounding allowance (built from F's range) does not cover it;
// the band piecewise_linear::local_rounding does. Without it the long ramp puts 2,137 (1e-3) and
// 38,343 (1e-6) values on the wrong side of their segments' exact flows.
TEST_CASE("piecewise-linear forcing with large table values through zero: the bounds hold under the exact interpolant", "[evenly]") {
    struct shape {
        const char* name;
        std::vector<double> times, values;
        double t0, y0, t_end;
        std::vector<double> tols;
    };
    const double big = 1e6;
    std::vector<shape> shapes;
    // F(t) = -t from the table (-1e6, 1e6), (1e6, -1e6): y passes near 0 as F does, at t = 0.
    shapes.push_back({"long ramp", {-big, big}, {big, -big}, -10.0, std::sqrt(10.0), 10.0, {1e-3, 1e-6}});
    // Pieces of length 1 between +1e6 and -1e6.
    shape zig{"zigzag", {}, {}, 0.0, std::sqrt(big), 8.0, {1e-3}};
    for (int i = 0; i <= 8; ++i) {
        zig.times.push_back(i);
        zig.values.push_back(i % 2 ? -big : big);
    }
    shapes.push_back(zig);
    for (const auto& sh : shapes)
        for (const double tol : sh.tols) {
            problem p{true, 1.0, 2.0, sh.y0, sh.t_end, {sh.times, sh.values}};
            sectan::options o;
            o.width_tol = tol;
            o.order = sectan::bracket_order::linear;
            INFO(sh.name << ", width_tol " << tol);
            const auto sol = sectan::solve(sectan::signed_power_law<double>{p.d, p.l}, p.f, sh.t0, p.y0, p.t_end, o);
            CHECK(wrong_side(p, sol, sh.t0, 16, 100'000) == 0);
            CHECK(sol.max_width() <= tol);
            // And the bracket holds the solution (400 times, the long double integrator).
            std::vector<reference::real> outs;
            for (int k = 1; k <= 400; ++k) outs.push_back(sh.t0 + (p.t_end - sh.t0) * k / 400.0); // doubles: the times sol takes
            std::vector<reference::real> breaks(p.f.times.begin(), p.f.times.end());
            const auto ref = reference::integrate([&](ld tt, ld y) { return p.forcing(tt) - p.resistance(y); }, ld(sh.t0), ld(p.y0), outs, breaks);
            int misses = 0;
            for (std::size_t r = 0; r < ref.size(); ++r) {
                const double t = double(outs[r]);
                misses += ld(sol.lower(t)) > ref[r].y + ref[r].eps || ld(sol.upper(t)) < ref[r].y - ref[r].eps;
            }
            CHECK(misses == 0);
        }
    // Below the band's floor (~2 band / a, band 1.1e-8 here) the tolerance is refused.
    const sectan::forcing::piecewise_linear<double> ramp{{-big, big}, {big, -big}};
    sectan::options o;
    o.width_tol = 1e-8;
    o.order = sectan::bracket_order::linear;
    CHECK_THROWS_WITH(sectan::solve(sectan::signed_power_law<double>{1.0, 2.0}, ramp, -10.0, std::sqrt(10.0), 10.0, o),
                      SECTAN_CATCH_CONTAINS("width_tol = 1e-08 not reached: refinement"));
}
