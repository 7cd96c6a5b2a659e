// sectan::detail numeric building blocks: enclosures, exponential-integrator kernels, root finding.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <type_traits>

namespace sectan::detail {

/// A closed enclosure [lo, hi] of a set of values.
template <class T>
struct range {
    T lo;
    T hi;
    [[nodiscard]] constexpr bool contains(T x) const noexcept { return lo <= x && x <= hi; }
    [[nodiscard]] constexpr T width() const noexcept { return hi - lo; }
};

template <class T>
[[nodiscard]] constexpr range<T> operator+(range<T> a, range<T> b) noexcept {
    return {a.lo + b.lo, a.hi + b.hi};
}
template <class T>
[[nodiscard]] constexpr range<T> operator+(range<T> a, T b) noexcept {
    return {a.lo + b, a.hi + b};
}
template <class T>
[[nodiscard]] constexpr range<T> operator*(range<T> a, range<T> b) noexcept {
    const T p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
    return {std::min({p[0], p[1], p[2], p[3]}), std::max({p[0], p[1], p[2], p[3]})};
}
template <class T>
[[nodiscard]] constexpr range<T> operator*(T k, range<T> a) noexcept {
    return k >= T(0) ? range<T>{k * a.lo, k * a.hi} : range<T>{k * a.hi, k * a.lo};
}
template <class T>
[[nodiscard]] constexpr range<T> hull(range<T> a, range<T> b) noexcept {
    return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}
/// Widens an enclosure by `pad` on both sides (used to absorb rounding).
template <class T>
[[nodiscard]] constexpr range<T> widen(range<T> a, T pad) noexcept {
    return {a.lo - pad, a.hi + pad};
}

// Not constexpr: autodiff scalars (ceres::Jet) are not literal types.
template <class T>
inline const T unit_roundoff = std::numeric_limits<T>::epsilon();
template <class T>
inline const T infinity = std::numeric_limits<T>::infinity();

// Elementary functions found by ADL, so autodiff scalars use their own overloads.
template <class T>
[[nodiscard]] inline T abs_of(const T& x) {
    using std::abs;
    return abs(x);
}
template <class T>
[[nodiscard]] inline T floor_of(const T& x) {
    using std::floor;
    return floor(x);
}
template <class T>
[[nodiscard]] inline T ceil_of(const T& x) {
    using std::ceil;
    return ceil(x);
}
/// The plain number behind a scalar (the value part of an autodiff jet), for discrete decisions.
template <class T>
[[nodiscard]] inline auto scalar_part(const T& x) {
    if constexpr (std::is_arithmetic_v<T>)
        return x;
    else
        return scalar_part(x.a);
}

template <class T>
[[nodiscard]] inline bool is_finite(T x) noexcept {
    using std::isfinite;
    return isfinite(x);
}

/// I0(a, tau) = integral_0^tau exp(-a (tau - s)) ds = (1 - exp(-a tau)) / a, stable for every a
/// (including a = 0 and a < 0): expm1 keeps full relative accuracy for small a*tau.
template <class T>
[[nodiscard]] inline T decay_integral(T a, T tau) noexcept {
    using std::expm1;
    const T z = -a * tau;
    return z == T(0) ? tau : -expm1(z) / a;
}

/// exp(-a tau) and I0(a, tau) together: one exponential; (1 - e)/a loses nothing to cancellation
/// once |a tau| > 0.5, below that expm1 keeps I0 accurate.
template <class T>
struct decay_pair {
    T e, i0;
};
template <class T>
[[nodiscard]] inline decay_pair<T> decay_and_integral(T a, T tau) noexcept {
    using std::exp;
    using std::expm1;
    const T z = -a * tau;
    if (z == T(0)) return {T(1), tau};
    if (z < T(-0.5) || z > T(0.5)) {
        const T e = exp(z);
        return {e, (T(1) - e) / a};
    }
    const T em1 = expm1(z); // one call for both: 1 + em1 is within an ulp of exp(z)
    return {T(1) + em1, -em1 / a};
}

/// Outward allowance for rounding in y = y_s e + g i0 (+ the line's shift): a few ulps of each
/// term, with a wide margin (32 u) for the elementary functions.
template <class T>
[[nodiscard]] inline T rounding_allowance(T y_s, T e, T g_max, T shift, T i0) noexcept {
    using std::abs;
    return T(32) * unit_roundoff<T> * (abs(y_s) * std::max(T(1), e) + (g_max + abs(shift)) * i0) + std::numeric_limits<T>::min();
}

/// Outward allowance for the constant-forcing step y_e = y_s e + (F i0 + (shift i0 +- allowance))
/// of a bound that starts and ends in an interval [y_min, y_max] (width w, within [-m, m]),
/// whatever F is: it depends on the interval and the step only, so a stepper folds it into the
/// constant term once per cell and pays no rounding work per step. Why it holds: the rounding
/// errors of y_s e, F i0, the sums, and of e and i0 themselves are a few ulps of m max(1, e),
/// |F| i0 and |shift| i0; and |F i0| = |y_e - y_s e - shift i0| <= w + m |1 - e| + |shift| i0
/// (constant_step_force_term; up to a few ulps) because both ends lie in the interval.
/// run_moving checks that bound and adds 32 u |F| i0 when it fails. 32 u of each term is a wide
/// margin, as in rounding_allowance. Non-decreasing in the step length (max(1, e), |1 - e| and i0
/// are), so a segment's allowance at its end also covers the closed form at every time inside it.
template <class T>
[[nodiscard]] inline T constant_step_force_term(T m, T w, T e, T i0, T abs_shift) noexcept {
    using std::abs;
    return w + m * abs(T(1) - e) + abs_shift * i0;
}
template <class T>
[[nodiscard]] inline T constant_step_allowance(T m, T w, T e, T i0, T abs_shift) noexcept {
    const T e1 = std::max(T(1), e);
    return T(32) * unit_roundoff<T> * (m * e1 + constant_step_force_term(m, w, e, i0, abs_shift) + abs_shift * i0) +
           std::numeric_limits<T>::min();
}

/// Whether the constant step of T is written with fused multiply-adds: for float and double on a
/// target with FMA hardware. Compilers contract a * b + c into an FMA as they see fit
/// (-ffp-contract), possibly differently in the stepper, the fleet's vector loops and
/// run_moving, whose results must agree bit for bit; an explicit std::fma (one rounding, the
/// same in every lane) leaves them nothing to contract. Without FMA hardware nothing can be
/// contracted, and std::fma would be a slow library call.
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA) || (defined(__FP_FAST_FMA) && defined(__FP_FAST_FMAF))
inline constexpr bool fma_hardware = true;
#else
inline constexpr bool fma_hardware = false;
#endif
template <class T>
inline constexpr bool explicit_fma = fma_hardware && (std::is_same_v<T, double> || std::is_same_v<T, float>);

/// a b + c computed the same way wherever it appears: one fused multiply-add where explicit_fma<T>,
/// else a product and a sum (which nothing can then contract).
template <class T>
[[nodiscard]] inline T multiply_add(T a, T b, T c) noexcept {
    if constexpr (explicit_fma<T>)
        return std::fma(a, b, c);
    else
        return a * b + c;
}

/// The end value of a constant-forcing step, y e + (F i0 + k): one expression for the stepper,
/// the fleet and run_moving, whose results must agree bit for bit.
template <class T>
[[nodiscard]] inline T constant_step_end(T y, T e, T force, T i0, T k) noexcept {
    return multiply_add(y, e, multiply_add(force, i0, k));
}
/// Its constant term: shift i0 moved outward by the rounding allowance (sg = -1 for the lower
/// bound, +1 for the upper one).
template <class T>
[[nodiscard]] inline T constant_step_term(T shift, T i0, T sg, T rounding) noexcept {
    return multiply_add(shift, i0, sg * rounding);
}

/// 1/k! for k <= 20, from a table (exact to rounding: the factorials are exact in double).
template <class T>
[[nodiscard]] inline T reciprocal_factorial(int k) noexcept {
    static const auto table = [] {
        std::array<T, 21> r{};
        T f = T(1);
        for (int i = 0; i <= 20; ++i) {
            if (i > 0) f *= T(i);
            r[static_cast<std::size_t>(i)] = T(1) / f;
        }
        return r;
    }();
    return table[static_cast<std::size_t>(k)];
}

/// 1/m for small m, from a table (the series below multiplies instead of dividing).
template <class T>
[[nodiscard]] inline T reciprocal(int m) noexcept {
    static const auto table = [] {
        std::array<T, 64> r{};
        for (int i = 1; i < 64; ++i) r[static_cast<std::size_t>(i)] = T(1) / T(i);
        return r;
    }();
    return table[static_cast<std::size_t>(m)];
}

/// I_n(a, tau) = integral_0^tau exp(-a (tau - s)) s^n ds, for n = 0..N, passed to `sink(n, I_n)`.
/// Upward recurrence I_n = (tau^n - n I_{n-1}) / a is stable when a*tau > N; otherwise each I_n
/// comes from its own series tau^(n+1) * sum_k (-a tau)^k n! / (n + k + 1)!, which converges fast
/// there. No storage: polynomial forcing of any degree stays allocation-free.
template <class T, class Sink>
inline void monomial_convolutions(T a, T tau, int degree, Sink&& sink) {
    using std::abs;
    using std::exp;
    const T z = a * tau;
    // Upward recurrence amplifies the relative error of I_0 by at most (N+1)!/z^N: a few ulps
    // for z > 1.5 (N <= 2) or z > 2 (N = 3), covered by the engine's 32u allowance on the
    // response; higher degrees keep it for z > N + 1, where each step damps errors.
    const T upward_from = degree <= 2 ? T(1.5) : (degree == 3 ? T(2) : T(degree + 1));
    if (z > upward_from) {
        T in = decay_integral(a, tau);
        T tau_n = T(1);
        sink(0, in);
        for (int n = 1; n <= degree; ++n) {
            tau_n *= tau;
            in = (tau_n - T(n) * in) / a;
            sink(n, in);
        }
        return;
    }
    // One series for the highest order, then the downward recurrence
    // I_{n-1} = (tau^n - a I_n) / n, stable here (each step damps errors by a*tau/n < 1).
    T tau_n1 = tau;
    for (int n = 0; n < degree; ++n) tau_n1 *= tau; // tau^(degree+1)
    T term = T(1) / T(degree + 1);
    T sum = term;
    for (int k = 1; k < 200; ++k) {
        const int m = degree + k + 1;
        term *= -z * (m < 64 ? reciprocal<T>(m) : T(1) / T(m));
        sum += term;
        if (abs(term) <= unit_roundoff<T> * abs(sum)) break;
    }
    T in = tau_n1 * sum;
    if (degree <= 8) {
        T vals[9];
        T pows[9]; // tau^n
        pows[0] = T(1);
        for (int n = 1; n <= degree; ++n) pows[n] = pows[n - 1] * tau;
        vals[degree] = in;
        for (int n = degree; n >= 1; --n) {
            in = (pows[n] - a * in) / T(n);
            vals[n - 1] = in;
        }
        for (int n = 0; n <= degree; ++n) sink(n, vals[n]);
        return;
    }
    // High degree: each order from its own series (no storage needed).
    tau_n1 = tau;
    for (int n = 0; n <= degree; ++n) {
        T t = T(1) / T(n + 1);
        T sm = t;
        for (int k = 1; k < 200; ++k) {
            t *= -z / T(n + k + 1);
            sm += t;
            if (abs(t) <= unit_roundoff<T> * abs(sm)) break;
        }
        sink(n, tau_n1 * sm);
        tau_n1 *= tau;
    }
}

/// tau * phi1(-(a + i w) tau) = integral_0^tau exp(-(a + i w)(tau - s)) ds, complex, stable for
/// small |(a + i w) tau| (expm1 of a complex argument built from real expm1 and sin).
template <class T>
[[nodiscard]] inline std::complex<T> complex_decay_integral(T a, T w, T tau) noexcept {
    using std::cos;
    using std::exp;
    using std::expm1;
    using std::sin;
    const T x = -a * tau;
    const T y = -w * tau;
    if (x == T(0) && y == T(0)) return {tau, T(0)};
    const T sh = sin(y / T(2));
    const std::complex<T> em1(expm1(x) * cos(y) - T(2) * sh * sh, exp(x) * sin(y)); // e^z - 1
    const std::complex<T> zc(-a, -w);                                               // z / tau
    return em1 / zc;
}

/// Illinois (modified regula falsi) on a bracketing interval [t1, t2] with h(t1), h(t2) of
/// opposite signs (or one zero). Returns a point where |h| <= htol or the bracket is a few ulps
/// wide; always stays inside the bracket, so it cannot diverge.
template <class T, class H>
[[nodiscard]] inline T bracketed_root(H&& h, T t1, T h1, T t2, T h2, T htol) {
    using std::abs;
    if (abs(h1) <= htol) return t1;
    if (abs(h2) <= htol) return t2;
    int side = 0;
    for (int it = 0; it < 200; ++it) {
        T t = (t1 * h2 - t2 * h1) / (h2 - h1);
        const T width = t2 - t1;
        if (!(t > t1 && t < t2) || it % 8 == 7) t = t1 + width / T(2); // guard and force progress
        if (width <= T(4) * unit_roundoff<T> * std::max(abs(t1), abs(t2))) break;
        const T ht = h(t);
        if (abs(ht) <= htol) return t;
        if ((ht < T(0)) == (h1 < T(0))) {
            t1 = t;
            h1 = ht;
            if (side == -1) h2 /= T(2);
            side = -1;
        } else {
            t2 = t;
            h2 = ht;
            if (side == 1) h1 /= T(2);
            side = 1;
        }
    }
    return abs(h1) <= abs(h2) ? t1 : t2;
}

/// Safeguarded Newton on a bracketing interval: Newton steps from the best end while they stay
/// inside the bracket and shrink |h|, bisection otherwise. dh(t) is h'(t).
template <class T, class H, class DH>
[[nodiscard]] inline T newton_root(H&& h, DH&& dh, T t1, T h1, T t2, T h2, T htol) {
    using std::abs;
    if (abs(h1) <= htol) return t1;
    if (abs(h2) <= htol) return t2;
    T t = abs(h1) < abs(h2) ? t1 : t2;
    T ht = abs(h1) < abs(h2) ? h1 : h2;
    for (int it = 0; it < 100; ++it) {
        const T d = dh(t);
        T next = d != T(0) ? t - ht / d : t1 + (t2 - t1) / T(2);
        if (!(next > t1 && next < t2)) next = t1 + (t2 - t1) / T(2);
        const T hn = h(next);
        if (abs(hn) <= htol) return next;
        if ((hn < T(0)) == (h1 < T(0))) {
            t1 = next;
            h1 = hn;
        } else {
            t2 = next;
            h2 = hn;
        }
        if (abs(hn) > abs(ht) / T(2)) { // slow progress: bisect once
            const T m = t1 + (t2 - t1) / T(2);
            if (!(m > t1 && m < t2)) break;
            const T hm = h(m);
            if (abs(hm) <= htol) return m;
            if ((hm < T(0)) == (h1 < T(0))) {
                t1 = m;
                h1 = hm;
            } else {
                t2 = m;
                h2 = hm;
            }
            t = abs(h1) < abs(h2) ? t1 : t2;
            ht = abs(h1) < abs(h2) ? h1 : h2;
        } else {
            t = next;
            ht = hn;
        }
        if (t2 - t1 <= T(4) * unit_roundoff<T> * std::max(abs(t1), abs(t2))) break;
    }
    return abs(h1) <= abs(h2) ? t1 : t2;
}

} // namespace sectan::detail
