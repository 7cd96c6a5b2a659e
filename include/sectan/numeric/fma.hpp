// sectan::numeric: a b + c written the same way wherever it appears.
//
// Compilers contract a * b + c into an FMA as they see fit (-ffp-contract), possibly differently
// in the stepper, the fleet's vector loops and run_moving, whose results must agree bit for bit;
// an explicit std::fma (one rounding, the same in every lane) leaves them nothing to contract.
// Without FMA hardware nothing can be contracted, and std::fma would be a slow library call.
#pragma once

#include <cmath>
#include <type_traits>

namespace sectan::numeric {

/// Whether the target has FMA hardware (then float and double use explicit std::fma).
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA) || (defined(__FP_FAST_FMA) && defined(__FP_FAST_FMAF))
inline constexpr bool fma_hardware = true;
#else
inline constexpr bool fma_hardware = false;
#endif
template <class T>
inline constexpr bool explicit_fma = fma_hardware && (std::is_same_v<T, double> || std::is_same_v<T, float>);

/// a b + c: one fused multiply-add where explicit_fma<T>, else a product and a sum (which
/// nothing can then contract).
template <class T>
[[nodiscard]] inline T multiply_add(T a, T b, T c) noexcept {
    if constexpr (explicit_fma<T>)
        return std::fma(a, b, c);
    else
        return a * b + c;
}

} // namespace sectan::numeric
