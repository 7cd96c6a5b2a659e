// sectan::detail: a rigorous enclosure of F'' on a time slab inside one forcing piece, for the
// corrected bracket order (engine/defect.hpp). Known for the closed-form models and a resampled
// callable's cubic pieces, and for a user ForcingModel with the optional member
// second_derivative_range_on(t1, t2); has_forcing_curvature<F> says whether it exists.
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/forcing.hpp>
#include <sectan/numeric/range.hpp>
#include <sectan/numeric/rounding.hpp>
#include <sectan/sampled_forcing.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <utility>
#include <type_traits>

namespace sectan::detail {

template <class F>
concept HasSecondDerivativeRange = requires(const F& f, typename F::scalar_type t) {
    { f.second_derivative_range_on(t, t) } -> std::same_as<range<typename F::scalar_type>>;
};

template <class G>
concept SampledPiece = requires(const G& g) { g.t0; g.c; g.width_band; };

/// Whether forcing_curvature_on knows F'' of the local model G (the same dispatch).
template <class G>
[[nodiscard]] consteval bool forcing_curvature_known() {
    using T = typename G::scalar_type;
    if constexpr (HasSecondDerivativeRange<G>)
        return true;
    else if constexpr (requires(const G& g) { *g.f; } && !requires(const G& g) { g.p; })
        return forcing_curvature_known<std::remove_cvref_t<decltype(*std::declval<const G&>().f)>>();
    else if constexpr (std::is_same_v<G, forcing::constant<T>> || std::is_same_v<G, forcing::linear<T>> ||
                       std::is_same_v<G, polynomial_at<T>> || std::is_same_v<G, forcing::polynomial<T>> ||
                       std::is_same_v<G, forcing::sinusoid<T>> || SampledPiece<G>)
        return true;
    else if constexpr (requires(const G& g) { g.a; g.b; })
        return forcing_curvature_known<decltype(std::declval<const G&>().a)>() &&
               forcing_curvature_known<decltype(std::declval<const G&>().b)>();
    else if constexpr (requires(const G& g) { g.k; g.g; })
        return forcing_curvature_known<decltype(std::declval<const G&>().g)>();
    else
        return false;
}

/// Whether the corrected order can bound F'' on the pieces of F (F as solve passes it; the
/// engine works on detail::localize(f, t)).
template <class F>
inline constexpr bool has_forcing_curvature = forcing_curvature_known<
    std::remove_cvref_t<decltype(localize(std::declval<const F&>(), typename F::scalar_type{}))>>();

/// F'' on [t1, t2] (inside one piece of the local model g), outward rounded
/// (docs/method.md "Corrected brackets": the polynomial pad covers the k (k - 1) c_k products).
template <class G, class T>
[[nodiscard]] range<T> forcing_curvature_on(const G& g, T t1, T t2) {
    using std::abs;
    if constexpr (HasSecondDerivativeRange<G>) {
        return g.second_derivative_range_on(t1, t2);
    } else if constexpr (requires { *g.f; } && !requires { g.p; }) { // forcing_ref
        return forcing_curvature_on(*g.f, t1, t2);
    } else if constexpr (std::is_same_v<G, forcing::constant<T>> || std::is_same_v<G, forcing::linear<T>>) {
        return {T(0), T(0)};
    } else if constexpr (std::is_same_v<G, polynomial_at<T>>) {
        return forcing_curvature_on(*g.p, t1, t2);
    } else if constexpr (std::is_same_v<G, forcing::polynomial<T>>) {
        // Interval Horner on the derivative's coefficients k (k - 1) c_k (one more rounding each).
        const range<T> x{t1 - g.t_ref, t2 - g.t_ref};
        const std::size_t n = g.coeffs.size();
        range<T> p{T(0), T(0)};
        T mag = T(0);
        for (std::size_t k = n; k-- > 2;) {
            const T ck = T(k * (k - 1)) * g.coeffs[k];
            p = p * x + ck;
            mag = mag * std::max(abs(x.lo), abs(x.hi)) + abs(ck);
        }
        return widen(p, numeric::rounding::polynomial_range<T>(n + 1) * mag);
    } else if constexpr (std::is_same_v<G, forcing::sinusoid<T>>) {
        // F'' = -omega^2 F: the sinusoid's own enclosure, times -omega^2 (two more roundings).
        const T w2 = g.omega * g.omega;
        const range<T> v = (-w2) * g.range_on(t1, t2);
        return widen(v, numeric::rounding::polynomial_range<T>(1) * w2 * abs(g.amplitude));
    } else if constexpr (SampledPiece<G>) {
        // The cubic's F'' = 2 c2 + 6 c3 x is a line: its end values, padded (monotone_range).
        const T x1 = t1 - g.t0, x2 = t2 - g.t0;
        const T v1 = T(2) * g.c[2] + T(6) * g.c[3] * x1, v2 = T(2) * g.c[2] + T(6) * g.c[3] * x2;
        const T mag = T(2) * abs(g.c[2]) + T(6) * abs(g.c[3]) * std::max(abs(x1), abs(x2));
        return widen(range<T>{std::min(v1, v2), std::max(v1, v2)}, numeric::rounding::monotone_range<T> * mag);
    } else if constexpr (requires { g.a; g.b; }) { // sum
        return forcing_curvature_on(g.a, t1, t2) + forcing_curvature_on(g.b, t1, t2);
    } else { // scaled
        const range<T> v = g.k * forcing_curvature_on(g.g, t1, t2);
        return widen(v, numeric::rounding::monotone_range<T> * std::max(abs(v.lo), abs(v.hi)));
    }
}

} // namespace sectan::detail
