// sectan::detail: the closed form of one bound on one segment, in local time, and a recorded
// segment's value (what the tracker computes and what a solution evaluates later: one function,
// so they agree bit for bit).
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/numeric/fma.hpp>
#include <sectan/numeric/kernels.hpp>
#include <sectan/segment.hpp>

namespace sectan::detail {

/// y(t) for y' = f(t) + shift - a*y, y(tk) = yk, in local time. Written with multiply_add, so a
/// compiler that contracts a * b + c cannot evaluate it differently in different places (a
/// solution's scalar and array evaluations must agree bit for bit).
template <class T, class F>
[[nodiscard]] inline T closed_form(const F& f, T tk, T yk, T a, T shift, T t) {
    const T tau = t - tk;
    if constexpr (PiecewiseConstantForcing<F, T>) {
        const auto [e, i0] = decay_and_integral(a, tau);
        return multiply_add(yk, e, (T(f.piece_value(tk)) + shift) * i0);
    } else {
        const auto [e, i0] = decay_and_integral(a, tau);
        return multiply_add(shift, i0, multiply_add(yk, e, T(f.response(a, tk, tau))));
    }
}

/// Value of a recorded segment at t (outward: lower bounds round down, upper bounds up).
template <class T, class F>
[[nodiscard]] inline T segment_value(const segment<T>& s, const F& f, bound side, T t) {
    if (s.kind == motion::holding) return s.y_start;
    if (t == s.t_end) return s.y_end; // the same arithmetic, already done
    const T sg = side == bound::lower ? T(-1) : T(1);
    if (t == s.t_start) return s.y_start + sg * s.rounding; // exp(0) = 1, I0(0) = 0: exact
    return closed_form(f, s.t_start, s.y_start, s.slope, sg * T(f.band(s.t_start)) - s.intercept, t) + sg * s.rounding;
}

} // namespace sectan::detail
