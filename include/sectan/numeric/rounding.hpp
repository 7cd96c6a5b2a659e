// sectan::numeric::rounding: the rounding policy, in one place.
//
// Every outward pad the library adds to absorb floating-point rounding is named here, as a
// multiple of the unit roundoff u = epsilon(T), with the argument for it in docs/method.md
// ("Rounding pads", the tag in brackets). Each is a wide margin over the handful of roundings
// its expression makes: the guarantee needs the pad to be an upper bound, never a tight one, and
// a pad of a few dozen u costs nothing measurable in bracket width. The pads are written as
// (k u) * magnitude, k a small integer or power of two, so k u is exact and naming a pad changes
// no bit of any result.
#pragma once

#include <sectan/numeric/scalar.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace sectan::numeric::rounding {

/// [closed-form] y_s e + g i0 (+ shift i0): exp/expm1 within a few ulps, three products, two sums.
template <class T>
inline const T closed_form = T(32) * unit_roundoff<T>;
/// [slab] the crossing search's enclosure of one slab: the same closed form at both ends.
template <class T>
inline const T slab = T(32) * unit_roundoff<T>;
/// [line] a cell's intercepts: R at four points, a rounded slope and the products a y.
template <class T>
inline const T line = T(64) * unit_roundoff<T>;
/// [width] the certified width bound of a slab: differences of values each rounded outward.
template <class T>
inline const T width = T(64) * unit_roundoff<T>;
/// [crossing-time] the shortest slab the crossing search bisects, relative to |t|.
template <class T>
inline const T crossing_time = T(8) * unit_roundoff<T>;
/// [hold-time] the shortest slab the hold search bisects, relative to max(|t|, 1).
template <class T>
inline const T hold_time = T(64) * unit_roundoff<T>;
/// [widened] delta * i0 of a widened segment (engine/widen.hpp): one product of two values each
/// within a few ulps (the intercepts' own margins are in delta).
template <class T>
inline const T widened = T(16) * unit_roundoff<T>;
/// [root] a root finder's bracket is resolved when it is this wide relative to |t|.
template <class T>
inline const T root_bracket = T(4) * unit_roundoff<T>;
/// [end-time] how far outside [t0, t_end] a solution still takes a time as that end (an end
/// computed another way, e.g. T * 200 / 200.0), relative to max(|t0|, |t_end|, 1).
template <class T>
inline const T end_time = T(4) * unit_roundoff<T>;
/// [cell-pad] how far beyond its edges a cell's lines stay valid, relative to the cell's scale:
/// far above the rounding of any closed form, far below any tolerance a user asks for.
template <class T>
[[nodiscard]] inline T cell_pad() noexcept {
    return std::max(T(1.0 / 68719476736.0), T(4096) * unit_roundoff<T>); // max(2^-36, 4096 u)
}
/// [monotone-range] a range from the values at the ends of a monotone piece (line, exponential,
/// first-order engine response): two evaluations of a few operations each.
template <class T>
inline const T monotone_range = T(8) * unit_roundoff<T>;
/// [sinusoid-range] a sinusoid's range: sin/cos of a phase that grows with |omega t|.
template <class T>
inline const T sinusoid_range = T(16) * unit_roundoff<T>;
/// [polynomial-range] a polynomial's interval Horner scheme: two roundings per coefficient.
template <class T>
[[nodiscard]] inline T polynomial_range(std::size_t coefficients) {
    return T(4) * T(coefficients + 1) * unit_roundoff<T>;
}
/// [sampled] a resampled callable's cubic: its range, and the rounding in its band estimate.
template <class T>
inline const T sampled_range = T(16) * unit_roundoff<T>;
template <class T>
inline const T sampled_band = T(64) * unit_roundoff<T>;
/// [power-sum] interval sums of n power terms (R'' enclosures of a power_sum).
template <class T>
[[nodiscard]] inline T power_sum(std::size_t terms) {
    return T(8) * T(terms) * unit_roundoff<T>;
}
/// [derivative-bound] a bound on |R'''| from pow and a product of four factors, made outward.
template <class T>
inline const T derivative_bound = T(16) * unit_roundoff<T>;
/// [riccati-disc] D = a^2 + 4 c g from error-free products: ~3 u of |D| plus u^2 of the terms.
template <class T>
inline const T riccati_disc = T(16) * unit_roundoff<T>;
/// [riccati-t] T = tau tanh(s)/s (tan(s)/s): sqrt, two products, tanh/tan, one division.
template <class T>
inline const T riccati_t = T(32) * unit_roundoff<T>;
/// [riccati-terms] N = y_s + T P, Dn = 1 + T Q and the quotient: ~4 roundings of their terms.
template <class T>
inline const T riccati_terms = T(16) * unit_roundoff<T>;
/// [riccati-input] g = F +- band - intercept, moved outward so the flow solved is the bound's.
template <class T>
inline const T riccati_input = T(8) * unit_roundoff<T>;
/// [moebius-step] a stepper's cached Riccati step y -> (A y + B) / (C y + D): A, B, C, D from T
/// (a rounding each), N = A y + B and Dn = C y + D (two each) against N's and Dn's terms.
template <class T>
inline const T moebius_step = T(16) * unit_roundoff<T>;
/// [output-range] the range a Riccati segment's output recurrence may step in, beyond the
/// segment's values and their rounding: relative to the larger end value (room for the steps'
/// allowances and the time term; where a value leaves it, the rest of the run is pointwise).
template <class T>
inline const T output_range = T(1 << 20) * unit_roundoff<T>;
/// [quadratic] a cell's quadratics: R at three points minus c y^2 + a y, their spread.
template <class T>
inline const T quadratic = T(64) * unit_roundoff<T>;
/// [curvature-slack] R'' of a power_sum within this of 0 counts as 0 (cancelling terms).
template <class T>
[[nodiscard]] inline T curvature_slack(std::size_t terms) {
    return T(1e3) * T(terms) * unit_roundoff<T>;
}

/// [hull-map] a mixed-hull fleet's change of variables y = c z (fleet/mixed.hpp): y0 (1/c), F (1/c)
/// and c (z -+ A) make two roundings each, the allowance's own update a handful.
template <class T>
inline const T hull_map = T(4) * unit_roundoff<T>;
/// [hull-scale] |d c^(l-1) - 1| beyond its computed value: pow within a few ulps, one product.
template <class T>
inline const T hull_scale = T(16) * unit_roundoff<T>;

/// [defect-value] a value of F, R, R' or R'' at one point (a few ulps each), and the rounding of
/// an enclosure formed as value +- radius (corrected order, engine/defect.hpp).
template <class T>
inline const T defect_value = T(16) * unit_roundoff<T>;
/// [defect-eval] the corrected order's cubic m(s) = ((c3 s + c2) s + c1) s + c0 (and its
/// derivatives) by Horner, s = t - t_start itself rounded: relative to |c0| + 3 sum |c_k| s^k.
template <class T>
inline const T defect_eval = T(32) * unit_roundoff<T>;
/// [defect-interval] the interval expression of the defect's second derivative (about a dozen
/// interval operations, each rounding by u of its operands), relative to the terms' magnitudes.
template <class T>
inline const T defect_interval = T(64) * unit_roundoff<T>;
/// [defect-growth] E e^(-a s) + D (1 - e^(-a s)) / a: exp/expm1 within 1 ulp, a s rounded (which
/// moves them by u |a s|), three products, a quotient and a sum: times 1 + this (1 + |a s|).
template <class T>
inline const T defect_growth = T(64) * unit_roundoff<T>;

/// [closed-form] Outward allowance for y = y_s e + g i0 (+ the line's shift i0), |g| <= g_max.
template <class T>
[[nodiscard]] inline T closed_form_allowance(T y_s, T e, T g_max, T shift, T i0) noexcept {
    using std::abs;
    return closed_form<T> * (abs(y_s) * std::max(T(1), e) + (g_max + abs(shift)) * i0) + std::numeric_limits<T>::min();
}

/// [output-run] Sorted outputs of one segment under constant forcing stepped by the recurrence
/// y_(m+1) = y_m E + G (E = exp(-a dt), G = g I0(dt), a >= 0): each step rounds by a few u of
/// max |y| + g_step (g_step = (|F| + |band| + |intercept|) I0(dt): g's terms may cancel) and,
/// E <= 1, never amplifies the error carried in, so `steps` steps stay within this of the
/// closed form through the first value (docs/method.md, "Evenly spaced outputs").
template <class T>
[[nodiscard]] inline T output_run_allowance(T steps, T y_max, T g_step) noexcept {
    using std::abs;
    return closed_form<T> * steps * (y_max + abs(g_step)) + std::numeric_limits<T>::min();
}

/// [local-line] forcing::piecewise_linear's local line f0 + f1 (t - t_k) against the exact
/// interpolant on its piece: f1 = (v_(i+1) - v_i) / (t_(i+1) - t_i) carries 3 roundings, f0 =
/// v_i + f1 (t_k - t_i) 3 more, so they differ by <= 11 u (|v_i| + |v_(i+1) - v_i|) on the piece.
/// u of the table values, not of F: each piece carries it as its band (piecewise_linear::band).
template <class T>
inline const T local_line = T(16) * unit_roundoff<T>;

/// [output-run-linear] Sorted outputs of one segment under piecewise-linear forcing, stepped by
/// y_(m+1) = y_m E + G_m, G_m = G_0 + m D (E = exp(-a dt), a >= 0; G_0 = (f0 + shift + f1 tau_0)
/// I0 + f1 I1, D = f1 dt I0): each step rounds by a few u of max |y| + max |G| + g_terms
/// (g_terms = (|f0| + |shift| + |f1| tau) I0 + |f1| I1: G_0's terms may cancel) plus m u |D|
/// (G_m = G_0 + m D, D rounded), and E <= 1 never amplifies the error carried in, so m <= steps
/// steps stay within m times this of the exact flow through the first value (docs/method.md,
/// "Evenly spaced outputs").
template <class T>
[[nodiscard]] inline T linear_output_step_allowance(T steps, T y_max, T g_max, T g_terms, T d) noexcept {
    using std::abs;
    return closed_form<T> * (y_max + g_max + g_terms + steps * abs(d));
}

/// [constant-step] The constant-forcing step y_e = y_s e + (F i0 + (shift i0 +- allowance)) of a
/// bound that starts and ends in an interval [y_min, y_max] (width w, within [-m, m]), whatever F
/// is: the allowance depends on the interval and the step only, so a stepper folds it into the
/// constant term once per cell and pays no rounding work per step. It holds because the rounding
/// errors of y_s e, F i0, the sums, and of e and i0 themselves are a few ulps of m max(1, e),
/// |F| i0 and |shift| i0; and |F i0| = |y_e - y_s e - shift i0| <= w + m |1 - e| + |shift| i0
/// (constant_step_force_term; up to a few ulps) because both ends lie in the interval.
/// run_moving checks that bound and adds closed_form u |F| i0 when it fails. Non-decreasing in
/// the step length (max(1, e), |1 - e| and i0 are), so a segment's allowance at its end also
/// covers the closed form at every time inside it.
template <class T>
[[nodiscard]] inline T constant_step_force_term(T m, T w, T e, T i0, T abs_shift) noexcept {
    using std::abs;
    return w + m * abs(T(1) - e) + abs_shift * i0;
}
template <class T>
[[nodiscard]] inline T constant_step_allowance(T m, T w, T e, T i0, T abs_shift) noexcept {
    const T e1 = std::max(T(1), e);
    return closed_form<T> * (m * e1 + constant_step_force_term(m, w, e, i0, abs_shift) + abs_shift * i0) +
           std::numeric_limits<T>::min();
}

} // namespace sectan::numeric::rounding
