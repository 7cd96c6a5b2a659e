// sectan::detail: pass 1 of a fleet step (sectan::fleet), the loop that moves every ship whose two
// bounds stay in their cell: the constant-step closed form y e + (F i0 + k) of
// tracker::try_constant_step for both bounds, and the test whether either bound left the cell's
// switching levels. A generic loop the compiler vectorises, and for double on x86-64 without AVX
// (the default target) an SSE2 loop that also folds the test into one mask per block (GCC 12
// does not vectorise that reduction, so the generic loop stores a flag per ship).
// Both do the same IEEE operations on the same values, so they agree with the scalar stepper bit
// for bit. With AVX (and so possibly FMA contraction) the generic loop is used, like the
// stepper's own expression, so both sides contract alike.
#pragma once

#include <sectan/detail/numeric.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#if !defined(SECTAN_FLEET_SSE2)
#if (defined(__SSE2__) || defined(_M_X64)) && !defined(__AVX__)
#define SECTAN_FLEET_SSE2 1
#else
#define SECTAN_FLEET_SSE2 0
#endif
#endif
#if SECTAN_FLEET_SSE2
#include <emmintrin.h>
#endif

#if defined(__GNUC__) || defined(__clang__) || defined(_MSC_VER)
#define SECTAN_RESTRICT __restrict
#else
#define SECTAN_RESTRICT
#endif
// Unrolls the short loops below (fewer loop instructions per ship).
#if defined(__GNUC__) || defined(__clang__)
#define SECTAN_UNROLL2 _Pragma("GCC unroll 2")
#define SECTAN_UNROLL4 _Pragma("GCC unroll 4")
#else
#define SECTAN_UNROLL2
#define SECTAN_UNROLL4
#endif

namespace sectan::detail {

/// Where a ship's step factors sit in a fleet block: field k of ship i at [k * Block + i]. The
/// switching levels are kept apart, in float (level_above, level_below).
enum fleet_field : int { ff_decay, ff_integral, ff_k_lower, ff_k_upper, ff_count };

/// Pass 1 compares with the switching levels rounded inward to float: 8 bytes a ship instead of 16
/// (at 10,000 ships pass 1 is bound by the bytes it reads from L2). A value between a level and
/// its float goes to the scalar path, which compares with the exact level: the fleet still does
/// what N steppers do. The lower level rounded up to a float (never below it; -inf stays -inf).
template <class T>
[[nodiscard]] inline float level_above(T x) noexcept {
    float f = static_cast<float>(x);
    if (T(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
}
/// The upper level rounded down to a float (never above it; +inf stays +inf).
template <class T>
[[nodiscard]] inline float level_below(T x) noexcept {
    float f = static_cast<float>(x);
    if (T(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    return f;
}

/// True when some flag among the first m is not +0 (the flags are 0 or 1).
template <class T>
[[nodiscard]] inline bool any_flagged(const T* SECTAN_RESTRICT flag, int m) noexcept {
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, float>) {
        using U = std::conditional_t<std::is_same_v<T, double>, std::uint64_t, std::uint32_t>;
        U acc = 0;
        SECTAN_UNROLL4
        for (int i = 0; i < m; ++i) acc |= std::bit_cast<U>(flag[i]); // vectorised OR
        return acc != 0;
    } else {
        for (int i = 0; i < m; ++i)
            if (flag[i] != T(0)) return true;
        return false;
    }
}

/// Pass 1 of a fleet step for m <= Block ships: both bounds of each ship moved by the constant-step
/// closed form y e + (F i0 + k) of tracker::try_constant_step (the outward rounding is folded into
/// k), with the factors of the cell both bounds move in, from lo/hi into next_lo/next_hi (the
/// values before the step stay where they are, for the ships the scalar path redoes).
/// flag[i] = 1 when ship i's lower end value is not above the lower level or its upper end value
/// not below the upper level (fleet_leaves). Since the lower value never exceeds the upper one
/// (rounding is monotone and k_lower < k_upper), passing implies the per-bound test of
/// try_constant_step. One loop without branches, which the compiler vectorises (GCC 12
/// vectorises the flag store and a separate OR, not an OR of the verdicts in this loop).
/// Factors gives factor k of ship i as x(k, i): fleet_per_ship or fleet_per_cell. Returns
/// whether any ship is flagged.
template <class T, int Block, bool Full, class Factors>
[[nodiscard]] inline bool fleet_fast_pass(int m, const T* SECTAN_RESTRICT force, const T* SECTAN_RESTRICT lo, const T* SECTAN_RESTRICT hi,
                                          const Factors x, T* SECTAN_RESTRICT next_lo, T* SECTAN_RESTRICT next_hi,
                                          T* SECTAN_RESTRICT flag) noexcept {
    if constexpr (Full) m = Block; // a constant trip count: vectorised even at -O2 (no epilogue)
    for (int i = 0; i < m; ++i) {
        const T e = x(ff_decay, i);
        const T p = force[i] * x(ff_integral, i);
        const T na = constant_step_end(lo[i], e, p, x(ff_k_lower, i));
        const T nb = constant_step_end(hi[i], e, p, x(ff_k_upper, i));
        next_lo[i] = na;
        next_hi[i] = nb;
        flag[i] = ((na > T(x.down(i))) & (nb < T(x.up(i)))) ? T(0) : T(1);
    }
    return any_flagged(flag, m);
}

/// Factors copied per ship: factor k of ship i of a block at p[k * Block + i], its levels at
/// lv[i] (down) and lv[Block + i] (up) (contiguous loads).
template <class T, int Block>
struct fleet_per_ship {
    const T* SECTAN_RESTRICT p;
    const float* SECTAN_RESTRICT lv;
    [[nodiscard]] T operator()(int k, int i) const noexcept { return p[k * Block + i]; }
    [[nodiscard]] float down(int i) const noexcept { return lv[i]; }
    [[nodiscard]] float up(int i) const noexcept { return lv[Block + i]; }
#if SECTAN_FLEET_SSE2
    [[nodiscard]] __m128d pair(int k, int i) const noexcept { return _mm_load_pd(p + k * Block + i); } // p is 16-byte aligned, i even
    [[nodiscard]] static __m128d floats(const float* f) noexcept {
        return _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(f))));
    }
    [[nodiscard]] __m128d down_pair(int i) const noexcept { return floats(lv + i); }
    [[nodiscard]] __m128d up_pair(int i) const noexcept { return floats(lv + Block + i); }
#endif
};
/// Factors shared by the ships of a cell: factor k of the cell in slot j at f[k][j]; ship i's slot
/// is slot[i] (loads gathered through the index; slot 0 sends the ship to the scalar path).
template <class T>
struct fleet_per_cell {
    const T* SECTAN_RESTRICT f[ff_count];
    const float* SECTAN_RESTRICT lv_down;
    const float* SECTAN_RESTRICT lv_up;
    const std::int32_t* SECTAN_RESTRICT slot;
    [[nodiscard]] T operator()(int k, int i) const noexcept { return f[k][slot[i]]; }
    [[nodiscard]] float down(int i) const noexcept { return lv_down[slot[i]]; }
    [[nodiscard]] float up(int i) const noexcept { return lv_up[slot[i]]; }
#if SECTAN_FLEET_SSE2
    [[nodiscard]] __m128d pair(int k, int i) const noexcept { return _mm_set_pd(f[k][slot[i + 1]], f[k][slot[i]]); }
    [[nodiscard]] __m128d down_pair(int i) const noexcept { return _mm_set_pd(lv_down[slot[i + 1]], lv_down[slot[i]]); }
    [[nodiscard]] __m128d up_pair(int i) const noexcept { return _mm_set_pd(lv_up[slot[i + 1]], lv_up[slot[i]]); }
#endif
};


/// Whether ship i's end values leave its pass-1 levels (the test of fleet_fast_pass).
template <class T, class Factors>
[[nodiscard]] inline bool fleet_leaves(const Factors& x, int i, T lo, T hi) noexcept {
    return !((lo > T(x.down(i))) & (hi < T(x.up(i))));
}

#if SECTAN_FLEET_SSE2
/// fleet_fast_pass for double, two ships per SSE2 operation: constant_step_end's operations in
/// the same order (mulpd/addpd are the IEEE products and sums of mulsd/addsd), the verdicts ANDed into one
/// mask instead of stored. Returns whether any ship leaves its levels (fleet_leaves finds which).
/// force, lo, hi, next_lo and next_hi must be 16-byte aligned (aligned loads fold into the
/// arithmetic: fewer instructions a ship; fleet checks and otherwise takes fleet_fast_pass).
template <int Block, bool Full, class Factors>
[[nodiscard]] inline bool fleet_fast_pass_sse2(int m, const double* SECTAN_RESTRICT force, const double* SECTAN_RESTRICT lo,
                                               const double* SECTAN_RESTRICT hi, const Factors x, double* SECTAN_RESTRICT next_lo,
                                               double* SECTAN_RESTRICT next_hi) noexcept {
    if constexpr (Full) m = Block;
    __m128d inside = _mm_castsi128_pd(_mm_set1_epi32(-1));
    int i = 0;
    SECTAN_UNROLL2
    for (; i + 2 <= m; i += 2) {
        const __m128d e = x.pair(ff_decay, i);
        const __m128d p = _mm_mul_pd(_mm_load_pd(force + i), x.pair(ff_integral, i));
        const __m128d na = _mm_add_pd(_mm_mul_pd(_mm_load_pd(lo + i), e), _mm_add_pd(p, x.pair(ff_k_lower, i)));
        const __m128d nb = _mm_add_pd(_mm_mul_pd(_mm_load_pd(hi + i), e), _mm_add_pd(p, x.pair(ff_k_upper, i)));
        _mm_store_pd(next_lo + i, na);
        _mm_store_pd(next_hi + i, nb);
        inside = _mm_and_pd(inside, _mm_and_pd(_mm_cmpgt_pd(na, x.down_pair(i)), _mm_cmplt_pd(nb, x.up_pair(i))));
    }
    bool leaving = _mm_movemask_pd(inside) != 3;
    for (; i < m; ++i) { // an odd last ship: the same arithmetic, one lane
        const double e = x(ff_decay, i);
        const double p = force[i] * x(ff_integral, i);
        next_lo[i] = constant_step_end(lo[i], e, p, x(ff_k_lower, i));
        next_hi[i] = constant_step_end(hi[i], e, p, x(ff_k_upper, i));
        leaving = leaving || fleet_leaves(x, i, next_lo[i], next_hi[i]);
    }
    return leaving;
}
#endif

} // namespace sectan::detail

#undef SECTAN_RESTRICT
#undef SECTAN_UNROLL2
#undef SECTAN_UNROLL4
