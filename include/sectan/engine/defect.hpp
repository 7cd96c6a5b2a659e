// sectan::detail: the corrected bracket order (docs/method.md "Corrected brackets").
//
// A smooth approximation m(t) of the solution (a C^1 chain of cubic Hermite pieces through RK4
// nodes, each piece with the slopes F - R(m) at its ends) and a rigorous enclosure of its defect
// delta = m' - F + R(m) on each step give the bracket [m - E, m + U]: by the mean value theorem
// R(m) - R(m - E) >= a E with a = min R' over the step's y box, so m - E is a sub-solution
// when E' = max(delta, 0) - a E, and m + U a super-solution when U' = max(-delta, 0) - a U
// (comparison theorem). delta vanishes at both ends of a piece (up to rounding), and in between
// delta = linear interpolant + s (s - tau) / 2 delta''(xi), where delta'' = m''' - F'' + R''(m) m'^2
// + R'(m) m'' is O(tau) for a Hermite cubic: |delta| = O(tau^3), so the width is O(tau^3) and the
// steps grow like width_tol^(-1/3), against the secant/tangent strip's O(h^2) (width_tol^(-1/2)).
// The y box is validated a posteriori (the step is redone when m - E or m + U would leave it), so
// the scheme needs no other enclosure; solve intersects it with a coarse secant/tangent bracket.
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/engine/forcing_derivative.hpp>
#include <sectan/lines.hpp>
#include <sectan/numeric/range.hpp>
#include <sectan/numeric/rounding.hpp>
#include <sectan/numeric/scalar.hpp>
#include <sectan/options.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

namespace sectan::detail {

/// One step of a corrected bracket: m(t) = ((c3 s + c2) s + c1) s + c0, s = t - t_start, and the
/// bracket [m - below, m + above] on [t_start, t_end] (the evaluation's rounding included).
template <class T>
struct defect_step {
    T t_start, t_end;
    std::array<T, 4> c;
    T below, above;
};

template <class T>
[[nodiscard]] inline T defect_cubic(const std::array<T, 4>& c, T s) noexcept {
    return ((c[3] * s + c[2]) * s + c[1]) * s + c[0];
}

/// The corrected bound b at t (t inside the steps' span).
template <class T>
[[nodiscard]] T defect_value(const std::vector<defect_step<T>>& steps, bound b, T t) {
    auto it = std::upper_bound(steps.begin(), steps.end(), t, [](T v, const defect_step<T>& s) { return v < s.t_start; });
    const defect_step<T>& s = *(it == steps.begin() ? it : it - 1);
    const T m = defect_cubic(s.c, t - s.t_start);
    return b == bound::lower ? m - s.below : m + s.above;
}

/// Whether the corrected order can run: R'' and a rigorous R''' bound, F'' of every forcing piece,
/// and a built-in floating-point scalar (the rounding argument assumes one).
template <class T, class R, class F>
inline constexpr bool corrected_applies =
    std::is_floating_point_v<T> && HasSecondDerivative<R, T> && HasThirdDerivativeBound<R, T> && has_forcing_curvature<F>;

/// The width_tol at and below which `automatic` takes the corrected order for smooth forcing
/// (bench/example1.cpp, docs/benchmarks.md "Corrected brackets").
inline constexpr double corrected_automatic_tol = 1e-3;

/// Whether solve runs the corrected order (adaptive mode only; `automatic` leaves forcing that
/// is constant on pieces to the Riccati order).
template <class T, class R, class F>
[[nodiscard]] bool corrected_order(const options& o) {
    if constexpr (corrected_applies<T, R, F>) {
        if (!o.edges.empty()) return false;
        if (o.order == bracket_order::corrected) return true;
        return o.order == bracket_order::automatic && !PiecewiseConstantForcing<F, T> &&
               o.width_tol.value_or(1e-6) <= corrected_automatic_tol;
    } else {
        return false;
    }
}

template <class T>
struct defect_result {
    std::vector<defect_step<T>> steps;
    T max_width;       ///< certified: max over the steps of below + above
    std::size_t tries; ///< steps computed, accepted or not (the work measure)
};

namespace defect_impl {

/// R' and R'' enclosed on y in [lo, hi]: R''(mid) +- |R'''| rad, then R'(mid) +- max|R''| rad.
template <class T>
struct derivatives {
    range<T> d1, d2;
};
template <class T, class R>
[[nodiscard]] std::optional<derivatives<T>> resistance_derivatives(const R& r, range<T> y) {
    using std::abs;
    const T mid = y.lo + (y.hi - y.lo) / T(2);
    const T rad = std::max(y.hi - mid, mid - y.lo) * (T(1) + T(4) * unit_roundoff<T>);
    const T m3 = T(r.third_derivative_bound(y.lo, y.hi));
    const T r2 = T(r.second_derivative(mid)), r1 = T(r.derivative(mid));
    if (!(is_finite(m3) && is_finite(r2) && is_finite(r1))) return std::nullopt;
    const T e2 = m3 * rad + rounding::defect_value<T> * (abs(r2) + m3 * rad);
    const range<T> d2{r2 - e2, r2 + e2};
    const T m2 = std::max(abs(d2.lo), abs(d2.hi));
    const T e1 = m2 * rad + rounding::defect_value<T> * (abs(r1) + m2 * rad);
    return derivatives<T>{{r1 - e1, r1 + e1}, d2};
}

template <class T>
[[nodiscard]] inline T mag(range<T> x) noexcept {
    using std::abs;
    return std::max(abs(x.lo), abs(x.hi));
}

/// E e^(-a s) + D (1 - e^(-a s)) / a, rounded up (E, D >= 0).
template <class T>
[[nodiscard]] T grow(T e0, T d, T a, T s) noexcept {
    using std::abs;
    using std::exp;
    using std::expm1;
    const T z = -a * s;
    const T i0 = z == T(0) ? s : -expm1(z) / a;
    return (e0 * exp(z) + d * i0) * (T(1) + rounding::defect_growth<T> * (T(1) + abs(z))) + std::numeric_limits<T>::min();
}

/// Error-free s = hi - lo as a rounded difference and its error (Knuth's TwoSum).
template <class T>
[[nodiscard]] inline std::array<T, 2> two_diff(T hi, T lo) noexcept {
    const T s = hi - lo;
    const T bb = s - hi;
    const T err = (hi - (s - bb)) + (-lo - bb);
    return {s, err};
}

/// One step from (tk, mk, ek, uk) to t1 on the piece model g: the step, or nullopt when the
/// a-priori box fails (then a shorter step is tried). `dmax` receives the defect's bound.
template <class T, class R, class G>
[[nodiscard]] std::optional<defect_step<T>> try_step(const R& r, const G& g, T ymin, T tk, T mk, T ek, T uk, T t1, T tol,
                                                     T& dmax, T& a_out, T& e_end, T& u_end, T& m_end) {
    using std::abs;
    const T u = unit_roundoff<T>;
    const auto [h, herr] = two_diff(t1, tk);
    const T herr_abs = abs(herr);
    const T s_hi = (h + herr_abs) * (T(1) + T(4) * u);
    auto rhs = [&](T t, T y) { return T(g(t)) - T(r.value(y)); };
    // The approximation: RK4 to the step's end (any value would do; the defect bound is rigorous).
    const T f0 = rhs(tk, mk);
    const T k2 = rhs(tk + h / T(2), mk + h / T(2) * f0);
    const T k3 = rhs(tk + h / T(2), mk + h / T(2) * k2);
    const T k4 = rhs(t1, mk + h * k3);
    const T m1 = mk + h / T(6) * (f0 + T(2) * k2 + T(2) * k3 + k4);
    const T f1 = rhs(t1, m1);
    const T dq = (m1 - mk) / h;
    const std::array<T, 4> c{mk, f0, (T(3) * dq - T(2) * f0 - f1) / h, (f0 + f1 - T(2) * dq) / (h * h)};
    for (T v : c)
        if (!is_finite(v)) return std::nullopt;
    // Enclosures of m, m', m'' on [0, s_hi] (interval Horner, padded) and the evaluation pad.
    const range<T> s{T(0), s_hi};
    const T spow[4] = {T(1), s_hi, s_hi * s_hi, s_hi * s_hi * s_hi};
    const T terms = abs(c[1]) * spow[1] + abs(c[2]) * spow[2] + abs(c[3]) * spow[3];
    const T eval_pad = rounding::defect_eval<T> * (abs(c[0]) + T(3) * terms) + std::numeric_limits<T>::min();
    const range<T> p = widen(((range<T>{c[3], c[3]} * s + c[2]) * s + c[1]) * s + c[0], eval_pad);
    const T d_terms = abs(c[1]) + T(2) * abs(c[2]) * spow[1] + T(3) * abs(c[3]) * spow[2];
    const range<T> p1 = widen((range<T>{T(3) * c[3], T(3) * c[3]} * s + T(2) * c[2]) * s + c[1], rounding::defect_eval<T> * d_terms);
    const T c2x2 = T(2) * c[2], c3x6 = T(6) * c[3];
    const range<T> p2 = widen(hull(range<T>{c2x2, c2x2}, range<T>{c2x2 + c3x6 * s_hi, c2x2 + c3x6 * s_hi}),
                              rounding::defect_eval<T> * (abs(c2x2) + abs(c3x6) * s_hi));
    // The y box of m - E and m + U over the step, checked below.
    const T we = T(2) * ek + tol, wu = T(2) * uk + tol;
    const range<T> ybox{p.lo - we, p.hi + wu};
    if (!(ybox.lo >= ymin)) return std::nullopt;
    const auto d = resistance_derivatives<T>(r, ybox);
    if (!d) return std::nullopt;
    // delta'' on the step.
    const range<T> f2 = forcing_curvature_on(g, tk, t1);
    const range<T> dd_terms = range<T>{c3x6, c3x6} + range<T>{-f2.hi, -f2.lo} + d->d2 * (p1 * p1) + d->d1 * p2;
    const T dd_mag = abs(c3x6) + mag(f2) + mag(d->d2) * mag(p1) * mag(p1) + mag(d->d1) * mag(p2);
    const range<T> dd = widen(dd_terms, rounding::defect_interval<T> * dd_mag);
    // delta at both ends: m' - F + R(m), F from its rigorous point enclosure.
    const T r0 = T(r.value(mk));
    const range<T> fr0 = g.range_on(tk, tk);
    const range<T> delta0 = widen(range<T>{c[1] + r0 - fr0.hi, c[1] + r0 - fr0.lo},
                                  rounding::defect_value<T> * (abs(c[1]) + abs(r0) + mag(fr0)));
    const T mv1 = defect_cubic(c, h);
    const T pd1 = (T(3) * c[3] * h + T(2) * c[2]) * h + c[1];
    const T junction = eval_pad + mag(p1) * herr_abs; // |m(exact end) - mv1|
    const T r1 = T(r.value(mv1));
    const range<T> fr1 = g.range_on(t1, t1);
    const T end_err = rounding::defect_eval<T> * d_terms + mag(p2) * herr_abs + mag(d->d1) * junction +
                      rounding::defect_value<T> * (abs(pd1) + abs(r1) + mag(fr1));
    const range<T> delta1 = widen(range<T>{pd1 + r1 - fr1.hi, pd1 + r1 - fr1.lo}, end_err);
    // delta = interpolant + s (s - tau) / 2 delta'', s (s - tau) / 2 in [-s_hi^2 / 8, 0].
    const range<T> bubble{-(s_hi * s_hi / T(8)) * (T(1) + T(4) * u), T(0)};
    const T band = T(g.band(tk));
    const range<T> delta = widen(hull(delta0, delta1) + bubble * dd, band + rounding::defect_value<T> * mag(hull(delta0, delta1)));
    if (!(is_finite(delta.lo) && is_finite(delta.hi))) return std::nullopt;
    const T dp = std::max(delta.hi, T(0)), dm = std::max(-delta.lo, T(0));
    const T a = d->d1.lo;
    // E and U are monotone in s, so the exact end (within herr of h) lies between these.
    const T h_lo = std::max(h - herr_abs, T(0)), h_hi = h + herr_abs;
    const T e1 = std::max(grow(ek, dp, a, h_lo), grow(ek, dp, a, h_hi));
    const T u1 = std::max(grow(uk, dm, a, h_lo), grow(uk, dm, a, h_hi));
    dmax = std::max(dp, dm);
    a_out = a;
    if (!(std::max(ek, e1) <= we && std::max(uk, u1) <= wu)) return std::nullopt; // left the box
    e_end = e1 + junction;
    u_end = u1 + junction;
    m_end = mv1;
    return defect_step<T>{tk, t1, c, std::max(ek, e1) + eval_pad, std::max(uk, u1) + eval_pad};
}

} // namespace defect_impl

/// The corrected bracket of y' + R(y) = F(t), y(t0) = y0 on [t0, t_end], steps sized so that the
/// defect stays below `share` width_tol times the contraction rate (floored at 1 / horizon).
/// nullopt when a step cannot be validated (R''' unbounded near rest, the domain's edge, a blow-up)
/// or max_steps is reached: the caller then runs the secant/tangent order.
template <class T, class R, class F>
[[nodiscard]] std::optional<defect_result<T>> correct(const R& r, const F& f, T t0, T y0, T t_end, T tol, T horizon,
                                                      std::size_t max_steps, T share = T(0.45)) {
    using std::abs;
    using std::cbrt;
    defect_result<T> out{{}, T(0), 0};
    const T ymin = domain_min_of<R, T>(r);
    const T span = t_end - t0;
    const T tau_min = T(1e-12) * std::max({abs(t0), abs(t_end), span});
    T tk = t0, mk = y0, ek = T(0), uk = T(0);
    T tau = span / T(16);
    while (tk < t_end) {
        if (out.tries >= max_steps) return std::nullopt;
        const auto g = localize(f, tk);
        const T stop = std::min(t_end, T(f.next_break(tk)));
        T t1 = tk + tau;
        if (!(t1 < stop - T(1e-3) * tau)) t1 = stop;
        T dmax = infinity<T>, a = T(0), e1 = T(0), u1 = T(0), m1 = T(0);
        ++out.tries;
        const auto step = defect_impl::try_step(r, g, ymin, tk, mk, ek, uk, t1, tol, dmax, a, e1, u1, m1);
        const T target = share * tol * std::max(a, T(1) / horizon);
        const T h = t1 - tk;
        if (!step || !(dmax <= target)) {
            const T shrink = step || is_finite(dmax) ? T(0.9) * cbrt(target / std::max(dmax, T(1e-300))) : T(0.25);
            tau = h * std::clamp(shrink, T(0.1), T(0.5));
            if (!(tau >= tau_min)) return std::nullopt;
            continue;
        }
        out.steps.push_back(*step);
        {
            // The bounds are m - below and m + above, each rounded once at |m| <= m_abs on the
            // step: their difference may exceed below + above by u (m_abs + below) + u (m_abs +
            // above) (bench_smoke: 3.45e-7 wide at y = 7.8, 2.6e-9 of the width per ulp of y).
            using std::abs;
            const T u = unit_roundoff<T>, hs = step->t_end - step->t_start;
            const auto& c = step->c;
            const T m_abs = abs(c[0]) + hs * (abs(c[1]) + hs * (abs(c[2]) + hs * abs(c[3])));
            out.max_width = std::max(out.max_width, ((step->below + step->above) * (T(1) + T(4) * u) +
                                                     T(2) * u * (m_abs + std::max(step->below, step->above))) *
                                                        (T(1) + T(4) * u));
        }
        const T grow_by = dmax > T(0) ? T(0.9) * cbrt(target / dmax) : T(2);
        tau = std::max(tau, h) * std::clamp(grow_by, T(0.2), T(2));
        tk = t1;
        mk = m1;
        ek = e1;
        uk = u1;
    }
    return out;
}

} // namespace sectan::detail
