// sectan: the partition's local linear models, and their Takagi-Sugeno fuzzy blend.
//
//   auto sol = sectan::solve(r, f, t0, y0, t_end, o);
//   auto bands = sectan::local_models(sol);        // per speed band: a, secant b, tangent B, width
//   sectan::takagi_sugeno ts(bands);               // triangular memberships at the band centres
//   double g = ts.resistance(y);                   // sum_k mu_k(y) (a_k y + (b_k + B_k) / 2)
//   std::string doc = ts.to_json();                // schema "sectan.takagi_sugeno/1"
//
// On band k = [lo_k, hi_k] the engine replaced R by two parallel lines of slope a_k: the secant
// a_k y + b_k and the tangent a_k y + B_k. For convex R the secant lies above R (it drives the
// lower bound) and the tangent below (the upper bound); for concave R the roles swap. `above` and
// `below` are the intercepts of the line above and below R, whatever the curvature, so
// a y + below <= R(y) <= a y + above on the band. The strip width (above - below) / a is the gap
// the bracket tends to under constant forcing inside the band (with a = 0, linear R, it is 0).
//
// The fuzzy model: memberships mu_k are triangles with the peak at band k's centre c_k and the
// feet at the neighbouring centres c_{k-1}, c_{k+1}; the first and last are shoulders (1 below
// c_0, 1 above c_{n-1}), so the mu_k sum to 1 everywhere. Rule k's consequent is the band's mid
// line a_k y + (above_k + below_k) / 2. When the blend G(y) lies between the band-wise lines,
//   a_k y + below_k <= G(y) <= a_k y + above_k   for y in band k, on the speeds the motion visits,
// the comparison theorem puts the speed of z' = F - G(z), z(t0) = y0 inside [lower(t), upper(t)].
// This blend does not meet that condition: between a band's centre and its edge it mixes in the
// neighbour's line, which departs from R by about R'' h^2 / 2 there while the strip is R'' h^2 / 8
// high, so G leaves the strip inside every half band (containment() returns the largest excess
// eps). The theory then bounds z by the bracket widened by eps / a (docs/python.md, "Local models";
// python/tests/test_local_models.py checks that bound).
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/error.hpp>
#include <sectan/solution.hpp>

#include <algorithm>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace sectan {

/// One speed band of the partition with its two lines (see the top of this file).
template <class T = double>
struct local_model {
    T lo;      ///< the band [lo, hi] of y
    T hi;
    T a;       ///< the common slope of both lines
    T secant;  ///< b: intercept of the secant through (lo, R(lo)) and (hi, R(hi)) (engine-padded)
    T tangent; ///< B: intercept of the parallel tangent
    T above;   ///< intercept of the line above R on the band (secant when convex, tangent when concave)
    T below;   ///< intercept of the line below R on the band
    T width;   ///< strip width (above - below) / a (0 when a = 0)
    curvature kind;
};

/// The local models of every band a solve created, in increasing y.
template <class T, class F>
[[nodiscard]] std::vector<local_model<T>> local_models(const solution<T, F>& sol) {
    std::vector<local_model<T>> out;
    out.reserve(sol.intervals().size());
    for (const auto& c : sol.intervals()) {
        const bool concave = c.kind == curvature::concave;
        const T w = c.slope != T(0) ? (c.intercept_above - c.intercept_below) / c.slope : T(0);
        out.push_back({c.lo, c.hi, c.slope, concave ? c.intercept_below : c.intercept_above,
                       concave ? c.intercept_above : c.intercept_below, c.intercept_above, c.intercept_below, w, c.kind});
    }
    return out;
}

/// The Takagi-Sugeno blend of local models (triangular memberships at the band centres).
template <class T = double>
class takagi_sugeno {
public:
    explicit takagi_sugeno(std::vector<local_model<T>> bands) : bands_(std::move(bands)) {
        if (bands_.empty()) throw invalid_argument("takagi_sugeno: no bands");
        for (const auto& b : bands_) centres_.push_back((b.lo + b.hi) / T(2));
    }
    [[nodiscard]] const std::vector<local_model<T>>& bands() const noexcept { return bands_; }
    [[nodiscard]] const std::vector<T>& centres() const noexcept { return centres_; }

    /// mu_k(y): the triangle at centre k with feet at the neighbouring centres (shoulders at the ends).
    [[nodiscard]] T membership(std::size_t k, T y) const {
        const std::size_t n = centres_.size();
        const T c = centres_[k];
        if (y <= c) {
            if (k == 0) return T(1);
            const T p = centres_[k - 1];
            return y <= p ? T(0) : (y - p) / (c - p);
        }
        if (k + 1 == n) return T(1);
        const T q = centres_[k + 1];
        return y >= q ? T(0) : (q - y) / (q - c);
    }
    /// The consequent of rule k at y: its mid line a_k y + (above_k + below_k) / 2.
    [[nodiscard]] T rule(std::size_t k, T y) const {
        const auto& b = bands_[k];
        return b.a * y + (b.above + b.below) / T(2);
    }
    /// G(y) = sum_k mu_k(y) rule_k(y): at most two rules are active at any y.
    [[nodiscard]] T resistance(T y) const {
        const auto it = std::upper_bound(centres_.begin(), centres_.end(), y);
        if (it == centres_.begin()) return rule(0, y);
        const auto k = static_cast<std::size_t>(it - centres_.begin()) - 1;
        if (k + 1 == centres_.size()) return rule(k, y);
        const T m = membership(k, y);
        return m * rule(k, y) + (T(1) - m) * rule(k + 1, y);
    }
    /// The band holding y (the first or last when y is outside them all).
    [[nodiscard]] std::size_t band_of(T y) const {
        const auto it = std::upper_bound(bands_.begin(), bands_.end(), y, [](T v, const local_model<T>& b) { return v < b.hi; });
        return std::min(static_cast<std::size_t>(it - bands_.begin()), bands_.size() - 1);
    }
    /// How far G leaves the band-wise strip at y: max(below line - G, G - above line), <= 0 inside.
    [[nodiscard]] T excess(T y) const {
        const auto& b = bands_[band_of(y)];
        const T g = resistance(y);
        return std::max(b.a * y + b.below - g, g - (b.a * y + b.above));
    }
    /// The largest excess on `samples` points per band of [y_lo, y_hi] (<= 0: the containment
    /// condition holds at every sample).
    [[nodiscard]] T containment(T y_lo, T y_hi, int samples = 64) const {
        T worst = -detail::infinity<T>;
        const std::size_t n = std::max<std::size_t>(1, bands_.size()) * static_cast<std::size_t>(samples);
        for (std::size_t i = 0; i <= n; ++i) worst = std::max(worst, excess(y_lo + (y_hi - y_lo) * T(i) / T(n)));
        return worst;
    }

    /// The model as JSON (schema "sectan.takagi_sugeno/1"), numbers with 17 digits.
    [[nodiscard]] std::string to_json() const {
        std::ostringstream o;
        o.precision(17);
        o << "{\"schema\": \"sectan.takagi_sugeno/1\", \"membership\": \"triangular, peaks at the band centres, "
             "feet at the neighbouring centres, shoulders at the ends\", \"consequent\": \"R(y) ~ a*y + c, c = (above + below)/2\", "
             "\"rules\": [";
        for (std::size_t k = 0; k < bands_.size(); ++k) {
            const auto& b = bands_[k];
            const T left = k == 0 ? -detail::infinity<T> : centres_[k - 1], right = k + 1 == bands_.size() ? detail::infinity<T> : centres_[k + 1];
            o << (k ? ", " : "") << "{\"band\": [" << b.lo << ", " << b.hi << "], \"centre\": " << centres_[k]
              << ", \"membership\": [" << number(left) << ", " << centres_[k] << ", " << number(right) << "], \"a\": " << b.a
              << ", \"b\": " << b.secant << ", \"B\": " << b.tangent << ", \"above\": " << b.above << ", \"below\": " << b.below
              << ", \"c\": " << (b.above + b.below) / T(2) << ", \"width\": " << b.width << ", \"curvature\": \"" << name(b.kind) << "\"}";
        }
        o << "]}";
        return o.str();
    }

private:
    static std::string number(T x) {
        if (!detail::is_finite(x)) return "null"; // an open shoulder
        std::ostringstream o;
        o.precision(17);
        o << x;
        return o.str();
    }
    static const char* name(curvature c) {
        switch (c) {
        case curvature::convex: return "convex";
        case curvature::concave: return "concave";
        case curvature::linear: return "linear";
        default: return "mixed";
        }
    }
    std::vector<local_model<T>> bands_;
    std::vector<T> centres_;
};

} // namespace sectan
