// sectan::detail: pass 1 of a fleet step (sectan::fleet), the loop that moves every ship whose two
// bounds stay in their cell: the constant-step closed form y e + (F i0 + k) of
// tracker::try_constant_step for both bounds, in place, and the test whether either bound left
// the cell's switching levels. A generic loop the compiler vectorises (it stores a flag per ship),
// and for double on x86-64 without AVX (the default target) an SSE2 loop that tests each pair of
// ships with one predictable branch instead. Also the check that every forcing is finite, which
// runs before pass 1 moves any ship.
// All do the same IEEE operations on the same values as the scalar stepper (constant_step_end,
// with explicit fused multiply-adds where the target has them), so they agree with it bit for
// bit.
#pragma once

#include <sectan/numeric/kernels.hpp>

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

#if SECTAN_FLEET_SSE2
/// all_finite for double: four SSE2 accumulators of x * 0 (GCC 12 does not vectorise the generic
/// lanes at -O2).
[[nodiscard]] inline bool all_finite_sse2(const double* f, int n) noexcept {
    const __m128d zero = _mm_setzero_pd();
    __m128d acc[4] = {zero, zero, zero, zero};
    int i = 0;
    for (; i + 8 <= n; i += 8)
        for (int j = 0; j < 4; ++j) acc[j] = _mm_add_pd(acc[j], _mm_mul_pd(_mm_loadu_pd(f + i + 2 * j), zero));
    double rest = 0.0;
    for (; i < n; ++i) rest += f[i] * 0.0;
    const __m128d sum = _mm_add_pd(_mm_add_pd(acc[0], acc[1]), _mm_add_pd(acc[2], _mm_add_sd(acc[3], _mm_set_sd(rest))));
    return _mm_movemask_pd(_mm_cmpeq_pd(sum, zero)) == 3;
}
#endif

/// Whether every one of the n values is finite: x * 0 is 0 for a finite x and NaN otherwise, summed
/// in eight independent lanes (no reassociation needed, so the compiler vectorises it).
template <class T>
[[nodiscard]] inline bool all_finite(const T* f, int n) noexcept {
#if SECTAN_FLEET_SSE2
    if constexpr (std::is_same_v<T, double>) return all_finite_sse2(f, n);
#endif
    T acc[8] = {};
    int i = 0;
    for (; i + 8 <= n; i += 8)
        for (int j = 0; j < 8; ++j) acc[j] += f[i + j] * T(0);
    for (; i < n; ++i) acc[0] += f[i] * T(0);
    T sum = T(0);
    for (const T a : acc) sum += a;
    return sum == T(0);
}

/// Pass 1 of a fleet step for m <= Block ships: both bounds of each ship moved in place by the
/// constant-step closed form y e + (F i0 + k) of tracker::try_constant_step (the outward rounding
/// is folded into k), with the factors of the cell both bounds move in. flag[i] = 1 when ship i's
/// lower end value is not above the lower level or its upper end value not below the upper level
/// (fleet_leaves); such a ship keeps its values before the step, for the scalar path. Since the
/// lower value never exceeds the upper one (rounding is monotone and k_lower < k_upper), passing
/// implies the per-bound test of try_constant_step. One loop without branches, which the
/// compiler vectorises (GCC 12 vectorises the flag store and a separate OR, not an OR of the
/// verdicts in this loop). Factors gives factor k of ship i as x(k, i): fleet_per_ship or
/// fleet_per_cell. Returns whether any ship is flagged. force is not restrict: it may be the
/// fleet's own lo or hi (each value is read before the same index is written).
template <class T, int Block, bool Full, class Factors>
[[nodiscard]] inline bool fleet_fast_pass(int m, const T* force, T* SECTAN_RESTRICT lo, T* SECTAN_RESTRICT hi, const Factors x,
                                          T* SECTAN_RESTRICT flag) noexcept {
    if constexpr (Full) m = Block; // a constant trip count: vectorised even at -O2 (no epilogue)
    for (int i = 0; i < m; ++i) {
        const T a = lo[i], b = hi[i];
        const T e = x(ff_decay, i), f = force[i], i0 = x(ff_integral, i);
        const T na = constant_step_end(a, e, f, i0, x(ff_k_lower, i));
        const T nb = constant_step_end(b, e, f, i0, x(ff_k_upper, i));
        const bool inside = (na > T(x.down(i))) & (nb < T(x.up(i)));
        lo[i] = inside ? na : a;
        hi[i] = inside ? nb : b;
        flag[i] = inside ? T(0) : T(1);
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
/// the same order (without AVX there is no FMA, so multiply_add is a product and a sum; mulpd and
/// addpd are the IEEE products and sums of mulsd/addsd). The verdict of
/// each pair is one predictable branch: a ship that leaves its levels gets its values before
/// the step back (still in registers) and is passed to leave(i). force, lo and hi must be
/// 16-byte aligned (aligned loads fold into the arithmetic: fewer instructions a ship; fleet
/// checks and otherwise takes fleet_fast_pass).
template <int Block, bool Full, class Factors, class Leave>
inline void fleet_fast_pass_sse2(int m, const double* force, double* SECTAN_RESTRICT lo, double* SECTAN_RESTRICT hi, const Factors x,
                                 Leave leave) noexcept {
    if constexpr (Full) m = Block;
    int i = 0;
    SECTAN_UNROLL2
    for (; i + 2 <= m; i += 2) {
        const __m128d a = _mm_load_pd(lo + i), b = _mm_load_pd(hi + i);
        const __m128d e = x.pair(ff_decay, i);
        const __m128d p = _mm_mul_pd(_mm_load_pd(force + i), x.pair(ff_integral, i));
        const __m128d na = _mm_add_pd(_mm_mul_pd(a, e), _mm_add_pd(p, x.pair(ff_k_lower, i)));
        const __m128d nb = _mm_add_pd(_mm_mul_pd(b, e), _mm_add_pd(p, x.pair(ff_k_upper, i)));
        _mm_store_pd(lo + i, na);
        _mm_store_pd(hi + i, nb);
        const int inside = _mm_movemask_pd(_mm_and_pd(_mm_cmpgt_pd(na, x.down_pair(i)), _mm_cmplt_pd(nb, x.up_pair(i))));
        if (inside != 3) [[unlikely]] {
            if (!(inside & 1)) {
                _mm_storel_pd(lo + i, a);
                _mm_storel_pd(hi + i, b);
                leave(i);
            }
            if (!(inside & 2)) {
                _mm_storeh_pd(lo + i + 1, a);
                _mm_storeh_pd(hi + i + 1, b);
                leave(i + 1);
            }
        }
    }
    for (; i < m; ++i) { // an odd last ship: the same arithmetic, one lane
        const double a = lo[i], b = hi[i];
        const double e = x(ff_decay, i), f = force[i], i0 = x(ff_integral, i);
        const double na = constant_step_end(a, e, f, i0, x(ff_k_lower, i));
        const double nb = constant_step_end(b, e, f, i0, x(ff_k_upper, i));
        if (fleet_leaves(x, i, na, nb)) {
            leave(i);
        } else {
            lo[i] = na;
            hi[i] = nb;
        }
    }
}
#endif

} // namespace sectan::detail

#undef SECTAN_RESTRICT
#undef SECTAN_UNROLL2
#undef SECTAN_UNROLL4
