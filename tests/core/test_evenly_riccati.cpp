// solution::evaluate_evenly under the Riccati order: the Moebius output recurrence of Riccati
// segments (y <- (A y + B) / (C y + D) + allowance, [moebius-step]) on random problems (power
// laws l = 2, 2.2, 3, piecewise-constant forcing, from rest and from a speed, runs of hundreds
// to thousands of outputs a segment) against
//   - each segment's exact quadratic flow in quad precision (the bound the recurrence steps: its
//     values lie on the bound's side of it at the computed and at the exact time t_first + k dt;
//     this fails without the step's allowance),
//   - the exact solution for l = 2 (piece by piece; the quadratics are exact there, so the
//     bracket is at rounding level and any missing allowance shows),
//   - lower(t)/upper(t) (within the run's allowance).
#include "riccati_reference.hpp"
#include "sectan_catch.hpp"

#include <sectan/sectan.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

using sectan_test::quad;

struct problem {
    double d, l, y0, t_end = 20.0;
    std::vector<double> times, values;
    /// The exact solution for l = 2: y' = F - d y^2 piece by piece.
    [[nodiscard]] quad exact_square(quad t) const {
        quad y = y0, t_at = 0;
        for (std::size_t i = 0; i < times.size(); ++i) {
            const quad t_next = i + 1 < times.size() ? quad(times[i + 1]) : quad(t_end);
            if (t <= t_next) return sectan_test::riccati_reference(d, 0, values[i], y, t - t_at);
            y = sectan_test::riccati_reference(d, 0, values[i], y, t_next - t_at);
            t_at = t_next;
        }
        return y;
    }
};

problem random_problem(std::mt19937& rng, double l) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    problem p;
    p.d = 0.3 + 1.2 * unit(rng);
    p.l = l;
    // From rest (lines next to 0 where R''' is unbounded, then quadratics) or from a speed.
    p.y0 = unit(rng) < 0.3 ? 0.0 : 0.5 + 2.0 * unit(rng);
    double t = 0;
    for (int i = 0; i < 5 && t < p.t_end; ++i) {
        p.times.push_back(t);
        p.values.push_back(0.4 + 4.0 * unit(rng));
        t += p.t_end / 5 * (0.5 + unit(rng));
    }
    return p;
}

} // namespace

TEST_CASE("evaluate_evenly under the Riccati order: the Moebius recurrence brackets the solution", "[evenly]") {
    const double l = GENERATE(2.0, 2.2, 3.0);
    const double tol = GENERATE(1e-3, 1e-6);
    std::mt19937 rng(static_cast<unsigned>(1000 * l + (tol < 1e-4 ? 1 : 0)));
    const double u = std::numeric_limits<double>::epsilon();
    long stepped = 0, riccati_values = 0, total = 0;
    for (int trial = 0; trial < 4; ++trial) {
        const problem p = random_problem(rng, l);
        sectan::options o;
        o.width_tol = tol;
        o.order = sectan::bracket_order::riccati;
        const sectan::forcing::piecewise_constant<double> f{p.times, p.values};
        const auto sol = sectan::solve(sectan::power_law<double>{p.d, p.l}, f, 0.0, p.y0, p.t_end, o);
        const Eigen::Index n = 40'001;
        const double t_first = 0.25, dt = (p.t_end - t_first) / double(n - 1);
        Eigen::ArrayXd lo, hi;
        sol.evaluate_evenly(t_first, dt, n, lo, hi);
        REQUIRE(lo.size() == n);
        for (const sectan::bound b : {sectan::bound::lower, sectan::bound::upper}) {
            const auto& segs = sol.segments(b);
            const double sg = b == sectan::bound::lower ? -1.0 : 1.0;
            const Eigen::ArrayXd& out = b == sectan::bound::lower ? lo : hi;
            std::size_t k = 0;
            for (Eigen::Index i = 0; i < n; ++i) {
                const double t = std::fma(double(i), dt, t_first);
                const quad t_exact = quad(t_first) + quad(i) * quad(dt);
                while (k + 1 < segs.size() && t >= segs[k + 1].t_start) ++k;
                const auto& s = segs[k];
                const double pointwise = b == sectan::bound::lower ? sol.lower(t) : sol.upper(t);
                INFO("l = " << l << ", tol " << tol << ", trial " << trial << ", t = " << t << ", " << (sg < 0 ? "lower" : "upper"));
                CHECK(std::abs(out(i) - pointwise) <= 1e3 * u * double(n) * (std::abs(pointwise) + 1.0));
                stepped += out(i) != pointwise;
                ++total;
                if (s.kind != sectan::motion::moving || s.quad == 0.0 || t == s.t_end) continue;
                ++riccati_values;
                // The segment's exact flow (its quadratic under this piece, g moved outward as
                // the engine does), at the computed and at the exact time.
                const auto flow = sectan::detail::riccati_flow_of(s.quad, s.slope, s.intercept, f.piece_value(s.t_start), f.band(s.t_start), sg);
                for (const quad tt : {quad(t), t_exact}) {
                    const quad v = sectan_test::riccati_reference(flow.c, flow.a, flow.g, s.y_start, tt - quad(s.t_start));
                    CHECK(sg * (quad(out(i)) - v) >= 0);
                }
                if (l == 2.0) CHECK(sg * (quad(out(i)) - p.exact_square(t)) >= 0);
            }
        }
    }
    // The recurrence ran on most values (they differ from the pointwise ones in the last bits).
    INFO("stepped " << stepped << " of " << total << ", " << riccati_values << " on Riccati segments");
    CHECK(riccati_values > total / 2);
    CHECK(stepped > riccati_values / 2);
}
