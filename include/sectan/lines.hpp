// sectan: the secant and tangent of a resistance on an interval, and the bracket they form.
//
// On [lo, hi] the secant a*y + b passes through (lo, R(lo)) and (hi, R(hi)); the tangent
// a*y + B is parallel to it and touches R at Y_s where R'(Y_s) = a (mean value theorem: Y_s lies
// inside the interval). For convex R the secant lies above R on the interval and the tangent below
// it everywhere; for concave R the roles swap. The line above R drives the LOWER bound of the
// solution of y' + R(y) = F(t) (more resistance, less speed), the line below R the UPPER bound.
#pragma once

#include <sectan/numeric/roots.hpp>
#include <sectan/error.hpp>
#include <sectan/resistance.hpp>

#include <cmath>

namespace sectan {

/// Which side of the bracket.
enum class bound { lower, upper };

/// A straight line slope*y + intercept.
template <class T = double>
struct line {
    T slope;
    T intercept;
    [[nodiscard]] constexpr T operator()(T y) const noexcept { return slope * y + intercept; }
};

namespace detail {
/// Y in [lo, hi] with R'(Y) = a: the resistance's closed form when it has one, otherwise a
/// bracketing root finder on R' - a (R' is monotone on an interval of definite curvature).
template <class T, class R>
[[nodiscard]] T find_tangent_point(const R& r, T a, T lo, T hi, bool nearest_end_ok = false) {
    if constexpr (requires { r.tangent_point(a, lo, hi); }) {
        const T y = T(r.tangent_point(a, lo, hi));
        if (is_finite(y) && lo <= y && y <= hi) return y;
    }
    auto g = [&](T y) { return T(r.derivative(y)) - a; };
    const T glo = g(lo), ghi = g(hi);
    if (!is_finite(glo) || !is_finite(ghi) || (glo > T(0)) == (ghi > T(0))) {
        if (glo == T(0)) return lo;
        if (ghi == T(0)) return hi;
        if (!is_finite(glo) && is_finite(ghi)) return bracketed_root(g, lo + (hi - lo) * T(1e-12), g(lo + (hi - lo) * T(1e-12)), hi, ghi, T(0));
        if (!is_finite(ghi) && is_finite(glo)) return bracketed_root(g, lo, glo, hi - (hi - lo) * T(1e-12), g(hi - (hi - lo) * T(1e-12)), T(0));
        // On a narrow interval of certified curvature the rounded secant slope can fall just
        // outside [R'(lo), R'(hi)]. A caller that needs only *some* point (a supporting line of a
        // convex function is valid from any point) takes the end where R' is nearest a.
        if (nearest_end_ok && is_finite(glo) && is_finite(ghi)) return abs_of(glo) <= abs_of(ghi) ? lo : hi;
        throw curvature_error(message("cannot find the tangent point on [", lo, ", ", hi, "]: R'(y) - a has the same sign (",
                                      glo, ", ", ghi, ") at both ends; the curvature there is not definite"));
    }
    return bracketed_root(g, lo, glo, hi, ghi, T(0));
}
} // namespace detail

/// The secant of R on [lo, hi]: (2.3) Sc = 5y - 4 for y^2 on [1, 4].
template <class T = double>
class secant : public line<T> {
public:
    template <Resistance<T> R>
    secant(const R& r, T lo, T hi) : line<T>{T(0), T(0)}, lo_(lo), hi_(hi) {
        if (!(lo < hi)) throw invalid_argument(detail::message("secant interval [", lo, ", ", hi, "] must have lo < hi"));
        const T rlo = T(r.value(lo)), rhi = T(r.value(hi));
        this->slope = (rhi - rlo) / (hi - lo);
        // Evaluate the intercept from the end nearer 0 (less cancellation).
        using std::abs;
        this->intercept = abs(lo) <= abs(hi) ? rlo - this->slope * lo : rhi - this->slope * hi;
    }
    [[nodiscard]] T lo() const noexcept { return lo_; }
    [[nodiscard]] T hi() const noexcept { return hi_; }

private:
    T lo_, hi_;
};

/// The tangent of R parallel to its secant on [lo, hi]: (2.4) St = 5Y - 6.25 for y^2 on [1, 4],
/// touching at point() = 2.5.
template <class T = double>
class tangent : public line<T> {
public:
    template <Resistance<T> R>
    tangent(const R& r, T lo, T hi) : tangent(r, secant<T>(r, lo, hi).slope, lo, hi) {}

    /// The tangent with the given slope, touching R inside [lo, hi].
    template <Resistance<T> R>
    tangent(const R& r, T slope, T lo, T hi) : line<T>{slope, T(0)} {
        point_ = detail::find_tangent_point(r, slope, lo, hi);
        this->intercept = T(r.value(point_)) - slope * point_;
    }
    [[nodiscard]] T point() const noexcept { return point_; }

private:
    T point_{};
};

/// Secant and tangent of R on one interval, and which of them bounds R from above there.
template <class T = double>
class bracket {
public:
    template <Resistance<T> R>
    bracket(const R& r, T lo, T hi) : secant_(r, lo, hi), tangent_(r, secant_.slope, lo, hi), curvature_(r.curvature_on(lo, hi)) {
        if (curvature_ == curvature::mixed)
            throw curvature_error(detail::message("the curvature of R on [", lo, ", ", hi,
                                                  "] changes sign: split the interval at the inflection point"));
    }
    [[nodiscard]] const secant<T>& secant_line() const noexcept { return secant_; }
    [[nodiscard]] const tangent<T>& tangent_line() const noexcept { return tangent_; }
    [[nodiscard]] sectan::curvature curvature() const noexcept { return curvature_; }
    /// True when the secant lies above R on the interval (convex R).
    [[nodiscard]] bool secant_is_above() const noexcept { return curvature_ != sectan::curvature::concave; }
    /// The line above R on the interval (R <= line there).
    [[nodiscard]] line<T> line_above() const noexcept { return secant_is_above() ? line<T>(secant_) : line<T>(tangent_); }
    /// The line below R on the interval.
    [[nodiscard]] line<T> line_below() const noexcept { return secant_is_above() ? line<T>(tangent_) : line<T>(secant_); }
    /// The line that drives the given bound of the solution (the lower bound uses the line above R).
    [[nodiscard]] line<T> line_for(bound b) const noexcept { return b == bound::lower ? line_above() : line_below(); }
    /// The a-priori width (b - B) / a: the limit of Y - y when both start together inside the
    /// interval and stay there (the paper's (1.17) as t -> infinity).
    [[nodiscard]] T width() const noexcept {
        using std::abs;
        return abs(secant_.intercept - tangent_.intercept) / abs(secant_.slope);
    }

private:
    secant<T> secant_;
    tangent<T> tangent_;
    sectan::curvature curvature_;
};

} // namespace sectan
