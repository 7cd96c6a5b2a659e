// sectan::numeric: the flow of the constant-coefficient Riccati equation y' = g - a y - c y^2,
// with a rigorous bound on the rounding of its evaluation (the Riccati bracket order).
//
// The flow is a linear-fractional map of the start value. With D = a^2 + 4 c g, mu = sqrt(D) / 2,
//     y(tau) = (y_s + T P) / (1 + T Q),   P = g - a y_s / 2,   Q = c y_s + a / 2,
//     T(tau) = tanh(mu tau) / mu  (D > 0),   tan(omega tau) / omega, omega = sqrt(-D) / 2  (D < 0),
//              tau  (D = 0),
// i.e. T = tau f(D tau^2 / 4) with f(x) = tanh(sqrt x) / sqrt x, one entire function through the
// degenerate case (no tanh/tan/coth/1/(1 + k t) case split, no cancellation near D = 0). It is
// the projective action of exp(tau M), M = [[-a/2, g], [c, a/2]] (trace 0, det -D/4), divided by
// cosh(mu tau), so it does not overflow for large tau. c = 0 gives the linear closed form.
// The time to reach a level inverts it: T* = (level - y_s) / (P - level Q), tau = T* h(D T*^2/4)
// with h(z) = atanh(sqrt z) / sqrt z (atan for z < 0).
//
// Rounding (docs/method.md "Rounding pads", tags riccati-*): D from error-free products (fma), so
// its error is a few ulps of |D| plus u^2 of the terms; T's relative error is a few ulps plus at
// most 0.6 times D's relative error (|d ln f / d ln x| <= 0.6 on x >= -1, the tan branch limited
// to omega tau <= 0.8 by max_step()); N = y_s + T P and Dn = 1 + T Q are bounded term by term;
// the quotient's error is (dN + |y| dDn) / (|Dn| - dDn) plus one rounding.
#pragma once

#include <sectan/numeric/rounding.hpp>
#include <sectan/numeric/scalar.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sectan::numeric {

/// T(tau) and a bound on its error.
template <class T>
struct riccati_t {
    T t, err;
};

template <class T>
struct riccati_flow {
    T c, a, g;    // y' = g - a y - c y^2
    T disc, disc_err; // D = a^2 + 4 c g as computed, and a bound on |computed - exact|
    T half_root;  // sqrt(|D|) / 2

    [[nodiscard]] static riccati_flow make(T c, T a, T g) noexcept {
        using std::abs;
        using std::fma;
        const T c4 = T(4) * c; // exact
        const T p1 = a * a, e1 = fma(a, a, -p1);
        const T p2 = c4 * g, e2 = fma(c4, g, -p2);
        const T d = (p1 + p2) + (e1 + e2);
        const T err = rounding::riccati_disc<T> * (abs(d) + unit_roundoff<T> * (abs(p1) + abs(p2))) +
                      T(4) * std::numeric_limits<T>::min();
        using std::sqrt;
        return {c, a, g, d, err, sqrt(abs(d)) / T(2)};
    }

    /// The longest step the error bound covers: omega tau <= 0.8 on the tan branch (D < 0).
    [[nodiscard]] T max_step() const noexcept {
        return disc < T(0) ? T(0.8) / half_root : infinity<T>;
    }

    /// T(tau) = tau f(D tau^2 / 4) and its error bound (+inf beyond max_step()).
    [[nodiscard]] riccati_t<T> t_of(T tau) const noexcept {
        using std::abs;
        using std::tan;
        using std::tanh;
        if (tau == T(0)) return {T(0), T(0)};
        T t = tau;
        if (disc != T(0)) {
            const T s = half_root * tau;
            if (disc < T(0) && !(s <= T(0.8))) return {t, infinity<T>};
            if (s != T(0)) t = tau * ((disc > T(0) ? tanh(s) : tan(s)) / s);
        }
        // D's own error: relative rho moves ln T by at most 0.6 rho / (1 - rho) <= 1.2 rho
        // (rho <= 1/2), so T by at most 2.4 rho T; otherwise (D within its error of 0) the mean
        // value theorem with |f'| <= 1 on [-1, inf): tau |dx| = tau^3 disc_err / 4.
        T err_d;
        const T rho = disc != T(0) ? disc_err / abs(disc) : infinity<T>;
        if (rho <= T(0.5)) {
            err_d = T(2.4) * rho * t;
        } else {
            const T dx = T(3) * disc_err * tau * tau / T(4); // |x| and |x~| are below this
            if (!(dx <= T(1))) return {t, infinity<T>};
            err_d = tau * (disc_err * tau * tau / T(4));
        }
        return {t, rounding::riccati_t<T> * t + err_d};
    }

    /// y(tau) from T = t_of(tau).t.
    [[nodiscard]] T value(T y_s, T tt) const noexcept {
        const T p = g - (a / T(2)) * y_s, q = c * y_s + a / T(2);
        return (y_s + tt * p) / (T(1) + tt * q);
    }

    /// A bound on |computed value - exact flow| for every step up to the one whose T is `tt`
    /// (error `dt`, from t_of), |y| <= y_abs on the whole step (the flow is monotone: the larger
    /// of |y_s| and |y_end|, plus its allowance). The quotient errs by (dN/Dn + |y| dDn/Dn) /
    /// (1 - dDn/Dn) plus one rounding; each relative term is non-decreasing in T: for Q >= 0
    /// through S = T / (1 + T Q) (Dn >= 1), for Q < 0 over Dn's smallest value, at the end. An
    /// earlier time's T~ is below T(end) + its error, and dT/T is at most 1.5 times its end
    /// value (t_of: 32 u, 2.4 rho, or tau^2 disc_err / (4 f) with f >= tanh(1) / 1 there).
    /// +inf when Dn cannot be bounded away from 0 (the caller shortens the step).
    [[nodiscard]] T allowance(T y_s, T tt, T dt, T y_abs) const noexcept { return allowance_on(y_s, y_s, tt, dt, y_abs); }

    /// allowance() for every start in [y_lo, y_hi] at once, k the relative rounding of N's and
    /// Dn's terms (a stepper's cached step, [moebius-step]). Each of allowance()'s terms is
    /// replaced by its largest value over the interval: |y_s| <= m, N's and Dn's terms and |P|,
    /// |Q| at an end (affine in y_s), Q >= its smaller end value q_lo, and S = T / (1 + T Q) is
    /// non-increasing in Q >= 0, so S(q_lo) >= S(Q). For y_lo = y_hi this is allowance() bit for bit.
    [[nodiscard]] T allowance_on(T y_lo, T y_hi, T tt, T dt, T y_abs, T k = rounding::riccati_terms<T>) const noexcept {
        using std::abs;
        const T h = a / T(2);
        const T m = std::max(abs(y_lo), abs(y_hi));
        const T p_abs = std::max(abs(g - h * y_lo), abs(g - h * y_hi));
        const T q1 = c * y_lo + h, q2 = c * y_hi + h;
        const T q_lo = std::min(q1, q2), q_abs = std::max(abs(q1), abs(q2));
        const T t_sup = tt + T(2) * dt;
        const T r_t = tt > T(0) ? T(1.5) * dt / tt : T(0);
        const T n_terms = abs(g) + abs(a) * m / T(2), d_terms = abs(c) * m + abs(a) / T(2);
        T rel_n, rel_d; // dN / Dn, dDn / Dn
        if (q_lo >= T(0)) {
            const T s = t_sup / (T(1) + t_sup * q_lo);
            rel_n = k * (m + s * n_terms) + r_t * s * p_abs;
            rel_d = k * (T(1) + s * d_terms) + r_t * s * q_abs;
        } else {
            const T dn_min = T(1) + t_sup * q_lo;
            if (!(dn_min > T(0))) return infinity<T>;
            rel_n = (k * (m + t_sup * n_terms) + r_t * t_sup * p_abs) / dn_min;
            rel_d = (k * (T(1) + t_sup * d_terms) + r_t * t_sup * q_abs) / dn_min;
        }
        if (!(rel_d < T(0.5))) return infinity<T>;
        return (rel_n + y_abs * rel_d) / (T(1) - rel_d) + k * y_abs + T(4) * std::numeric_limits<T>::min();
    }

    /// The time the flow from y_s reaches `level`, to working accuracy; +inf when it never does
    /// (an equilibrium lies between, or the level is behind). The caller checks the value there.
    [[nodiscard]] T time_to(T y_s, T level) const noexcept {
        using std::abs;
        using std::atan;
        using std::atanh;
        const T p = g - (a / T(2)) * y_s, q = c * y_s + a / T(2);
        const T ts = (level - y_s) / (p - level * q);
        if (!(ts > T(0)) || !is_finite(ts)) return infinity<T>;
        if (disc == T(0)) return ts;
        const T z = half_root * ts;
        if (disc > T(0)) {
            if (!(z < T(1))) return infinity<T>;
            return z == T(0) ? ts : ts * (atanh(z) / z);
        }
        return z == T(0) ? ts : ts * (atan(z) / z);
    }
};

} // namespace sectan::numeric
