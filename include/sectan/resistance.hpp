// sectan: resistance models R(y) and the concept a user resistance must model.
//
// The Resistance concept and its optional members are listed in <sectan/concepts.hpp>; the laws
// here model it with most optional members (domain, split points, tangent points in closed form,
// R'' and its bounds) so the engine never needs a fallback for them.
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/numeric/rounding.hpp>
#include <sectan/error.hpp>

#include <cmath>
#include <concepts>
#include <initializer_list>
#include <limits>
#include <type_traits>
#include <vector>

namespace sectan {

namespace detail {
template <class T>
[[nodiscard]] inline bool is_integer(T x) {
    using std::floor;
    const auto v = scalar_part(x);
    return floor(v) == v;
}
template <class T>
[[nodiscard]] inline curvature curvature_of_sign(T s) {
    return s > T(0) ? curvature::convex : (s < T(0) ? curvature::concave : curvature::linear);
}
template <class T>
inline void require_finite(T x, const char* name) {
    if (!is_finite(x)) throw invalid_argument(message(name, " = ", x, " must be finite"));
}
/// y^l for y >= 0 or integer l: by multiplication for the exponents resistance laws use most
/// (one correctly rounded product, and many times cheaper than pow, which builds every cell);
/// pow otherwise, and always for autodiff scalars (a jet exponent needs pow's derivative in l).
template <class T>
[[nodiscard]] inline T power(T y, T l) {
    using std::pow;
    if constexpr (std::is_floating_point_v<T>) {
        if (l == T(2)) return y * y;
        if (l == T(1)) return y;
        if (l == T(0)) return T(1);
    }
    return pow(y, l);
}
/// Closed form of d l Y^(l-1) = a (the paper's (1.7) with the d it omits): Y in [lo, hi], or -Y
/// when `mirrored` (R' even in y), else NaN so the engine falls back to its root finder.
template <class T>
[[nodiscard]] inline T power_tangent_point(T d, T l, T a, T lo, T hi, bool mirrored) {
    const T q = a / (l * d);
    if (q > T(0)) {
        const T y = power(q, T(1) / (l - T(1)));
        if (lo <= y && y <= hi) return y;
        if (mirrored && lo <= -y && -y <= hi) return -y;
    }
    return std::numeric_limits<T>::quiet_NaN();
}
/// max(|lo|^q, |hi|^q) on an interval that does not straddle 0 (|y|^q is monotone there), and
/// on one that does, max(|lo|, |hi|)^q for q >= 0 (+inf for q < 0: unbounded at 0).
template <class T>
[[nodiscard]] inline T abs_power_max(T lo, T hi, T q) {
    using std::pow;
    if (q == T(0)) return T(1);
    const T a = abs_of(lo), b = abs_of(hi);
    if (lo < T(0) && hi > T(0)) return q > T(0) ? pow(std::max(a, b), q) : infinity<T>;
    return std::max(pow(a, q), pow(b, q)); // pow(0, q < 0) = +inf
}
/// |d l (l-1) (l-2)| max |y|^(l-3): the bound on |R'''| of d y^l, outward by [derivative-bound].
template <class T>
[[nodiscard]] inline T power_third_bound(T d, T l, T lo, T hi) {
    const T k = abs_of(d * l * (l - T(1)) * (l - T(2)));
    if (k == T(0)) return T(0);
    return k * abs_power_max(lo, hi, l - T(3)) * (T(1) + numeric::rounding::derivative_bound<T>);
}
} // namespace detail

/// R(y) = d * y^l. Any real l other than 0 and 1, d != 0. For integer l > 0 it is defined for
/// every y; otherwise for y >= 0 only (use signed_power_law for a ship going astern). On y > 0 it
/// is convex when d*l*(l-1) > 0 and concave when d*l*(l-1) < 0.
template <class T = double>
struct power_law {
    T d;
    T l;

    [[nodiscard]] T value(T y) const { return d * detail::power(y, l); }
    [[nodiscard]] T derivative(T y) const { return d * l * detail::power(y, l - T(1)); }
    [[nodiscard]] T second_derivative(T y) const { return d * l * (l - T(1)) * detail::power(y, l - T(2)); }
    [[nodiscard]] bool whole_line() const { return l > T(0) && detail::is_integer(l); }
    [[nodiscard]] T domain_min() const { return whole_line() ? -detail::infinity<T> : T(0); }

    [[nodiscard]] curvature curvature_on(T lo, T hi) const {
        const T s = d * l * (l - T(1));
        if (lo >= T(0)) return detail::curvature_of_sign(s);
        if (!whole_line()) return curvature::mixed; // outside the domain: never certify
        using std::fmod;
        const bool even = fmod(detail::scalar_part(l), 2.0) == 0.0;
        if (hi <= T(0)) return detail::curvature_of_sign(even ? s : -s);
        return even ? detail::curvature_of_sign(s) : curvature::mixed;
    }
    [[nodiscard]] std::vector<T> split_points() const {
        using std::fmod;
        if (whole_line() && fmod(detail::scalar_part(l), 2.0) != 0.0 && l > T(2)) return {T(0)};
        return {};
    }
    /// Closed form of R'(Y) = a: Y = (a / (l d))^(1/(l-1)).
    [[nodiscard]] T tangent_point(T a, T lo, T hi) const { return detail::power_tangent_point(d, l, a, lo, hi, whole_line()); }
    /// max |R'''| on [lo, hi] (the Riccati order): 0 for l = 2, +inf at 0 for l < 3 and outside the domain.
    [[nodiscard]] T third_derivative_bound(T lo, T hi) const {
        if (lo < T(0) && !whole_line()) return detail::infinity<T>;
        return detail::power_third_bound(d, l, lo, hi);
    }
    void validate() const {
        detail::require_finite(d, "power_law.d");
        detail::require_finite(l, "power_law.l");
        if (d == T(0)) throw invalid_argument("power_law.d = 0: the resistance coefficient must be non-zero");
        if (l == T(0) || l == T(1))
            throw invalid_argument(detail::message("power_law.l = ", l,
                                                   ": the exponent must not be 0 or 1 (the resistance would be linear)"));
    }
};
template <class T>
power_law(T, T) -> power_law<T>;

/// R(y) = d * |y|^l * sign(y): a resistance that opposes motion astern too. Convex for y > 0 and
/// concave for y < 0 (when d*l*(l-1) > 0): the engine splits at 0. l > 0, l != 1, d != 0.
template <class T = double>
struct signed_power_law {
    T d;
    T l;

    [[nodiscard]] T value(T y) const {
        using std::copysign;
        return d * copysign(detail::power(detail::abs_of(y), l), y);
    }
    [[nodiscard]] T derivative(T y) const { return d * l * detail::power(detail::abs_of(y), l - T(1)); }
    [[nodiscard]] T second_derivative(T y) const {
        using std::copysign;
        return copysign(d * l * (l - T(1)) * detail::power(detail::abs_of(y), l - T(2)), y);
    }
    [[nodiscard]] curvature curvature_on(T lo, T hi) const {
        const T s = d * l * (l - T(1));
        if (lo >= T(0)) return detail::curvature_of_sign(s);
        if (hi <= T(0)) return detail::curvature_of_sign(-s);
        return curvature::mixed;
    }
    [[nodiscard]] std::vector<T> split_points() const { return {T(0)}; }
    [[nodiscard]] T tangent_point(T a, T lo, T hi) const { return detail::power_tangent_point(d, l, a, lo, hi, true); }
    /// max |R'''| on [lo, hi] (the Riccati order). Across 0 R is smooth only for odd integer l
    /// (d y^l); otherwise R'' jumps (l = 2) or R''' is unbounded there: +inf.
    [[nodiscard]] T third_derivative_bound(T lo, T hi) const {
        using std::fmod;
        if (lo < T(0) && hi > T(0) && !(detail::is_integer(l) && fmod(detail::scalar_part(l), 2.0) == 1.0)) return detail::infinity<T>;
        return detail::power_third_bound(d, l, lo, hi);
    }
    void validate() const {
        detail::require_finite(d, "signed_power_law.d");
        detail::require_finite(l, "signed_power_law.l");
        if (d == T(0)) throw invalid_argument("signed_power_law.d = 0: the resistance coefficient must be non-zero");
        if (!(l > T(0)) || l == T(1))
            throw invalid_argument(detail::message("signed_power_law.l = ", l, ": the exponent must be > 0 and not 1"));
    }
};
template <class T>
signed_power_law(T, T) -> signed_power_law<T>;

/// One term c * y^p of a power_sum.
template <class T = double>
struct power_term {
    T c;
    T p;
};

/// R(y) = sum_i c_i * y^p_i, e.g. c1*y + c2*y^2 + c4*y^4. Defined for every y when all p_i are
/// non-negative integers, otherwise for y >= 0. Curvature is decided by a rigorous enclosure of
/// R'' on the interval; inflection points (found once, at construction) become edges.
template <class T = double>
class power_sum {
public:
    power_sum(std::initializer_list<power_term<T>> terms) : terms_(terms) { find_inflections(); }
    explicit power_sum(std::vector<power_term<T>> terms) : terms_(std::move(terms)) { find_inflections(); }

    [[nodiscard]] const std::vector<power_term<T>>& terms() const noexcept { return terms_; }

    [[nodiscard]] T value(T y) const {
        using std::pow;
        T s = T(0);
        for (const auto& t : terms_) s += t.c * pow(y, t.p);
        return s;
    }
    [[nodiscard]] T derivative(T y) const {
        using std::pow;
        T s = T(0);
        for (const auto& t : terms_)
            if (t.p != T(0)) s += t.c * t.p * pow(y, t.p - T(1));
        return s;
    }
    [[nodiscard]] T second_derivative(T y) const {
        using std::pow;
        T s = T(0);
        for (const auto& t : terms_)
            if (t.p != T(0) && t.p != T(1)) s += t.c * t.p * (t.p - T(1)) * pow(y, t.p - T(2));
        return s;
    }
    [[nodiscard]] bool whole_line() const {
        for (const auto& t : terms_)
            if (!(t.p >= T(0) && detail::is_integer(t.p))) return false;
        return true;
    }
    [[nodiscard]] T domain_min() const { return whole_line() ? -detail::infinity<T> : T(0); }

    [[nodiscard]] curvature curvature_on(T lo, T hi) const {
        // On y >= 0, y^(-q_min) R''(y) has the sign of R'' and no infinite term at 0 (terms
        // with y^-0.5 and y^-1.5 would otherwise enclose R'' near 0 as [-inf, inf]).
        const auto r = lo >= T(0) ? scaled_second_derivative_range(lo, hi) : second_derivative_range(lo, hi);
        if (r.lo == T(0) && r.hi == T(0)) return curvature::linear;
        if (r.lo >= T(0)) return curvature::convex;
        if (r.hi <= T(0)) return curvature::concave;
        // An interval that ends at an inflection point (an edge found to the last ulp) has an
        // enclosure reaching past 0 only by its rounding pad: R'' has one sign there, but for a
        // sliver of a few ulps of y whose effect is far below any rounding of the bracket.
        const T slack = numeric::rounding::curvature_slack<T>(terms_.size()) * max_term(lo, hi);
        if (r.hi <= slack && r.lo < -slack * T(1e3)) return curvature::concave;
        if (r.lo >= -slack && r.hi > slack * T(1e3)) return curvature::convex;
        return curvature::mixed;
    }
    [[nodiscard]] T second_derivative_bound(T lo, T hi) const {
        using std::abs;
        const auto r = second_derivative_range(lo, hi);
        return std::max(abs(r.lo), abs(r.hi));
    }
    [[nodiscard]] std::vector<T> split_points() const { return inflections_; }
    /// max |R'''| on [lo, hi] (the Riccati order): the sum of each term's bound; +inf for a
    /// non-integer power on y < 0 or a power below 3 at 0.
    [[nodiscard]] T third_derivative_bound(T lo, T hi) const {
        T s = T(0);
        for (const auto& t : terms_) {
            if (t.c == T(0) || t.p == T(0) || t.p == T(1) || t.p == T(2)) continue;
            if (lo < T(0) && !detail::is_integer(t.p)) return detail::infinity<T>;
            s += detail::power_third_bound(t.c, t.p, lo, hi);
        }
        return s * (T(1) + numeric::rounding::power_sum<T>(terms_.size()));
    }

    void validate() const {
        if (terms_.empty()) throw invalid_argument("power_sum has no terms");
        for (std::size_t i = 0; i < terms_.size(); ++i) {
            if (!detail::is_finite(terms_[i].c) || !detail::is_finite(terms_[i].p))
                throw invalid_argument(detail::message("power_sum term ", i, ": c = ", terms_[i].c, ", p = ",
                                                       terms_[i].p, " must be finite"));
        }
    }

private:
    /// Enclosure of y^(-q_min) R''(y) on [lo, hi], lo >= 0, q_min the smallest exponent of R''.
    [[nodiscard]] range<T> scaled_second_derivative_range(T lo, T hi) const {
        using std::pow;
        T qmin = T(0);
        for (const auto& t : terms_)
            if (t.p != T(0) && t.p != T(1) && t.c != T(0)) qmin = std::min(qmin, t.p - T(2));
        if (qmin == T(0)) return second_derivative_range(lo, hi);
        range<T> sum{T(0), T(0)};
        T mag = T(0);
        for (const auto& t : terms_) {
            if (t.p == T(0) || t.p == T(1) || t.c == T(0)) continue;
            const T k = t.c * t.p * (t.p - T(1));
            const T q = t.p - T(2) - qmin; // >= 0: monotone and finite on [lo, hi]
            const T a = q == T(0) ? T(1) : pow(lo, q), b = q == T(0) ? T(1) : pow(hi, q);
            const range<T> term = k * range<T>{std::min(a, b), std::max(a, b)};
            sum = sum + term;
            mag = std::max({mag, detail::abs_of(term.lo), detail::abs_of(term.hi)});
        }
        if (!detail::is_finite(sum.lo) || !detail::is_finite(sum.hi)) return {-detail::infinity<T>, detail::infinity<T>};
        const T pad = numeric::rounding::power_sum<T>(terms_.size()) * mag;
        return {sum.lo == T(0) ? T(0) : sum.lo - pad, sum.hi == T(0) ? T(0) : sum.hi + pad};
    }

    // The largest finite |term of R''| at the ends of [lo, hi] (the scale of its rounding).
    [[nodiscard]] T max_term(T lo, T hi) const {
        using std::pow;
        T m = T(0);
        for (const auto& t : terms_) {
            if (t.p == T(0) || t.p == T(1)) continue;
            for (T y : {lo, hi}) {
                const T v = detail::abs_of(t.c * t.p * (t.p - T(1)) * pow(y, t.p - T(2)));
                if (detail::is_finite(v)) m = std::max(m, v);
            }
        }
        return m;
    }

    // Rigorous enclosure of R'' on [lo, hi]: each term k*y^q is monotone on a half-line, so its
    // range is spanned by the end points (and 0 when an integer power straddles 0).
    [[nodiscard]] range<T> second_derivative_range(T lo, T hi) const {
        using std::pow;
        range<T> sum{T(0), T(0)};
        T mag = T(0); // largest finite end, for the rounding pad
        for (const auto& t : terms_) {
            if (t.p == T(0) || t.p == T(1) || t.c == T(0)) continue;
            const T k = t.c * t.p * (t.p - T(1));
            const T q = t.p - T(2);
            range<T> m;
            if (q == T(0)) {
                m = {T(1), T(1)};
            } else {
                const T a = pow(lo, q), b = pow(hi, q); // y^q with q < 0 is +inf at 0: keep it, it has a sign
                m = {std::min(a, b), std::max(a, b)};
                if (lo < T(0) && hi > T(0)) m = hull(m, range<T>{T(0), T(0)});
            }
            if (!(m.lo == m.lo) || !(m.hi == m.hi)) return {-detail::infinity<T>, detail::infinity<T>}; // NaN: unknown
            const range<T> term = k * m;
            sum = sum + term;
            if (!(sum.lo == sum.lo) || !(sum.hi == sum.hi)) return {-detail::infinity<T>, detail::infinity<T>};
            for (T v : {term.lo, term.hi})
                if (detail::is_finite(v)) mag = std::max(mag, detail::abs_of(v));
        }
        const T pad = numeric::rounding::power_sum<T>(terms_.size()) * mag;
        return {sum.lo == T(0) ? T(0) : sum.lo - pad, sum.hi == T(0) ? T(0) : sum.hi + pad};
    }

    // Sign changes of R'' on a log-spaced scan, refined by bisection. Missing one is safe (the
    // enclosure then reports "mixed" and the engine uses the second-derivative bound).
    void find_inflections() {
        const bool neg = whole_line();
        auto scan = [&](T sgn) {
            T prev_y = sgn * T(1e-9);
            T prev = second_derivative(prev_y);
            for (int i = 1; i <= 600; ++i) {
                using std::pow;
                const T y = sgn * pow(T(10), T(-9) + T(i) * T(0.03));
                const T v = second_derivative(y);
                if ((prev < T(0) && v > T(0)) || (prev > T(0) && v < T(0))) {
                    T a = prev_y, b = y;
                    for (int k = 0; k < 200 && a != b; ++k) {
                        const T m = (a + b) / T(2);
                        if (m == a || m == b) break;
                        ((second_derivative(m) < T(0)) == (prev < T(0)) ? a : b) = m;
                    }
                    inflections_.push_back((a + b) / T(2));
                }
                prev = v;
                prev_y = y;
            }
        };
        scan(T(1));
        if (neg) {
            scan(T(-1));
            const T l = second_derivative(T(-1e-9)), r = second_derivative(T(1e-9));
            if ((l < T(0)) != (r < T(0)) && l != T(0) && r != T(0)) inflections_.push_back(T(0));
        }
        std::sort(inflections_.begin(), inflections_.end());
    }

    std::vector<power_term<T>> terms_;
    std::vector<T> inflections_;
};


} // namespace sectan
