// sectan: every customisation point in one place -- what a user type must provide, what it may
// provide, and what the library does when an optional member is absent.
//
// Resistance R (scalar T), required:
//   T         r.value(y)                          R(y)
//   T         r.derivative(y)                     R'(y)
//   curvature r.curvature_on(lo, hi)              the sign of R'' on [lo, hi]: convex, concave,
//                                                 linear, or mixed when it changes sign (or is
//                                                 not known). Rigorous: "convex" promises R'' >= 0
//                                                 on the whole interval; the bracket rests on it.
// Resistance, optional (used when present; the fallback otherwise):
//   T              r.domain_min()                 smallest y where R is defined    (-inf)
//   std::vector<T> r.split_points()               where the curvature changes sign: always an
//                                                 edge of the partition            (none)
//   T              r.tangent_point(a, lo, hi)     y in [lo, hi] with R'(y) = a, or NaN
//                                                                                  (root finder)
//   T              r.second_derivative(y)         R''(y): first guess of a cell's width
//                                                                                  (grown from 1)
//   T              r.second_derivative_bound(lo, hi)  a bound on |R''|: lets the engine bracket
//                                                 an interval of mixed curvature   (refused)
//   T              r.third_derivative_bound(lo, hi)   a rigorous bound on |R'''| (+inf where it is
//                                                 unbounded): enables the Riccati bracket order
//                                                 on such intervals      (linear order only)
//   void           r.validate()                   throws sectan::invalid_argument  (no check)
//
// ForcingModel F (T = F::scalar_type), required:
//   T          f(t)                    the value
//   T          f.response(a, tk, tau)  integral_0^tau exp(-a (tau - s)) F(tk + s) ds, with
//                                      [tk, tk + tau] inside one piece
//   range<T>   f.range_on(t1, t2)      a rigorous enclosure of F on [t1, t2] (within one piece)
//   T          f.next_break(t)         the first time > t where F or F' jumps (+inf if none)
//   T          f.band(t)               half-width of the uncertainty band around F on the piece
//                                      holding t (0 for exact closed forms)
// ForcingModel, optional:
//   T          f.piece_value(t)        F is constant on each piece: its closed form takes one
//                                      exponential, a stepper one multiply-add   (general form)
//   G          f.local(t)              the piece holding t as a lighter ForcingModel, exact (within
//                                      its band) until next_break(t): piece searches leave the inner loops
//                                                                                (f itself)
//   void       f.validate()            throws sectan::invalid_argument          (no check)
//   range<T>   f.derivative_range_on(t1, t2)  a rigorous enclosure of F' on [t1, t2] (within
//                                      one piece): the crossing search accepts Newton's root
//                                      when y' has a certified sign, without bisecting slabs
//                                      (engine/crossing.hpp)                  (slabs only)
//   range<T>   f.second_derivative_range_on(t1, t2)  a rigorous enclosure of F'' on [t1, t2]
//                                      (within one piece): enables the corrected bracket order
//                                      for a user model (engine/forcing_derivative.hpp)
//                                                                       (linear order only)
//   The library's own models have both (a resampled callable's cubic pieces too); sums and
//   scalings of models have them when their parts do.
// Forcing: a ForcingModel, or any callable T(T) (solve resamples it, forcing::sampled).
//
// A minimal resistance (examples/custom_resistance.cpp; tests/static/concepts.cpp checks it):
//
//   struct exp_drag {                       // R(y) = c * (exp(k y) - 1), convex for c, k > 0
//       double c, k;
//       double value(double y) const { return c * std::expm1(k * y); }
//       double derivative(double y) const { return c * k * std::exp(k * y); }
//       sectan::curvature curvature_on(double, double) const { return sectan::curvature::convex; }
//   };
//   static_assert(sectan::Resistance<exp_drag>);
#pragma once

#include <sectan/numeric/range.hpp>
#include <sectan/numeric/scalar.hpp>

#include <concepts>
#include <type_traits>
#include <vector>

namespace sectan {

/// The sign of R'' on an interval.
enum class curvature { linear, convex, concave, mixed };

// ---- resistance
template <class R, class T = double>
concept Resistance = requires(const R& r, T y) {
    { r.value(y) } -> std::convertible_to<T>;
    { r.derivative(y) } -> std::convertible_to<T>;
    { r.curvature_on(y, y) } -> std::same_as<curvature>;
};
template <class R, class T = double>
concept HasDomainMin = requires(const R& r) {
    { r.domain_min() } -> std::convertible_to<T>;
};
template <class R, class T = double>
concept HasSplitPoints = requires(const R& r) {
    { *r.split_points().begin() } -> std::convertible_to<T>;
};
template <class R, class T = double>
concept HasTangentPoint = requires(const R& r, T y) {
    { r.tangent_point(y, y, y) } -> std::convertible_to<T>;
};
template <class R, class T = double>
concept HasSecondDerivative = requires(const R& r, T y) {
    { r.second_derivative(y) } -> std::convertible_to<T>;
};
template <class R, class T = double>
concept HasSecondDerivativeBound = requires(const R& r, T y) {
    { r.second_derivative_bound(y, y) } -> std::convertible_to<T>;
};
template <class R, class T = double>
concept HasThirdDerivativeBound = requires(const R& r, T y) {
    { r.third_derivative_bound(y, y) } -> std::convertible_to<T>;
};
/// A resistance or forcing that checks its own parameters.
template <class X>
concept HasValidate = requires(const X& x) { x.validate(); };

// ---- forcing
template <class F>
concept ForcingModel = requires(const F& f, typename F::scalar_type t) {
    { f(t) } -> std::convertible_to<typename F::scalar_type>;
    { f.response(t, t, t) } -> std::convertible_to<typename F::scalar_type>;
    { f.range_on(t, t) } -> std::same_as<range<typename F::scalar_type>>;
    { f.next_break(t) } -> std::convertible_to<typename F::scalar_type>;
    { f.band(t) } -> std::convertible_to<typename F::scalar_type>;
};
/// Anything `sectan::solve` accepts as forcing: a ForcingModel or a plain callable T(T).
template <class F, class T = double>
concept Forcing = ForcingModel<std::remove_cvref_t<F>> || std::is_invocable_r_v<T, const F&, T>;
/// Constant on each piece (engine orders).
template <class F, class T = double>
concept PiecewiseConstantForcing = requires(const F& f, T t) {
    { f.piece_value(t) } -> std::convertible_to<T>;
};
/// Has a lighter model of the piece holding t.
template <class F>
concept LocalizableForcing = requires(const F& f, typename F::scalar_type t) {
    { f.local(t) } -> ForcingModel;
};

/// Encloses F' on a slab inside one piece (optional; see the table above).
template <class F>
concept HasDerivativeRange = requires(const F& f, typename F::scalar_type t) {
    { f.derivative_range_on(t, t) } -> std::same_as<range<typename F::scalar_type>>;
};
/// Encloses F'' on a slab inside one piece (optional; see the table above).
template <class F>
concept HasSecondDerivativeRange = requires(const F& f, typename F::scalar_type t) {
    { f.second_derivative_range_on(t, t) } -> std::same_as<range<typename F::scalar_type>>;
};

// ---- the fallbacks of the optional members
/// Checks a resistance's or forcing's parameters: x.validate() when it has one, else nothing.
template <class X>
void validate_model(const X& x) {
    if constexpr (HasValidate<X>) x.validate();
}

namespace detail {
template <class R, class T>
[[nodiscard]] T domain_min_of(const R& r) {
    if constexpr (HasDomainMin<R, T>)
        return T(r.domain_min());
    else
        return -infinity<T>;
}
/// max |R'''| on [lo, hi]; +inf when the resistance does not say (the cell keeps its lines).
template <class R, class T>
[[nodiscard]] T third_derivative_bound_of(const R& r, T lo, T hi) {
    if constexpr (HasThirdDerivativeBound<R, T>)
        return T(r.third_derivative_bound(lo, hi));
    else
        return infinity<T>;
}
template <class R, class T>
[[nodiscard]] std::vector<T> split_points_of(const R& r) {
    std::vector<T> out;
    if constexpr (HasSplitPoints<R, T>)
        for (auto s : r.split_points()) out.push_back(T(s));
    return out;
}

/// A non-owning ForcingModel view (what localize returns for a model without pieces).
template <ForcingModel F>
struct forcing_ref {
    using scalar_type = typename F::scalar_type;
    const F* f;
    [[nodiscard]] scalar_type operator()(scalar_type t) const { return (*f)(t); }
    [[nodiscard]] scalar_type response(scalar_type a, scalar_type tk, scalar_type tau) const { return f->response(a, tk, tau); }
    [[nodiscard]] range<scalar_type> range_on(scalar_type t1, scalar_type t2) const { return f->range_on(t1, t2); }
    [[nodiscard]] scalar_type next_break(scalar_type t) const { return f->next_break(t); }
    [[nodiscard]] scalar_type band(scalar_type t) const { return f->band(t); }
};
/// The forcing on the piece holding t, as the lightest model that is exact there: breaks and
/// piece searches are then out of the engine's inner loops.
template <ForcingModel F>
[[nodiscard]] auto localize(const F& f, typename F::scalar_type t) {
    if constexpr (requires { f.local(t); })
        return f.local(t);
    else
        return forcing_ref<F>{&f};
}
} // namespace detail

} // namespace sectan
