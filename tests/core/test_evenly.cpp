// solution::evaluate_evenly: the output recurrence under piecewise-constant forcing against the
// exact solution (y' + d y^2 = F on each piece: a tanh in closed form, long double) and against
// the pointwise evaluation (within the segment's allowance and the run's), the pointwise path for
// other forcings bit for bit, and its errors.
#include "sectan_catch.hpp"

#include <sectan/sectan.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace {

using ld = long double;

/// y' = F - d y^2 from y0 over tau, F > 0, d > 0: y = c (y0 + c T) / (c + y0 T), c = sqrt(F / d),
/// T = tanh(sqrt(F d) tau).
ld riccati_exact(ld d, ld f, ld y0, ld tau) {
    const ld c = std::sqrt(f / d), th = std::tanh(std::sqrt(f * d) * tau);
    return c * (y0 + c * th) / (c + y0 * th);
}

struct problem {
    double d = 0.8;
    std::vector<double> times{0.0, 3.0, 7.5, 12.0}, values{2.0, 0.3, 5.0, 1.1};
    double y0 = 0.2, t_end = 20.0;
    [[nodiscard]] ld exact(ld t) const {
        ld y = y0, t_at = 0.0L;
        for (std::size_t i = 0; i < times.size(); ++i) {
            const ld t_next = i + 1 < times.size() ? static_cast<ld>(times[i + 1]) : static_cast<ld>(t_end);
            if (t <= t_next) return riccati_exact(d, values[i], y, t - t_at);
            y = riccati_exact(d, values[i], y, t_next - t_at);
            t_at = t_next;
        }
        return y;
    }
};

} // namespace

TEST_CASE("evaluate_evenly brackets the exact solution and agrees with lower/upper", "[evenly]") {
    const problem p;
    const double tol = GENERATE(1e-2, 1e-4, 1e-6);
    sectan::options o;
    o.width_tol = tol;
    const auto sol = sectan::solve(sectan::power_law<double>{p.d, 2.0}, sectan::forcing::piecewise_constant<double>{p.times, p.values}, 0.0,
                                   p.y0, p.t_end, o);
    const Eigen::Index n = 4001;
    const double dt = p.t_end / static_cast<double>(n - 1);
    Eigen::ArrayXd lo, hi;
    sol.evaluate_evenly(0.0, dt, n, lo, hi);
    REQUIRE(lo.size() == n);
    REQUIRE(hi.size() == n);
    const double u = std::numeric_limits<double>::epsilon();
    double worst_gap = 0;
    int recurrence_values = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
        const double t = std::fma(static_cast<double>(i), dt, 0.0);
        const ld y = p.exact(t);
        INFO("t = " << t << ", tol " << tol);
        CHECK(static_cast<ld>(lo(i)) <= y);
        CHECK(static_cast<ld>(hi(i)) >= y);
        // Within the allowances of the pointwise values: each is within its segment's rounding
        // of the same closed form, the run's allowance is 32 u per step of a few units.
        const double pl = sol.lower(t), pu = sol.upper(t);
        const double bound = 1e3 * u * static_cast<double>(n) * (std::abs(pu) + 1.0);
        CHECK(std::abs(lo(i) - pl) <= bound);
        CHECK(std::abs(hi(i) - pu) <= bound);
        worst_gap = std::max({worst_gap, std::abs(lo(i) - pl), std::abs(hi(i) - pu)});
        recurrence_values += lo(i) != pl;
    }
    // The recurrence ran (values differ from the pointwise ones in the last bits) and widened
    // the bracket by a negligible amount.
    CHECK(recurrence_values > n / 2);
    CHECK(worst_gap < 1e-9);
    CHECK((hi - lo).maxCoeff() <= sol.max_width() + 1e-9);
}

TEST_CASE("evaluate_evenly is lower/upper for other forcings, and checks its input", "[evenly]") {
    sectan::options o;
    o.width_tol = 1e-4;
    // The corrected order: lower/upper are also bounded by its steps, and so is evaluate_evenly.
    const bool corrected = GENERATE(false, true);
    if (corrected) o.order = sectan::bracket_order::corrected;
    const auto sol = sectan::solve(sectan::power_law<double>{1.0, 2.0}, sectan::forcing::polynomial<double>{{1.0, 0.0, 1.0}}, 0.0, 4.0, 4.0, o);
    REQUIRE(sol.corrected_steps().empty() == !corrected);
    Eigen::ArrayXd lo, hi;
    sol.evaluate_evenly(0.0, 0.01, 401, lo, hi);
    for (Eigen::Index i = 0; i < 401; ++i) {
        const double t = std::fma(static_cast<double>(i), 0.01, 0.0);
        REQUIRE(lo(i) == sol.lower(t));
        REQUIRE(hi(i) == sol.upper(t));
    }
    const Eigen::ArrayXd before = lo;
    CHECK_THROWS_WITH(sol.evaluate_evenly(0.0, 0.0, 3, lo, hi), SECTAN_CATCH_CONTAINS("evaluate_evenly: dt = 0 must be finite and > 0"));
    CHECK_THROWS_WITH(sol.evaluate_evenly(0.0, 0.01, -1, lo, hi), SECTAN_CATCH_CONTAINS("evaluate_evenly: n = -1 must be >= 0"));
    CHECK_THROWS_WITH(sol.evaluate_evenly(0.0, 0.02, 401, lo, hi), SECTAN_CATCH_CONTAINS("t = 8 is outside the solved interval [0, 4]"));
    CHECK_THROWS_AS(sol.evaluate_evenly(-1.0, 0.01, 2, lo, hi), sectan::invalid_argument);
    CHECK((lo == before).all()); // written whole or not at all
    sol.evaluate_evenly(1.0, 0.5, 0, lo, hi);
    CHECK(lo.size() == 0);
    sol.evaluate_evenly(1.0, std::nan(""), 1, lo, hi); // one time needs no spacing
    REQUIRE(lo.size() == 1);
    CHECK(lo(0) == sol.lower(1.0));
}
