// sectan: forcing functions F(t) with closed-form responses.
//
// The engine solves, on a segment that starts at t_k with value y_k and uses the line a*y + b,
//     y(t_k + tau) = y_k * exp(-a tau) + response(a, t_k, tau) - b * I0(a, tau),
// where response(a, t_k, tau) = integral_0^tau exp(-a (tau - s)) F(t_k + s) ds is the forcing's
// convolution with the decay kernel and I0 = (1 - exp(-a tau)) / a. This is the local-time form
// (y_k - y_p(t_k)) exp(-a (t - t_k)) + y_p(t) with the particular solution folded into one
// integral, which stays accurate when a*tau is small (no 1/a^k cancellation) and never forms
// absolute constants times exp(-a t).
//
// The ForcingModel concept and its optional members (piece_value, local, validate) are listed
// in <sectan/concepts.hpp>.
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/numeric/kernels.hpp>
#include <sectan/numeric/rounding.hpp>
#include <sectan/error.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <numbers>
#include <type_traits>
#include <utility>
#include <vector>

namespace sectan {

namespace forcing {

/// F(t) = value.
template <class T = double>
struct constant {
    using scalar_type = T;
    T value;
    [[nodiscard]] T operator()(T) const noexcept { return value; }
    [[nodiscard]] T piece_value(T) const noexcept { return value; }
    [[nodiscard]] T response(T a, T, T tau) const { return value * detail::decay_integral(a, tau); }
    [[nodiscard]] range<T> range_on(T, T) const noexcept { return {value, value}; }
    [[nodiscard]] T next_break(T) const noexcept { return detail::infinity<T>; }
    [[nodiscard]] T band(T) const noexcept { return T(0); }
    void validate() const { detail_check(value); }

private:
    static void detail_check(T v) {
        if (!detail::is_finite(v)) throw invalid_argument(detail::message("forcing::constant.value = ", v, " must be finite"));
    }
};
template <class T>
constant(T) -> constant<T>;

template <class T>
struct polynomial;
} // namespace forcing
namespace detail {
template <class T>
struct polynomial_at;
/// The values of a line at both ends of a time slab, as a range padded for their rounding.
template <class T>
[[nodiscard]] inline range<T> line_range(T v1, T v2) noexcept {
    const T pad = rounding::monotone_range<T> * std::max(abs_of(v1), abs_of(v2));
    return widen(range<T>{std::min(v1, v2), std::max(v1, v2)}, pad);
}
} // namespace detail
namespace forcing {

/// F(t) = sum_k coeffs[k] * (t - t_ref)^k, any degree.
template <class T = double>
struct polynomial {
    using scalar_type = T;
    std::vector<T> coeffs;
    T t_ref = T(0);

    [[nodiscard]] T operator()(T t) const noexcept {
        const T x = t - t_ref;
        T p = T(0);
        for (auto it = coeffs.rbegin(); it != coeffs.rend(); ++it) p = p * x + *it;
        return p;
    }
    /// sum_n c_n(t_k) I_n(a, tau) with c_n the Taylor coefficients at t_k (computed on the fly).
    [[nodiscard]] T response(T a, T tk, T tau) const {
        const T x = tk - t_ref;
        T sum = T(0);
        detail::monomial_convolutions(a, tau, degree(), [&](int n, T in) { sum += taylor(n, x) * in; });
        return sum;
    }
    /// The n-th Taylor coefficient at t_ref + x.
    [[nodiscard]] T taylor(int n, T x) const {
        T cn = T(0), binom = T(1), xp = T(1); // binom = C(k, n), xp = x^(k - n)
        for (int k = n; k <= degree(); ++k) {
            cn += coeffs[static_cast<std::size_t>(k)] * binom * xp;
            binom = binom * T(k + 1) / T(k + 1 - n);
            xp *= x;
        }
        return cn;
    }
    [[nodiscard]] int degree() const noexcept { return static_cast<int>(coeffs.size()) - 1; }
    /// The engine works from one segment start at a time: keep the Taylor coefficients there.
    [[nodiscard]] detail::polynomial_at<T> local(T t) const { return {this, t}; }
    /// Interval Horner evaluation: rigorous up to rounding, which the pad covers.
    [[nodiscard]] range<T> range_on(T t1, T t2) const noexcept {
        using std::abs;
        const range<T> x{t1 - t_ref, t2 - t_ref};
        range<T> p{T(0), T(0)};
        T mag = T(0);
        for (auto it = coeffs.rbegin(); it != coeffs.rend(); ++it) {
            p = p * x + *it;
            mag = mag * std::max(abs(x.lo), abs(x.hi)) + abs(*it);
        }
        return widen(p, numeric::rounding::polynomial_range<T>(coeffs.size()) * mag);
    }
    [[nodiscard]] T next_break(T) const noexcept { return detail::infinity<T>; }
    [[nodiscard]] T band(T) const noexcept { return T(0); }
    void validate() const {
        if (coeffs.empty()) throw invalid_argument("forcing::polynomial has no coefficients");
        for (std::size_t k = 0; k < coeffs.size(); ++k)
            if (!detail::is_finite(coeffs[k]))
                throw invalid_argument(detail::message("forcing::polynomial.coeffs[", k, "] = ", coeffs[k], " must be finite"));
        if (!detail::is_finite(t_ref)) throw invalid_argument(detail::message("forcing::polynomial.t_ref = ", t_ref, " must be finite"));
    }
};

} // namespace forcing

namespace detail {
/// A polynomial seen from one start time tk, its Taylor coefficients there computed once (up to
/// degree 7; higher degrees forward every call). response(a, tk, tau) is bit-identical to the
/// polynomial's own, so what the engine computes here the solution reproduces later.
template <class T>
struct polynomial_at {
    static constexpr int max_cached = 7;
    using scalar_type = T;
    const forcing::polynomial<T>* p;
    T tk;
    std::array<T, max_cached + 1> c{};
    polynomial_at(const forcing::polynomial<T>* poly, T t) : p(poly), tk(t) {
        if (p->degree() <= max_cached)
            for (int n = 0; n <= p->degree(); ++n) c[static_cast<std::size_t>(n)] = p->taylor(n, tk - p->t_ref);
    }
    [[nodiscard]] T operator()(T t) const noexcept { return (*p)(t); }
    [[nodiscard]] T response(T a, T t, T tau) const {
        if (!(t == tk) || p->degree() > max_cached) return p->response(a, t, tau);
        T sum = T(0);
        monomial_convolutions(a, tau, p->degree(), [&](int n, T in) { sum += c[static_cast<std::size_t>(n)] * in; });
        return sum;
    }
    [[nodiscard]] range<T> range_on(T t1, T t2) const noexcept { return p->range_on(t1, t2); }
    [[nodiscard]] T next_break(T t) const noexcept { return p->next_break(t); }
    [[nodiscard]] T band(T t) const noexcept { return p->band(t); }
};
} // namespace detail

namespace forcing {

/// F(t) = value + slope * (t - t_ref): two scalars, no allocation (a thrust ramp over one step).
template <class T = double>
struct linear {
    using scalar_type = T;
    T value;
    T slope;
    T t_ref = T(0);

    [[nodiscard]] T operator()(T t) const noexcept { return value + slope * (t - t_ref); }
    [[nodiscard]] T response(T a, T tk, T tau) const {
        const T f0 = (*this)(tk);
        T r = T(0);
        detail::monomial_convolutions(a, tau, 1, [&](int n, T in) { r += (n == 0 ? f0 : slope) * in; });
        return r;
    }
    [[nodiscard]] range<T> range_on(T t1, T t2) const noexcept { return detail::line_range((*this)(t1), (*this)(t2)); }
    [[nodiscard]] T next_break(T) const noexcept { return detail::infinity<T>; }
    [[nodiscard]] T band(T) const noexcept { return T(0); }
    void validate() const {
        if (!detail::is_finite(value) || !detail::is_finite(slope) || !detail::is_finite(t_ref))
            throw invalid_argument(detail::message("forcing::linear{value = ", value, ", slope = ", slope, ", t_ref = ", t_ref, "} must be finite"));
    }
};
template <class T>
linear(T, T) -> linear<T>;
template <class T>
linear(T, T, T) -> linear<T>;

/// F(t) = amplitude * sin(omega * t + phase).
template <class T = double>
struct sinusoid {
    using scalar_type = T;
    T amplitude;
    T omega;
    T phase = T(0);

    [[nodiscard]] T operator()(T t) const noexcept {
        using std::sin;
        return amplitude * sin(omega * t + phase);
    }
    /// Im(A e^{i(theta + w tau)} * integral_0^tau e^{-(a + i w) u} du), theta the phase at t_k.
    [[nodiscard]] T response(T a, T tk, T tau) const {
        using std::cos;
        using std::sin;
        const T th = omega * (tk + tau) + phase;
        const std::complex<T> k = detail::complex_decay_integral(a, omega, tau);
        return amplitude * (sin(th) * k.real() + cos(th) * k.imag());
    }
    [[nodiscard]] range<T> range_on(T t1, T t2) const noexcept {
        using std::abs;
        using std::ceil;
        using std::floor;
        constexpr T two_pi = T(2) * std::numbers::pi_v<T>;
        constexpr T half_pi = std::numbers::pi_v<T> / T(2);
        const T amp = abs(amplitude);
        const T pad = numeric::rounding::sinusoid_range<T> * amp * (T(1) + abs(omega) * std::max(abs(t1), abs(t2)));
        if (abs(omega) * (t2 - t1) >= two_pi) return {-amp, amp};
        T th1 = omega * t1 + phase, th2 = omega * t2 + phase;
        if (th1 > th2) std::swap(th1, th2);
        const T v1 = (*this)(t1), v2 = (*this)(t2);
        T lo = std::min(v1, v2), hi = std::max(v1, v2);
        // sin peaks at pi/2 + 2 pi k and dips at -pi/2 + 2 pi k; widen the test by the pad.
        const T slack = pad / std::max(amp, T(1e-300));
        const bool has_peak = ceil((th1 - half_pi - slack) / two_pi) <= floor((th2 - half_pi + slack) / two_pi);
        const bool has_dip = ceil((th1 + half_pi - slack) / two_pi) <= floor((th2 + half_pi + slack) / two_pi);
        if (has_peak) (amplitude >= T(0) ? hi : lo) = amplitude;
        if (has_dip) (amplitude >= T(0) ? lo : hi) = -amplitude;
        return widen(range<T>{lo, hi}, pad);
    }
    [[nodiscard]] T next_break(T) const noexcept { return detail::infinity<T>; }
    [[nodiscard]] T band(T) const noexcept { return T(0); }
    void validate() const {
        if (!detail::is_finite(amplitude) || !detail::is_finite(omega) || !detail::is_finite(phase))
            throw invalid_argument(detail::message("forcing::sinusoid{amplitude = ", amplitude, ", omega = ", omega,
                                                   ", phase = ", phase, "} must be finite"));
    }
};
template <class T>
sinusoid(T, T) -> sinusoid<T>;
template <class T>
sinusoid(T, T, T) -> sinusoid<T>;

/// F(t) = amplitude * exp(rate * t).
template <class T = double>
struct exponential {
    using scalar_type = T;
    T amplitude;
    T rate;

    [[nodiscard]] T operator()(T t) const noexcept {
        using std::exp;
        return amplitude * exp(rate * t);
    }
    /// A e^{r (t_k + tau)} * integral_0^tau e^{-(a + r) u} du: stable through a + r = 0.
    [[nodiscard]] T response(T a, T tk, T tau) const { return (*this)(tk + tau) * detail::decay_integral(a + rate, tau); }
    [[nodiscard]] range<T> range_on(T t1, T t2) const noexcept {
        const T v1 = (*this)(t1), v2 = (*this)(t2);
        using std::abs;
        const T pad = numeric::rounding::monotone_range<T> * std::max(abs(v1), abs(v2)) * (T(1) + abs(rate) * std::max(abs(t1), abs(t2)));
        return widen(range<T>{std::min(v1, v2), std::max(v1, v2)}, pad);
    }
    [[nodiscard]] T next_break(T) const noexcept { return detail::infinity<T>; }
    [[nodiscard]] T band(T) const noexcept { return T(0); }
    void validate() const {
        if (!detail::is_finite(amplitude) || !detail::is_finite(rate))
            throw invalid_argument(detail::message("forcing::exponential{amplitude = ", amplitude, ", rate = ", rate, "} must be finite"));
    }
};
template <class T>
exponential(T, T) -> exponential<T>;

namespace detail_pw {
template <class T>
void validate_table(const std::vector<T>& times, const std::vector<T>& values, const char* name) {
    if (times.empty()) throw invalid_argument(sectan::detail::message(name, ": times is empty"));
    if (times.size() != values.size())
        throw invalid_argument(sectan::detail::message(name, ": times has ", times.size(), " entries but values has ", values.size()));
    for (std::size_t i = 0; i < times.size(); ++i) {
        if (!sectan::detail::is_finite(times[i]) || !sectan::detail::is_finite(values[i]))
            throw invalid_argument(sectan::detail::message(name, ": entry ", i, " (t = ", times[i], ", value = ", values[i], ") is not finite"));
        if (i > 0 && !(times[i] > times[i - 1]))
            throw invalid_argument(sectan::detail::message(name, ": times must be strictly increasing, but times[", i, "] = ", times[i],
                                                           " <= times[", i - 1, "] = ", times[i - 1]));
    }
}
/// Index of the piece holding t: the last i with times[i] <= t (0 before the first sample).
template <class T>
[[nodiscard]] std::size_t piece(const std::vector<T>& times, T t) noexcept {
    const auto it = std::upper_bound(times.begin(), times.end(), t);
    return it == times.begin() ? 0 : static_cast<std::size_t>(it - times.begin()) - 1;
}
template <class T>
[[nodiscard]] T next_time(const std::vector<T>& times, T t, std::size_t first) noexcept {
    auto it = std::upper_bound(times.begin() + static_cast<std::ptrdiff_t>(std::min(first, times.size())), times.end(), t);
    return it == times.end() ? sectan::detail::infinity<T> : *it;
}
} // namespace detail_pw

/// Engine orders: values[i] held on [times[i], times[i+1]); values[0] before times[0], the last
/// value after the last time.
template <class T = double>
struct piecewise_constant {
    using scalar_type = T;
    std::vector<T> times;
    std::vector<T> values;

    [[nodiscard]] T operator()(T t) const noexcept { return values[detail_pw::piece(times, t)]; }
    [[nodiscard]] T piece_value(T t) const noexcept { return (*this)(t); }
    /// The piece holding t as a lighter model (the engine works on it between two breaks).
    [[nodiscard]] constant<T> local(T t) const noexcept { return {(*this)(t)}; }
    [[nodiscard]] T response(T a, T tk, T tau) const { return (*this)(tk) * detail::decay_integral(a, tau); }
    [[nodiscard]] range<T> range_on(T t1, T) const noexcept {
        const T v = (*this)(t1);
        return {v, v};
    }
    [[nodiscard]] T next_break(T t) const noexcept { return detail_pw::next_time(times, t, 1); }
    [[nodiscard]] T band(T) const noexcept { return T(0); }
    void validate() const { detail_pw::validate_table(times, values, "forcing::piecewise_constant"); }
};

} // namespace forcing

namespace detail {
/// forcing::piecewise_linear's piece as local() gives it: the rounded line L of the piece (value
/// and slope computed from the table) and, as its band, piecewise_linear::local_rounding, a
/// bound on |L - F| ([local-line]). The error is u of the table values, not of F, so where F
/// passes near 0 between large values only the band makes the bounds hold under F itself.
template <class T>
struct table_line : forcing::linear<T> {
    T rounding; ///< local_rounding of the piece
    [[nodiscard]] T band(T) const noexcept { return rounding; }
    /// F' and F'' on the piece, as for forcing::linear (engine/forcing_derivative.hpp).
    [[nodiscard]] range<T> derivative_range_on(T, T) const noexcept { return {this->slope, this->slope}; }
    [[nodiscard]] range<T> second_derivative_range_on(T, T) const noexcept { return {T(0), T(0)}; }
};
} // namespace detail

namespace forcing {

/// Sampled thrust: linear interpolation between (times[i], values[i]); end values held outside.
/// Each piece carries the band local_rounding (the rounding of its line against the table's exact
/// interpolant), so the bounds hold under the exact interpolant.
template <class T = double>
struct piecewise_linear {
    using scalar_type = T;
    std::vector<T> times;
    std::vector<T> values;

    [[nodiscard]] T operator()(T t) const noexcept {
        const std::size_t i = detail_pw::piece(times, t);
        return values[i] + slope(i, t) * (t - times[i]);
    }
    [[nodiscard]] T response(T a, T tk, T tau) const { return local(tk).response(a, tk, tau); }
    /// The piece holding t as a lighter model (the engine works on it between two breaks).
    [[nodiscard]] detail::table_line<T> local(T t) const noexcept {
        const std::size_t i = detail_pw::piece(times, t); // one search; the value as operator()'s
        return {{values[i] + slope(i, t) * (t - times[i]), slope(i, t), t}, piece_rounding(i)};
    }
    /// Padded by twice the band: its end values are within it of F, and so is local(t)'s line.
    [[nodiscard]] range<T> range_on(T t1, T t2) const noexcept {
        const auto k = detail_pw::piece(times, t1); // [t1, t2] lies in one piece: its line at t2
        return widen(detail::line_range((*this)(t1), values[k] + slope(k, t1) * (t2 - times[k])), T(2) * piece_rounding(k));
    }
    [[nodiscard]] T next_break(T t) const noexcept { return detail_pw::next_time(times, t, 0); }
    /// local(t)'s band: what segment_value and the width certificate add for the piece holding t.
    [[nodiscard]] T band(T t) const noexcept { return local_rounding(t); }
    void validate() const { detail_pw::validate_table(times, values, "forcing::piecewise_linear"); }
    /// [local-line] A bound on |local(t)(s) - F(s)| for s in the piece holding t: local's value
    /// and slope are rounded (docs/method.md "Evenly spaced outputs").
    [[nodiscard]] T local_rounding(T t) const noexcept { return piece_rounding(detail_pw::piece(times, t)); }

private:
    [[nodiscard]] T piece_rounding(std::size_t i) const noexcept {
        using std::abs;
        const T next = i + 1 < values.size() ? values[i + 1] : values[i];
        return numeric::rounding::local_line<T> * (T(2) * abs(values[i]) + abs(next));
    }
    [[nodiscard]] T slope(std::size_t i, T t) const noexcept {
        if (t < times.front() || i + 1 >= times.size()) return T(0);
        return (values[i + 1] - values[i]) / (times[i + 1] - times[i]);
    }
};

template <ForcingModel A, ForcingModel B>
struct sum;
template <ForcingModel A, ForcingModel B>
[[nodiscard]] sum<A, B> make_sum(A a, B b);

} // namespace forcing

namespace forcing {

/// F = A + B.
template <ForcingModel A, ForcingModel B>
struct sum {
    using scalar_type = typename A::scalar_type;
    A a;
    B b;
    [[nodiscard]] scalar_type operator()(scalar_type t) const { return a(t) + b(t); }
    [[nodiscard]] scalar_type response(scalar_type k, scalar_type tk, scalar_type tau) const {
        return a.response(k, tk, tau) + b.response(k, tk, tau);
    }
    [[nodiscard]] range<scalar_type> range_on(scalar_type t1, scalar_type t2) const {
        return a.range_on(t1, t2) + b.range_on(t1, t2);
    }
    [[nodiscard]] scalar_type next_break(scalar_type t) const { return std::min(a.next_break(t), b.next_break(t)); }
    [[nodiscard]] scalar_type band(scalar_type t) const { return a.band(t) + b.band(t); }
    [[nodiscard]] auto local(scalar_type t) const { return make_sum(detail::localize(a, t), detail::localize(b, t)); }
    void validate() const {
        a.validate();
        b.validate();
    }
};

/// F = k * G.
template <ForcingModel G>
struct scaled {
    using scalar_type = typename G::scalar_type;
    scalar_type k;
    G g;
    [[nodiscard]] scalar_type operator()(scalar_type t) const { return k * g(t); }
    [[nodiscard]] scalar_type response(scalar_type a, scalar_type tk, scalar_type tau) const { return k * g.response(a, tk, tau); }
    [[nodiscard]] range<scalar_type> range_on(scalar_type t1, scalar_type t2) const { return k * g.range_on(t1, t2); }
    [[nodiscard]] scalar_type next_break(scalar_type t) const { return g.next_break(t); }
    [[nodiscard]] scalar_type band(scalar_type t) const {
        using std::abs;
        return abs(k) * g.band(t);
    }
    [[nodiscard]] auto local(scalar_type t) const {
        auto l = detail::localize(g, t);
        return scaled<decltype(l)>{k, std::move(l)};
    }
    void validate() const {
        if (!detail::is_finite(k)) throw invalid_argument(detail::message("forcing::scaled.k = ", k, " must be finite"));
        g.validate();
    }
};

template <ForcingModel A, ForcingModel B>
[[nodiscard]] sum<A, B> make_sum(A a, B b) {
    return {std::move(a), std::move(b)};
}
template <ForcingModel A, ForcingModel B>
[[nodiscard]] sum<A, B> operator+(A a, B b) {
    return {std::move(a), std::move(b)};
}
template <ForcingModel G>
[[nodiscard]] scaled<G> operator*(typename G::scalar_type k, G g) {
    return {k, std::move(g)};
}
template <ForcingModel G>
[[nodiscard]] scaled<G> operator*(G g, typename G::scalar_type k) {
    return {k, std::move(g)};
}

} // namespace forcing

/// The times strictly inside (t0, t1) where f or its slope jumps (empty for plain callables).
template <class F, class T>
[[nodiscard]] std::vector<T> break_times(const F& f, T t0, T t1) {
    std::vector<T> out;
    if constexpr (ForcingModel<F>) {
        for (T t = f.next_break(t0); t < t1; t = f.next_break(t)) out.push_back(t);
    }
    return out;
}

} // namespace sectan
