// sectan::range: a closed enclosure [lo, hi], the interval type of every rigorous bound
// (ForcingModel::range_on returns one; the engine's crossing search and width certificate
// compute with them). Outward rounding is the caller's: widen() by a pad from rounding.hpp.
#pragma once

#include <algorithm>

namespace sectan {

/// A closed enclosure [lo, hi] of a set of values.
template <class T>
struct range {
    T lo;
    T hi;
    [[nodiscard]] constexpr bool contains(T x) const noexcept { return lo <= x && x <= hi; }
    [[nodiscard]] constexpr T width() const noexcept { return hi - lo; }
};

template <class T>
[[nodiscard]] constexpr range<T> operator+(range<T> a, range<T> b) noexcept {
    return {a.lo + b.lo, a.hi + b.hi};
}
template <class T>
[[nodiscard]] constexpr range<T> operator+(range<T> a, T b) noexcept {
    return {a.lo + b, a.hi + b};
}
template <class T>
[[nodiscard]] constexpr range<T> operator*(range<T> a, range<T> b) noexcept {
    const T p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
    return {std::min({p[0], p[1], p[2], p[3]}), std::max({p[0], p[1], p[2], p[3]})};
}
template <class T>
[[nodiscard]] constexpr range<T> operator*(T k, range<T> a) noexcept {
    return k >= T(0) ? range<T>{k * a.lo, k * a.hi} : range<T>{k * a.hi, k * a.lo};
}
template <class T>
[[nodiscard]] constexpr range<T> hull(range<T> a, range<T> b) noexcept {
    return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}
/// The common part of two enclosures of the same set (empty, lo > hi, only if one is wrong).
template <class T>
[[nodiscard]] constexpr range<T> intersect(range<T> a, range<T> b) noexcept {
    return {std::max(a.lo, b.lo), std::min(a.hi, b.hi)};
}
/// Widens an enclosure by `pad` on both sides (used to absorb rounding).
template <class T>
[[nodiscard]] constexpr range<T> widen(range<T> a, T pad) noexcept {
    return {a.lo - pad, a.hi + pad};
}

} // namespace sectan
