// sectan::detail: one sub-interval of the partition with the two lines the engine uses there.
//
// The engine's lines are the secant/tangent pair made safe for floating point: each is valid not
// only on [lo, hi] but on [lo - pad, hi + pad], and its intercept is rounded outward. A bound is
// switched when it is pad/2 past an edge (hysteresis), so locating a crossing to within pad/4 is
// always safe: near an edge both neighbouring cells' lines are valid.
//
// Riccati order (make_cell's `riccati`): a cell may also carry two parallel quadratics
// q2 y^2 + q1 y + q_below <= R <= q2 y^2 + q1 y + q_above on the padded cell, from the quadratic
// interpolating R at the padded ends and midpoint and the remainder |R'''| h^3 / 96
// (|(y - y0)(y - y1)(y - y2)| <= h^3 / 16 on [y0, y2]). The cell uses them (q2 != 0) only where
// they are tighter than its lines; line() then means the quadratic. A pure function of (lo, hi),
// so the partition stays the same whatever order its cells are built in.
#pragma once

#include <sectan/lines.hpp>
#include <sectan/numeric/kernels.hpp>
#include <sectan/numeric/rounding.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

namespace sectan::detail {

template <class T>
struct cell {
    T lo, hi;         // nominal edges
    T pad_lo, pad_hi; // validity beyond each edge (0 at the boundary of the domain)
    T slope;          // slope of both lines
    T above;          // slope*y + above >= R(y) on [lo - pad_lo, hi + pad_hi]
    T below;          // slope*y + below <= R(y) there
    curvature kind;
    T q2 = T(0), q1 = T(0), q_above = T(0), q_below = T(0), q_rate = T(0); // Riccati order; q2 == 0: lines only

    /// Intercept of the line that drives the given bound (the lower bound uses the line above R).
    [[nodiscard]] constexpr T intercept(bound b) const noexcept { return b == bound::lower ? above : below; }
    [[nodiscard]] constexpr T q_intercept(bound b) const noexcept { return b == bound::lower ? q_above : q_below; }
    /// The bound's resistance model at y: the line, or the quadratic in a Riccati cell.
    [[nodiscard]] constexpr T line(bound b, T y) const noexcept {
        return q2 != T(0) ? (q2 * y + q1) * y + q_intercept(b) : slope * y + intercept(b);
    }
    /// Asymptotic strip width (above - below) / slope; for a non-increasing R the width grows
    /// instead, at the rate (above - below), measured over `horizon`. A Riccati cell: its
    /// quadratics' gap over their smallest slope q_rate on the padded cell.
    [[nodiscard]] T strip(T horizon) const noexcept {
        if (q2 != T(0)) return std::min((q_above - q_below) / q_rate, (q_above - q_below) * horizon);
        const T d = above - below;
        return slope > T(0) ? std::min(d / slope, d * horizon) : d * horizon;
    }
    [[nodiscard]] T level_up() const noexcept { return hi + pad_hi / T(2); }
    [[nodiscard]] T level_down() const noexcept { return lo - pad_lo / T(2); }
    /// Where the cell's lines are valid: every value a bound moving in the cell takes.
    [[nodiscard]] constexpr T padded_lo() const noexcept { return lo - pad_lo; }
    [[nodiscard]] constexpr T padded_hi() const noexcept { return hi + pad_hi; }
};

/// What a step of length dt under constant forcing F needs in a cell: a bound that starts in
/// [y_min, y_max] (the padded cell) ends at y e + (F i0 + k), k_lower for the lower bound and
/// k_upper for the upper one, with the outward rounding folded into k (constant_step_allowance:
/// valid whenever the end value lies strictly between the levels dn and up, i.e. no crossing).
/// Depends on the cell and dt only.
template <class T>
struct constant_step {
    T decay, integral, k_lower, k_upper, up, dn, y_min, y_max;
    [[nodiscard]] constexpr T k(bound b) const noexcept { return b == bound::lower ? k_lower : k_upper; }
};
/// The outward allowance of a constant step that starts at y_s in cell c (a start outside the
/// padded cell widens the interval): constant_step_allowance. A caller that knows F passes
/// |F| i0: beyond twice constant_step_force_term (never, when the end value lies in the cell)
/// its share is added explicitly.
template <class T>
[[nodiscard]] T constant_step_rounding(const cell<T>& c, T y_s, T e, T i0, T abs_shift, T abs_force_i0 = T(0)) noexcept {
    using std::abs;
    const T y_min = std::min(c.padded_lo(), y_s), y_max = std::max(c.padded_hi(), y_s);
    const T m = std::max(abs(y_min), abs(y_max)), w = y_max - y_min;
    const T allowance = rounding::constant_step_allowance(m, w, e, i0, abs_shift);
    if (abs_force_i0 > T(2) * rounding::constant_step_force_term(m, w, e, i0, abs_shift))
        return allowance + rounding::closed_form<T> * abs_force_i0;
    return allowance;
}
template <class T>
[[nodiscard]] constant_step<T> constant_step_of(const cell<T>& c, T dt) noexcept {
    using std::abs;
    const auto [e, i0] = decay_and_integral(c.slope, dt);
    const T lo = c.padded_lo(); // a start inside the padded cell
    auto k = [&](bound b, T sg) { // as run_moving forms it, with shift = -intercept
        const T shift = -c.intercept(b);
        return constant_step_term(shift, i0, sg, constant_step_rounding(c, lo, e, i0, abs(shift)));
    };
    return {e, i0, k(bound::lower, T(-1)), k(bound::upper, T(1)), c.level_up(), c.level_down(), lo, c.padded_hi()};
}

/// The Riccati quadratics of cell c (see the file comment), kept only where finite, increasing
/// on the padded cell and tighter than the lines; never on a cell at the end of the domain (its
/// domain hold uses the lines). r0, r2: R at the padded ends (make_cell has them).
template <class T, class R>
void add_quadratics(const R& r, cell<T>& c, T r0, T r2) {
    using std::abs;
    if (c.pad_lo == T(0)) return;
    const T y0 = c.padded_lo(), y2 = c.padded_hi(), y1 = y0 + (y2 - y0) / T(2);
    const T m3 = third_derivative_bound_of<R, T>(r, y0, y2);
    if (!is_finite(m3)) return;
    const T r1 = T(r.value(y1));
    const T d01 = (r1 - r0) / (y1 - y0), d12 = (r2 - r1) / (y2 - y1);
    const T q2 = (d12 - d01) / (y2 - y0), q1 = d01 - q2 * (y0 + y1);
    auto g = [&](T y, T ry) { return ry - (q2 * y + q1) * y; };
    const T g0 = g(y0, r0), g1 = g(y1, r1), g2 = g(y2, r2);
    const T err = rounding::quadratic<T> * std::max({abs(r0) + abs(q2) * y0 * y0 + abs(q1 * y0), abs(r1) + abs(q2) * y1 * y1 + abs(q1 * y1),
                                                     abs(r2) + abs(q2) * y2 * y2 + abs(q1 * y2)});
    // g = R - q2 y^2 - q1 y lies within its interpolant's spread around g(y1) (Lagrange basis
    // <= 1 on [y0, y2], 1.25 for the rounded midpoint) plus the remainder |R'''| h^3 / 96.
    const T h = y2 - y0;
    const T half = err + T(1.25) * (abs(g0 - g1) + abs(g2 - g1) + T(4) * err) + m3 * h * h * h / T(96) * (T(1) + T(1) / T(64));
    const T rate = std::min(T(2) * q2 * y0 + q1, T(2) * q2 * y2 + q1);
    if (!is_finite(half) || !is_finite(q2) || !is_finite(q1) || q2 == T(0) || !(rate > T(0))) return;
    if (!(c.slope > T(0)) || !(T(2) * half / rate < (c.above - c.below) / c.slope)) return;
    c.q2 = q2;
    c.q1 = q1;
    c.q_above = g1 + half;
    c.q_below = g1 - half;
    c.q_rate = rate;
}

/// `scale`: the problem's own size in y (e.g. |y0|), a floor for the padding, so cells that
/// are tiny near 0 (steep R with l < 1) still get a padding the crossing search can resolve.
template <class T, class R>
[[nodiscard]] cell<T> make_cell(const R& r, T lo, T hi, T domain_min, T scale_floor = T(0), bool riccati = false) {
    using std::abs;
    cell<T> c{};
    c.lo = lo;
    c.hi = hi;
    const T scale = std::max({abs(lo), abs(hi), hi - lo, scale_floor});
    const T pad = rounding::cell_pad<T>() * scale;
    c.pad_lo = lo - pad < domain_min ? T(0) : pad;
    c.pad_hi = pad;
    const T rlo = T(r.value(lo)), rhi = T(r.value(hi));
    if (!is_finite(rlo) || !is_finite(rhi))
        throw domain_error(message("the resistance is not finite on [", lo, ", ", hi, "] (R(", lo, ") = ", rlo, ", R(", hi,
                                   ") = ", rhi, ")"));
    const T a = (rhi - rlo) / (hi - lo);
    c.slope = a;
    auto g = [&](T y) { return T(r.value(y)) - a * y; };
    const std::array<T, 4> ys = {lo - c.pad_lo, lo, hi, hi + c.pad_hi};
    // R at the padded ends (also the quadratics' outer nodes); at lo and hi it is known.
    const std::array<T, 4> rs = {T(r.value(ys[0])), rlo, rhi, T(r.value(ys[3]))};
    std::array<T, 4> gs{};
    for (std::size_t i = 0; i < 4; ++i) gs[i] = rs[i] - a * ys[i];
    const T gmax = *std::max_element(gs.begin(), gs.end());
    const T gmin = *std::min_element(gs.begin(), gs.end());
    const T margin = rounding::line<T> * (abs(rlo) + abs(rhi) + abs(a) * (abs(lo) + abs(hi) + T(2) * pad));
    c.kind = r.curvature_on(lo, hi);
    // Minimum (convex) or maximum (concave) of g at the tangent point, bounded safely: for convex
    // g, g(y) >= g(Y) + g'(Y) (y - Y) for every y, whatever the error in Y.
    auto tangent_extreme = [&](bool convex) {
        const T y = find_tangent_point(r, a, lo, hi, /*nearest_end_ok*/ true);
        const T gy = g(y), dg = T(r.derivative(y)) - a;
        const T e1 = gy + dg * (ys[0] - y), e2 = gy + dg * (ys[3] - y);
        return convex ? std::min({e1, e2, gmin}) : std::max({e1, e2, gmax});
    };
    switch (c.kind) {
    case curvature::convex:
        c.above = gmax + margin;
        c.below = tangent_extreme(true) - margin;
        break;
    case curvature::concave:
        c.above = tangent_extreme(false) + margin;
        c.below = gmin - margin;
        break;
    case curvature::linear:
        c.above = gmax + margin;
        c.below = gmin - margin;
        break;
    case curvature::mixed:
        if constexpr (requires { r.second_derivative_bound(lo, hi); }) {
            // |R - chord| <= M/2 |(y - lo)(y - hi)| on the padded interval.
            const T m2 = T(r.second_derivative_bound(lo - c.pad_lo, hi + c.pad_hi));
            const T h = hi - lo;
            const T dev = m2 / T(2) * std::max(h * h / T(4), pad * (h + pad));
            if (!is_finite(m2)) throw curvature_error(message("R'' is unbounded on [", lo, ", ", hi, "]: the interval cannot be bracketed"));
            c.above = gmax + dev + margin;
            c.below = gmin - dev - margin;
        } else {
            throw curvature_error(message("the resistance has mixed curvature on [", lo, ", ", hi,
                                          "] and provides neither split_points() at its inflection points nor "
                                          "second_derivative_bound(): it cannot be bracketed there"));
        }
        break;
    }
    if constexpr (std::is_floating_point_v<T>)
        if (riccati) add_quadratics(r, c, rs[0], rs[3]);
    return c;
}

} // namespace sectan::detail
