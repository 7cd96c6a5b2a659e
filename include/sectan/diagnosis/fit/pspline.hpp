// sectan::diagnosis: a penalised regression spline (P-spline, Eilers & Marx 1996) with pointwise
// bands, for the discrepancy (fit/discrepancy.hpp).
//
// Cubic B-splines on `segments` equal segments of [min x, max x] (the basis from Eigen's
// unsupported Splines module), a second-order difference penalty lambda*|D2 a|^2. lambda minimises
// GCV corrected for correlated errors (Altman 1990): RSS/n / (1 - tau*edf/n)^2, where tau is the
// integrated autocorrelation 1 + 2*sum rho_k of the fit's residual, taken in each sequence's own
// order (lags 1..max_lag, summed until the first rho_k <= 0), re-estimated from the chosen fit
// until it settles. Plain GCV on correlated data picks too small a lambda (it fits the noise).
// Band: estimate +- z*sqrt(tau*sigma^2 * b(x)' (B'B + lambda P)^-1 b(x)), the Bayesian
// covariance of the penalised fit (Wahba 1983, whose bands hold on average over x), with
// sigma^2 = RSS/(n - edf) and tau inflating it as for n/tau independent points.
#pragma once

#include <sectan/error.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <unsupported/Eigen/Splines>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace sectan::diagnosis {

struct pspline_settings {
    std::size_t segments = 20;   ///< at most; fewer when the data are fewer (n/3)
    double z = 1.96;             ///< band half-width in standard errors (~95 %)
    std::size_t grid = 101;      ///< points of the reported curve
    std::size_t min_points = 12; ///< fewer: refused
    std::size_t max_lag = 20;    ///< of the residual autocorrelation
};

struct pspline_fit {
    std::vector<double> knots; ///< breakpoints min x .. max x (segments + 1)
    std::vector<double> grid, estimate, lower, upper;
    double lambda = 0, edf = 0;
    double sigma = 0;          ///< residual standard deviation (units of y)
    double tau = 1;            ///< integrated autocorrelation of the residual (band inflation)
    std::size_t n = 0;         ///< points fitted
    [[nodiscard]] double n_effective() const { return double(n) / tau; }
    /// Index of the largest |estimate| on the grid.
    [[nodiscard]] std::size_t argmax_abs() const {
        std::size_t b = 0;
        for (std::size_t i = 1; i < estimate.size(); ++i)
            if (std::abs(estimate[i]) > std::abs(estimate[b])) b = i;
        return b;
    }
    /// Share of grid points where the band excludes zero.
    [[nodiscard]] double share_excluding_zero() const {
        std::size_t c = 0;
        for (std::size_t i = 0; i < grid.size(); ++i) c += lower[i] > 0 || upper[i] < 0;
        return grid.empty() ? 0.0 : double(c) / double(grid.size());
    }
    /// The x ranges [first, last grid point] over which the band excludes zero.
    [[nodiscard]] std::vector<std::pair<double, double>> zero_excluded_ranges() const {
        std::vector<std::pair<double, double>> r;
        for (std::size_t i = 0; i < grid.size(); ++i) {
            if (!(lower[i] > 0 || upper[i] < 0)) continue;
            if (i > 0 && (lower[i - 1] > 0 || upper[i - 1] < 0)) r.back().second = grid[i];
            else r.push_back({grid[i], grid[i]});
        }
        return r;
    }
};

namespace detail {

using spline_1d = Eigen::Spline<double, 1, 3>;

/// Row of the n x (segments + 3) basis at x (clamped into the knot range).
template <class Row>
void bspline_row(double x, const Eigen::ArrayXd& knots, Row&& row) {
    const double lo = knots(3), hi = knots(knots.size() - 4);
    x = std::clamp(x, lo, hi);
    const auto span = spline_1d::Span(x, 3, knots);
    const auto b = spline_1d::BasisFunctions(x, 3, knots);
    row.setZero();
    for (int q = 0; q < 4; ++q) row(span - 3 + q) = b(q);
}

/// 1 + 2*sum of the residual's lag autocorrelations within each sequence, until one is <= 0.
inline double integrated_autocorrelation(const Eigen::VectorXd& e, const std::vector<std::size_t>& seq_start,
                                         std::size_t max_lag) {
    double c0 = e.squaredNorm() / double(e.size());
    if (!(c0 > 0)) return 1.0;
    double tau = 1;
    for (std::size_t lag = 1; lag <= max_lag; ++lag) {
        double s = 0;
        std::size_t cnt = 0;
        for (std::size_t g = 0; g < seq_start.size(); ++g) {
            const std::size_t a = seq_start[g], b = g + 1 < seq_start.size() ? seq_start[g + 1] : std::size_t(e.size());
            for (std::size_t i = a; i + lag < b; ++i, ++cnt) s += e(Eigen::Index(i)) * e(Eigen::Index(i + lag));
        }
        if (cnt == 0) break;
        const double rho = s / double(cnt) / c0;
        if (!(rho > 0)) break;
        tau += 2 * rho;
    }
    return tau;
}

} // namespace detail

/// Fits y against x. The points are grouped in sequences (seq_start: first index of each, in
/// increasing order; empty = one sequence), each in its own measurement order, for the residual's
/// autocorrelation. `what` names x and its unit in messages ("speed (m/s)").
[[nodiscard]] inline pspline_fit fit_pspline(const std::vector<double>& x, const std::vector<double>& y,
                                             std::vector<std::size_t> seq_start, const std::string& what,
                                             const pspline_settings& s = {}) {
    const std::size_t n = x.size();
    if (y.size() != n) throw sectan::invalid_argument(sectan::message("fit_pspline: ", n, " x values, ", y.size(), " y values"));
    if (n < s.min_points)
        throw sectan::input_error(sectan::message("discrepancy against ", what, ": ", n, " points, at least ", s.min_points,
                                                  " are needed"));
    for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
            throw sectan::input_error(sectan::message("discrepancy against ", what, ": point ", i, " is not finite (x ",
                                                      x[i], ", y ", y[i], ")"));
    const auto [mn, mx] = std::minmax_element(x.begin(), x.end());
    const double lo = *mn, hi = *mx;
    if (!(hi - lo > 1e-9 * std::max(1.0, std::abs(hi))))
        throw sectan::input_error(sectan::message("discrepancy against ", what, ": all ", n, " points at ", lo,
                                                  ": nothing to fit a curve along"));
    if (seq_start.empty()) seq_start.push_back(0);
    pspline_fit f;
    f.n = n;
    const std::size_t segs = std::max<std::size_t>(4, std::min(s.segments, n / 3));
    const Eigen::Index nb = Eigen::Index(segs + 3);
    const double h = (hi - lo) / double(segs);
    Eigen::ArrayXd knots(segs + 7); // 3 extra knots beyond each end: a uniform basis (Eilers & Marx)
    for (Eigen::Index i = 0; i < knots.size(); ++i) knots(i) = lo + double(i - 3) * h;
    knots(3) = lo, knots(Eigen::Index(segs) + 3) = hi; // exact ends: no point falls outside by rounding
    for (std::size_t i = 0; i <= segs; ++i) f.knots.push_back(knots(Eigen::Index(i) + 3));

    Eigen::MatrixXd B(Eigen::Index(n), nb);
    for (std::size_t i = 0; i < n; ++i) detail::bspline_row(x[i], knots, B.row(Eigen::Index(i)));
    const Eigen::Map<const Eigen::VectorXd> Y(y.data(), Eigen::Index(n));
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(nb - 2, nb);
    for (Eigen::Index i = 0; i + 2 < nb; ++i) D(i, i) = 1, D(i, i + 1) = -2, D(i, i + 2) = 1;
    const Eigen::MatrixXd BtB = B.transpose() * B, P = D.transpose() * D;
    const Eigen::VectorXd BtY = B.transpose() * Y;
    const double scale = BtB.trace() / P.trace();

    struct trial {
        double lambda, edf, rss;
        Eigen::VectorXd a;
    };
    auto solve = [&](double lambda) {
        const Eigen::LDLT<Eigen::MatrixXd> ldlt(BtB + lambda * P);
        trial t{lambda, ldlt.solve(BtB).trace(), 0, ldlt.solve(BtY)};
        t.rss = (Y - B * t.a).squaredNorm();
        return t;
    };
    std::vector<trial> trials;
    for (int k = -40; k <= 40; ++k) trials.push_back(solve(scale * std::pow(10.0, 0.2 * k))); // 1e-8..1e8
    auto choose = [&](double tau) {
        std::size_t b = 0;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < trials.size(); ++k) {
            const double d = 1 - tau * trials[k].edf / double(n);
            const double gcv = d > 0 ? trials[k].rss / double(n) / (d * d) : std::numeric_limits<double>::infinity();
            if (std::isfinite(trials[k].edf) && gcv < best) best = gcv, b = k; // NaN: a near-singular system
        }
        return b == 0 && !std::isfinite(best) ? trials.size() - 1 : b;
    };
    std::size_t pick = choose(1.0);
    double tau = 1;
    for (int it = 0; it < 10; ++it) {
        const Eigen::VectorXd e = Y - B * trials[pick].a;
        tau = detail::integrated_autocorrelation(e, seq_start, s.max_lag);
        const std::size_t next = choose(tau);
        if (next == pick) break;
        pick = next;
    }
    const trial& t = trials[pick];
    f.lambda = t.lambda;
    f.edf = t.edf;
    f.tau = tau;
    f.sigma = std::sqrt(t.rss / std::max(double(n) - t.edf, 1.0));
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(BtB + t.lambda * P);
    Eigen::RowVectorXd row(nb);
    for (std::size_t g = 0; g < s.grid; ++g) {
        const double xg = s.grid > 1 ? lo + (hi - lo) * double(g) / double(s.grid - 1) : lo;
        detail::bspline_row(xg, knots, row);
        const double est = row.dot(t.a);
        const double var = tau * f.sigma * f.sigma * row.dot(ldlt.solve(row.transpose()));
        const double half = s.z * std::sqrt(std::max(var, 0.0));
        f.grid.push_back(xg);
        f.estimate.push_back(est);
        f.lower.push_back(est - half);
        f.upper.push_back(est + half);
    }
    return f;
}

} // namespace sectan::diagnosis
