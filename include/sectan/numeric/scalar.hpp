// sectan::numeric: the scalar vocabulary every layer above uses (unit roundoff, infinity,
// elementary functions found by ADL, the plain value behind an autodiff jet).
//
// Layer 1 of the library (numeric -> models -> engine -> front ends -> backends -> ship ->
// diagnosis): this folder includes nothing of sectan's but error.hpp.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>

namespace sectan::numeric {

// Not constexpr: autodiff scalars (ceres::Jet) are not literal types.
template <class T>
inline const T unit_roundoff = std::numeric_limits<T>::epsilon();
template <class T>
inline const T infinity = std::numeric_limits<T>::infinity();

// Elementary functions found by ADL, so autodiff scalars use their own overloads.
template <class T>
[[nodiscard]] inline T abs_of(const T& x) {
    using std::abs;
    return abs(x);
}
template <class T>
[[nodiscard]] inline T floor_of(const T& x) {
    using std::floor;
    return floor(x);
}
template <class T>
[[nodiscard]] inline T ceil_of(const T& x) {
    using std::ceil;
    return ceil(x);
}
/// The plain number behind a scalar (the value part of an autodiff jet), for discrete decisions.
template <class T>
[[nodiscard]] inline auto scalar_part(const T& x) {
    if constexpr (std::is_arithmetic_v<T>)
        return x;
    else
        return scalar_part(x.a);
}

template <class T>
[[nodiscard]] inline bool is_finite(T x) noexcept {
    using std::isfinite;
    return isfinite(x);
}

} // namespace sectan::numeric

// The library's internals (sectan::detail) use the numeric vocabulary unqualified.
namespace sectan::detail {
using namespace sectan::numeric;
} // namespace sectan::detail
