// sectan::detail: widening a segment's line when its crossing could not be located finely enough.
//
// A crossing search that cannot put the bound within eta/4 of a level (it moves further in one
// rounding unit of t; crossing.hpp) ends the segment at the first representable time past the
// level; the exact flow y~ of the segment's line then lies in `reach` (the levels' interval and the
// last slab's enclosure), which may stick out of the padded cell. Beyond the padded cell the line
// L = a y + c may violate its inequality with R (L >= R for the lower bound, L <= R for the
// upper one) by at most delta, bounded on the extension from R's curvature there (excess()).
// Then L + delta (lower) or L - delta (upper) is a valid line on the extended interval, and its
// exact flow from the same start is z = y~ -+ delta * i0(t - t_s) (z' = F - L(z) -+ delta), which
// grows with t: adding delta * i0(t_e - t_s) to the segment's rounding allowance makes every value
// of the segment a value of a valid bound (z leaving the extended interval on its own side gets
// that side extended too, once). Nothing is stored in the partition, so it stays the
// same whatever order its cells are built in (docs/method.md, "Crossings finer than a rounding unit").
#pragma once

#include <sectan/engine/cell.hpp>
#include <sectan/numeric/kernels.hpp>
#include <sectan/numeric/rounding.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sectan::detail {

/// How far the line of `side` in cell c can violate its inequality with R on [p, q] (<= 0: it
/// holds there); infinite where R's curvature on [p, q] is mixed. g = R - a y is convex or concave
/// there, so it lies on the right side of its chord and of its tangent at p (the bound make_cell
/// uses for a tangent point), and an affine bound's extremes lie at the ends. A few ulps of error
/// in R'(p) move the tangent's far end by far less than the margin's |R(q)| term.
template <class T, class R>
[[nodiscard]] T excess(const R& r, const cell<T>& c, bound side, T p, T q) {
    using std::abs;
    const curvature k = r.curvature_on(p, q);
    if (k == curvature::mixed) return std::numeric_limits<T>::infinity();
    const T a = c.slope;
    const T rp = T(r.value(p)), rq = T(r.value(q));
    const T gp = rp - a * p, gq = rq - a * q;
    const T g_tangent = gp + (T(r.derivative(p)) - a) * (q - p);
    const T margin = rounding::line<T> * (abs(rp) + abs(rq) + abs(a) * (abs(p) + abs(q)));
    if (side == bound::lower) // needs a y + above >= R
        return std::max(gp, k == curvature::concave ? g_tangent : gq) + margin - c.above;
    return c.below - (std::min(gp, k == curvature::convex ? g_tangent : gq) - margin); // a y + below <= R
}

/// The outward allowance that makes the segment of `side` on cell c (slope c.slope, length dt) a
/// bound while the exact flow of its line lies in `reach`; NaN when that cannot be certified
/// (mixed curvature beyond the cell, or the shifted flow leaving the extended interval).
template <class T, class R>
[[nodiscard]] T widened_allowance(const R& r, const cell<T>& c, bound side, range<T> reach, T dt) {
    const T nan = std::numeric_limits<T>::quiet_NaN();
    auto raise = [](T& d, T e) { d = e <= d ? d : e; }; // keeps a NaN, unlike std::max
    // The line is valid on [lo_ext, hi_ext] once shifted by delta; each extension goes as far
    // again beyond `reach` as `reach` goes beyond the padded cell, room for the shift itself.
    T lo_ext = c.padded_lo(), hi_ext = c.padded_hi(), delta = T(0);
    if (reach.hi > hi_ext) {
        const T q = reach.hi + (reach.hi - hi_ext);
        raise(delta, excess(r, c, side, hi_ext, q));
        hi_ext = q;
    }
    if (reach.lo < lo_ext) {
        if (c.pad_lo == T(0)) return nan; // the end of the resistance's domain
        const T p = reach.lo - (lo_ext - reach.lo);
        raise(delta, excess(r, c, side, p, lo_ext));
        lo_ext = p;
    }
    const T i0 = decay_and_integral(c.slope, dt).i0;
    T allowance = delta * i0 * (T(1) + rounding::widened<T>);
    if (!is_finite(allowance)) return nan;
    // z moves down (lower bound) or up (upper bound) from y~ by at most the allowance. Where that
    // leaves the extended interval (a segment that crossed the whole cell), the line is checked
    // on a further extension of that side, room for four times the allowance, once.
    const bool inside = side == bound::lower ? reach.lo - allowance >= lo_ext : reach.hi + allowance <= hi_ext;
    if (inside) return allowance;
    const T room = T(4) * allowance;
    if (side == bound::lower) {
        if (c.pad_lo == T(0)) return nan; // the end of the resistance's domain
        const T p = reach.lo - room;
        raise(delta, excess(r, c, side, p, lo_ext));
        lo_ext = p;
    } else {
        const T q = reach.hi + room;
        raise(delta, excess(r, c, side, hi_ext, q));
        hi_ext = q;
    }
    allowance = delta * i0 * (T(1) + rounding::widened<T>);
    if (!is_finite(allowance)) return nan;
    return (side == bound::lower ? reach.lo - allowance >= lo_ext : reach.hi + allowance <= hi_ext) ? allowance : nan;
}

} // namespace sectan::detail
