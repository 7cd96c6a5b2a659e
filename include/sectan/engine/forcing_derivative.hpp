// sectan::detail: rigorous enclosures of F' and F'' on a time slab inside one forcing piece.
// F'' serves the corrected bracket order (engine/defect.hpp); F' the crossing search, whose
// slabs are monotone when y' = F + shift - a y has a certified sign (engine/crossing.hpp).
// Known for the closed-form models and a resampled callable's cubic pieces, and for a user
// ForcingModel with the optional members derivative_range_on(t1, t2) (F') and
// second_derivative_range_on(t1, t2) (F''). forcing_derivative_known<K, G>() says whether the
// local model G has its K-th derivative (the dispatch of forcing_derivative_on<K>).
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/forcing.hpp>
#include <sectan/numeric/range.hpp>
#include <sectan/numeric/rounding.hpp>
#include <sectan/sampled_forcing.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <numbers>
#include <utility>
#include <type_traits>

namespace sectan::detail {

/// The user's member for the K-th derivative (K = 1 or 2).
template <int K, class F>
concept HasDerivativeRangeOf = (K == 1 && HasDerivativeRange<F>) || (K == 2 && HasSecondDerivativeRange<F>);

template <class G>
concept SampledPiece = requires(const G& g) { g.t0; g.c; g.width_band; };

/// Whether forcing_derivative_on<K> knows the K-th derivative of the local model G (the same dispatch).
template <int K, class G>
[[nodiscard]] consteval bool forcing_derivative_known() {
    using T = typename G::scalar_type;
    if constexpr (HasDerivativeRangeOf<K, G>)
        return true;
    else if constexpr (requires(const G& g) { *g.f; } && !requires(const G& g) { g.p; })
        return forcing_derivative_known<K, std::remove_cvref_t<decltype(*std::declval<const G&>().f)>>();
    else if constexpr (std::is_same_v<G, forcing::constant<T>> || std::is_same_v<G, forcing::linear<T>> ||
                       std::is_same_v<G, polynomial_at<T>> || std::is_same_v<G, forcing::polynomial<T>> ||
                       std::is_same_v<G, forcing::sinusoid<T>> || SampledPiece<G>)
        return true;
    else if constexpr (requires(const G& g) { g.a; g.b; })
        return forcing_derivative_known<K, decltype(std::declval<const G&>().a)>() &&
               forcing_derivative_known<K, decltype(std::declval<const G&>().b)>();
    else if constexpr (requires(const G& g) { g.k; g.g; })
        return forcing_derivative_known<K, decltype(std::declval<const G&>().g)>();
    else
        return false;
}

/// The local model the engine works on for F (detail::localize(f, t)).
template <class F>
using local_model_t = std::remove_cvref_t<decltype(localize(std::declval<const F&>(), typename F::scalar_type{}))>;

/// Whether the corrected order can bound F'' on the pieces of F (F as solve passes it).
template <class F>
inline constexpr bool has_forcing_curvature = forcing_derivative_known<2, local_model_t<F>>();

/// The K-th derivative of F (K = 1, 2) on [t1, t2] (inside one piece of the local model g),
/// outward rounded (docs/method.md "Rounding pads" [polynomial-range], [sinusoid-range],
/// [monotone-range]: the pads cover the falling-factorial products and the shifted phase).
template <int K, class G, class T>
[[nodiscard]] range<T> forcing_derivative_on(const G& g, T t1, T t2) {
    static_assert(K == 1 || K == 2);
    using std::abs;
    if constexpr (HasDerivativeRangeOf<K, G>) {
        if constexpr (K == 1)
            return g.derivative_range_on(t1, t2);
        else
            return g.second_derivative_range_on(t1, t2);
    } else if constexpr (requires { *g.f; } && !requires { g.p; }) { // forcing_ref
        return forcing_derivative_on<K>(*g.f, t1, t2);
    } else if constexpr (std::is_same_v<G, forcing::constant<T>>) {
        return {T(0), T(0)};
    } else if constexpr (std::is_same_v<G, forcing::linear<T>>) {
        if constexpr (K == 1)
            return {g.slope, g.slope};
        else
            return {T(0), T(0)};
    } else if constexpr (std::is_same_v<G, polynomial_at<T>>) {
        return forcing_derivative_on<K>(*g.p, t1, t2);
    } else if constexpr (std::is_same_v<G, forcing::polynomial<T>>) {
        // Interval Horner on the derivative's coefficients k c_k or k (k - 1) c_k (one more
        // rounding each).
        const range<T> x{t1 - g.t_ref, t2 - g.t_ref};
        const std::size_t n = g.coeffs.size();
        range<T> p{T(0), T(0)};
        T mag = T(0);
        for (std::size_t k = n; k-- > static_cast<std::size_t>(K);) {
            const T ck = T(K == 1 ? k : k * (k - 1)) * g.coeffs[k];
            p = p * x + ck;
            mag = mag * std::max(abs(x.lo), abs(x.hi)) + abs(ck);
        }
        return widen(p, numeric::rounding::polynomial_range<T>(n + 1) * mag);
    } else if constexpr (std::is_same_v<G, forcing::sinusoid<T>>) {
        const T w = g.omega;
        if constexpr (K == 1) {
            // F' = A w sin(w t + phase + pi/2): a sinusoid's own enclosure, padded for the rounded
            // product A w and the shifted phase (|error| <= u (|phase| + 2)).
            const forcing::sinusoid<T> d{g.amplitude * w, w, g.phase + std::numbers::pi_v<T> / T(2)};
            return widen(d.range_on(t1, t2), numeric::rounding::sinusoid_range<T> * abs(d.amplitude) * (T(3) + abs(g.phase)));
        } else {
            // F'' = -w^2 F: the sinusoid's own enclosure, times -w^2 (two more roundings).
            const T w2 = w * w;
            const range<T> v = (-w2) * g.range_on(t1, t2);
            return widen(v, numeric::rounding::polynomial_range<T>(1) * w2 * abs(g.amplitude));
        }
    } else if constexpr (SampledPiece<G>) {
        const T x1 = t1 - g.t0, x2 = t2 - g.t0, xm = std::max(abs(x1), abs(x2));
        if constexpr (K == 1) {
            // The cubic's F' = c1 + 2 c2 x + 3 c3 x^2: its end values and, inside, its vertex.
            auto d = [&](T x) { return g.c[1] + (T(2) * g.c[2] + T(3) * g.c[3] * x) * x; };
            const T v1 = d(x1), v2 = d(x2);
            range<T> v{std::min(v1, v2), std::max(v1, v2)};
            if (g.c[3] != T(0)) {
                const T xv = -g.c[2] / (T(3) * g.c[3]);
                if (xv > std::min(x1, x2) && xv < std::max(x1, x2)) v = hull(v, range<T>{d(xv), d(xv)});
            }
            const T mag = abs(g.c[1]) + (T(2) * abs(g.c[2]) + T(3) * abs(g.c[3]) * xm) * xm;
            return widen(v, numeric::rounding::polynomial_range<T>(4) * mag);
        } else {
            // The cubic's F'' = 2 c2 + 6 c3 x is a line: its end values, padded (monotone_range).
            const T v1 = T(2) * g.c[2] + T(6) * g.c[3] * x1, v2 = T(2) * g.c[2] + T(6) * g.c[3] * x2;
            const T mag = T(2) * abs(g.c[2]) + T(6) * abs(g.c[3]) * xm;
            return widen(range<T>{std::min(v1, v2), std::max(v1, v2)}, numeric::rounding::monotone_range<T> * mag);
        }
    } else if constexpr (requires { g.a; g.b; }) { // sum
        return forcing_derivative_on<K>(g.a, t1, t2) + forcing_derivative_on<K>(g.b, t1, t2);
    } else { // scaled
        const range<T> v = g.k * forcing_derivative_on<K>(g.g, t1, t2);
        return widen(v, numeric::rounding::monotone_range<T> * std::max(abs(v.lo), abs(v.hi)));
    }
}

/// F'' on [t1, t2] (the corrected order's name for forcing_derivative_on<2>).
template <class G, class T>
[[nodiscard]] range<T> forcing_curvature_on(const G& g, T t1, T t2) {
    return forcing_derivative_on<2>(g, t1, t2);
}

} // namespace sectan::detail
