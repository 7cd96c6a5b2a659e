// sectan::detail: the closed form of one bound on one segment, in local time, and a recorded
// segment's value (what the tracker computes and what a solution evaluates later: one function,
// so they agree bit for bit).
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/numeric/fma.hpp>
#include <sectan/numeric/kernels.hpp>
#include <sectan/numeric/riccati.hpp>
#include <sectan/numeric/rounding.hpp>
#include <sectan/segment.hpp>

#include <cmath>
#include <type_traits>

namespace sectan::detail {

/// y(t) for y' = f(t) + shift - a*y, y(tk) = yk, in local time. Written with multiply_add, so a
/// compiler that contracts a * b + c cannot evaluate it differently in different places (a
/// solution's scalar and array evaluations must agree bit for bit).
/// `d`: decay_and_integral(a, t - tk), when the caller has it already (the rounding allowance
/// needs the same pair).
template <class T, class F>
[[nodiscard]] inline T closed_form(const F& f, T tk, T yk, T a, T shift, T t, const decay_pair<T>& d) {
    const T tau = t - tk;
    if constexpr (PiecewiseConstantForcing<F, T>)
        return multiply_add(yk, d.e, (T(f.piece_value(tk)) + shift) * d.i0);
    else
        return multiply_add(shift, d.i0, multiply_add(yk, d.e, T(f.response(a, tk, tau))));
}
template <class T, class F>
[[nodiscard]] inline T closed_form(const F& f, T tk, T yk, T a, T shift, T t) {
    return closed_form(f, tk, yk, a, shift, t, decay_and_integral(a, t - tk));
}

/// The Riccati flow y' = g - q1 y - q2 y^2 of a bound in a Riccati cell under constant forcing
/// `force` (band `band`, sg = -1 lower, +1 upper): g = force + sg band - intercept, moved outward
/// by [riccati-input] so the flow solved lies on the bound's side of the exact one.
template <class T>
[[nodiscard]] inline numeric::riccati_flow<T> riccati_flow_of(T q2, T q1, T intercept, T force, T band, T sg) noexcept {
    using std::abs;
    const T g = force + sg * band - intercept;
    return numeric::riccati_flow<T>::make(q2, q1, g + sg * (numeric::rounding::riccati_input<T> * (abs(force) + abs(band) + abs(intercept))));
}

/// One bound's step of length dt of a Riccati flow: y -> (a y + b) / (c y + d) + sg allowance,
/// riccati.hpp's value() regrouped (a = 1 - T q1/2, b = T g, c = T q2, d = 1 + T q1/2, T =
/// t_of(dt)): two multiply-adds, a division and an add a step, for the stepper's constant step
/// (engine/moebius.hpp) and a solution's evenly spaced outputs.
template <class T>
struct moebius_map {
    T a, b, c, d, allowance;
};

/// The step of `flow` over dt, its allowance valid for every start in [y_min, y_max] and |y| <=
/// y_abs over the step ([moebius-step]); +inf where it cannot be bounded (a pole of the map in
/// the step, the tan branch too long, t_of without a bound).
template <class T>
[[nodiscard]] inline moebius_map<T> moebius_map_of(const numeric::riccati_flow<T>& flow, T dt, T y_min, T y_max, T y_abs) noexcept {
    const auto tt = flow.t_of(dt);
    const T h = flow.a / T(2);
    const T allowance = flow.allowance_on(y_min, y_max, tt.t, tt.err, y_abs, numeric::rounding::moebius_step<T>);
    return {numeric::multiply_add(-tt.t, h, T(1)), tt.t * flow.g, tt.t * flow.c, numeric::multiply_add(tt.t, h, T(1)), allowance};
}

/// The end value of a step from y (sg = -1 lower, +1 upper): one arithmetic wherever it runs
/// (stepper, its trackers' path, fleet, evenly spaced outputs), so all agree bit for bit.
template <class T>
[[nodiscard]] inline T moebius_end(T y, const moebius_map<T>& m, T sg) noexcept {
    return numeric::multiply_add(m.a, y, m.b) / numeric::multiply_add(m.c, y, m.d) + sg * m.allowance;
}

/// Value of a recorded segment at t (outward: lower bounds round down, upper bounds up).
template <class T, class F>
[[nodiscard]] inline T segment_value(const segment<T>& s, const F& f, bound side, T t) {
    if (s.kind == motion::holding) return s.y_start;
    if (t == s.t_end) return s.y_end; // the same arithmetic, already done
    const T sg = side == bound::lower ? T(-1) : T(1);
    if (t == s.t_start) return s.y_start + sg * s.rounding; // exp(0) = 1, I0(0) = 0: exact
    if constexpr (PiecewiseConstantForcing<F, T> && std::is_floating_point_v<T>) {
        if (s.quad != T(0)) { // Riccati: s.rounding covers the whole segment (tracker::run_riccati)
            const auto flow = riccati_flow_of(s.quad, s.slope, s.intercept, T(f.piece_value(s.t_start)), T(f.band(s.t_start)), sg);
            return flow.value(s.y_start, flow.t_of(t - s.t_start).t) + sg * s.rounding;
        }
    }
    return closed_form(f, s.t_start, s.y_start, s.slope, sg * T(f.band(s.t_start)) - s.intercept, t) + sg * s.rounding;
}

} // namespace sectan::detail
