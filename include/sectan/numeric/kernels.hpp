// sectan::numeric: exponential-integrator kernels, the closed forms' building blocks: decay
// exp(-a tau), its integral I0, the constant step y e + (F i0 + k), the monomial convolutions
// of polynomial forcing and the complex one of a sinusoid. All in local time tau = t - t_k.
#pragma once

#include <sectan/numeric/fma.hpp>
#include <sectan/numeric/scalar.hpp>

#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <type_traits>

namespace sectan::numeric {

/// I0(a, tau) = integral_0^tau exp(-a (tau - s)) ds = (1 - exp(-a tau)) / a, stable for every a
/// (including a = 0 and a < 0): expm1 keeps full relative accuracy for small a*tau.
template <class T>
[[nodiscard]] inline T decay_integral(T a, T tau) noexcept {
    using std::expm1;
    const T z = -a * tau;
    return z == T(0) ? tau : -expm1(z) / a;
}

/// The fused monomial convolutions evaluate a fixed polynomial tuned to the 53-bit (and 24-bit)
/// significand; other scalars (long double, autodiff jets) keep the adaptive series.
template <class T>
inline constexpr bool fused_kernels = std::is_same_v<T, double> || std::is_same_v<T, float>;
/// phi_terms coefficients: the truncation is below 1e-19 relative for |x| <= 2 and j >= 1
/// (docs/method.md "Rounding pads").
inline constexpr std::size_t phi_terms = 24;

/// Coefficients 1/(k + j)!, k < phi_terms, of phi_j(x) = sum_k x^k / (k + j)! (j <= 4), each
/// rounded once from long double.
template <class T>
[[nodiscard]] inline const std::array<T, phi_terms>& phi_coefficients(int j) noexcept {
    static const auto table = [] {
        std::array<long double, phi_terms + 5> fact{};
        fact[0] = 1.0L;
        for (std::size_t m = 1; m < fact.size(); ++m) fact[m] = fact[m - 1] * static_cast<long double>(m);
        std::array<std::array<T, phi_terms>, 5> c{};
        for (std::size_t jj = 0; jj < 5; ++jj)
            for (std::size_t k = 0; k < phi_terms; ++k) c[jj][k] = static_cast<T>(1.0L / fact[k + jj]);
        return c;
    }();
    return table[static_cast<std::size_t>(j)];
}
/// sum_k c_k x^k for phi_terms coefficients, Estrin's scheme: a tree of depth 5 instead of a
/// chain of 23 dependent multiply-adds (the crossing search's Newton steps wait on each value).
template <class T>
[[nodiscard]] inline T estrin(const std::array<T, phi_terms>& c, T x) noexcept {
    static_assert(phi_terms == 24);
    // Unrolled into scalars: a loop over small arrays is kept in memory at -O2.
    const T x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
    const T p0 = multiply_add(c[1], x, c[0]), p1 = multiply_add(c[3], x, c[2]), p2 = multiply_add(c[5], x, c[4]);
    const T p3 = multiply_add(c[7], x, c[6]), p4 = multiply_add(c[9], x, c[8]), p5 = multiply_add(c[11], x, c[10]);
    const T p6 = multiply_add(c[13], x, c[12]), p7 = multiply_add(c[15], x, c[14]), p8 = multiply_add(c[17], x, c[16]);
    const T p9 = multiply_add(c[19], x, c[18]), p10 = multiply_add(c[21], x, c[20]), p11 = multiply_add(c[23], x, c[22]);
    const T q0 = multiply_add(p1, x2, p0), q1 = multiply_add(p3, x2, p2), q2 = multiply_add(p5, x2, p4);
    const T q3 = multiply_add(p7, x2, p6), q4 = multiply_add(p9, x2, p8), q5 = multiply_add(p11, x2, p10);
    const T r0 = multiply_add(q1, x4, q0), r1 = multiply_add(q3, x4, q2), r2 = multiply_add(q5, x4, q4);
    return multiply_add(multiply_add(r2, x8, r1), x8, r0);
}

/// exp(-a tau) and I0(a, tau) together: one exponential; (1 - e)/a loses nothing to cancellation
/// once |a tau| > 0.5, below that expm1 keeps I0 accurate. (A phi_1 polynomial for both, as the
/// monomials use, measured 84 instructions a call against this path's 74: glibc's exp is cheaper.)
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
    if constexpr (fused_kernels<T>) {
        // Fused: I_n = tau^(n+1) n! phi_(n+1)(-z), one polynomial for phi_(N+1), then
        // phi_n = 1/n! + x phi_(n+1) downward (stable: |x| / (n + 1) <= 1 damps each step).
        if (degree <= 3 && !(z < -upward_from)) {
            const T x = -z;
            std::array<T, 5> phi{};
            const auto d = static_cast<std::size_t>(degree);
            phi[d + 1] = estrin(phi_coefficients<T>(degree + 1), x);
            for (std::size_t n = d; n >= 1; --n) phi[n] = multiply_add(x, phi[n + 1], reciprocal_factorial<T>(static_cast<int>(n)));
            T tau_n1 = tau, n_fact = T(1);
            for (std::size_t n = 0; n <= d; ++n) {
                if (n > 0) {
                    tau_n1 *= tau;
                    n_fact *= T(n);
                }
                sink(static_cast<int>(n), tau_n1 * (n_fact * phi[n + 1]));
            }
            return;
        }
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

} // namespace sectan::numeric
