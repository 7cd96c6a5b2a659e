// sectan::ship: calm-water resistance from a table of (speed, resistance) samples.
//
//   sectan::ship::resistance_table<> r({0.0, 2.0, 4.0, 6.0, 8.0},           // speed, m/s
//                                      {0.0, 1.1e5, 4.3e5, 9.6e5, 1.7e6});  // resistance, N
//   static_assert(sectan::Resistance<sectan::ship::resistance_table<>>);
//
// Interpolation: the C1 shape-preserving quadratic spline of Schumaker (L. L. Schumaker, "On
// shape-preserving quadratic spline interpolation", SIAM J. Numer. Anal. 20(4):854-864, 1983;
// also K. L. Judd, "Numerical Methods in Economics", MIT Press 1998, sec. 6.11). Each data
// interval [x_i, x_i+1] gets two quadratics joined at an extra break point xi; with end slopes s_i, s_i+1
// and secant slope delta:
//   s_i < delta < s_i+1 (convex) or s_i > delta > s_i+1 (concave): xi where the slope is delta,
//       xi = x_i + h (s_i+1 - delta) / (s_i+1 - s_i), so both quadratics bend the same way;
//   both s on the same side of delta: xi at the middle, an inflection there (a split point);
//   s_i = delta = s_i+1: a straight line.
// Slopes at the data points are the mean of the neighbouring secants, the end slopes the
// reflected ones (2 delta - s), clamped so that no slope is negative. The interpolant is
// therefore monotone wherever the data is, and convex (concave) on every interval whose
// neighbouring second differences are >= 0 (<= 0). Where C1 is impossible (an interval with one
// end slope equal to its secant slope, e.g. three collinear samples after a bend) that interval
// is the straight secant: the interpolant keeps a kink at the data point, which bends the same
// way as the data there.
//
// Because R'' is a constant on every quadratic piece, curvature_on() is exact for the
// interpolant (the sign of each piece's leading coefficient, and the direction of any kink),
// which is what the bracket's guarantee rests on. The table must start at speed 0 (the domain of
// the resistance is y >= 0, a ship going ahead); beyond the last sample the last piece continues
// if it is convex or straight, and as its tangent line (R keeps increasing) if it is concave.
#pragma once

#include <sectan/error.hpp>
#include <sectan/resistance.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace sectan::ship {

inline constexpr double knot = 1852.0 / 3600.0; ///< one knot in m/s

template <class T = double>
class resistance_table {
public:
    /// One quadratic piece: R(y) = value + slope (y - start) + coeff (y - start)^2 on [start, end).
    struct piece {
        T start, end;
        T value, slope, coeff;
        int kink = 0; ///< sign of the jump of R' at start (+1 bends up, -1 down, 0 smooth)
    };

    /// speeds (strictly increasing, first 0) and resistances (>= 0, non-decreasing), same size.
    /// `name` appears in error messages (e.g. the file the samples came from).
    resistance_table(std::vector<T> speeds, std::vector<T> resistances, std::string name = "resistance_table")
        : speeds_(std::move(speeds)), values_(std::move(resistances)), name_(std::move(name)) {
        validate();
        build();
    }

    [[nodiscard]] T value(T y) const {
        const piece& p = at(y);
        const T x = y - p.start;
        return p.value + x * (p.slope + x * p.coeff);
    }
    [[nodiscard]] T derivative(T y) const {
        const piece& p = at(y);
        return p.slope + T(2) * p.coeff * (y - p.start);
    }
    /// The sign of R'' of the interpolant on [lo, hi]: from the pieces overlapping it and the
    /// kinks strictly inside it. Exact (no sampling): each piece is a quadratic.
    [[nodiscard]] curvature curvature_on(T lo, T hi) const {
        if (hi < lo) std::swap(lo, hi);
        if (lo < T(0)) return curvature::mixed; // outside the domain: never certify
        bool up = false, down = false;
        const std::size_t first = index(lo);
        for (std::size_t i = first; i < pieces_.size(); ++i) {
            const piece& p = pieces_[i];
            if (i > first && !(p.start < hi)) break;
            if (i > first) { // the junction at p.start lies strictly inside (lo, hi)
                if (p.kink > 0) up = true;
                if (p.kink < 0) down = true;
            }
            if (p.coeff > T(0)) up = true;
            if (p.coeff < T(0)) down = true;
        }
        if (up && down) return curvature::mixed;
        return up ? curvature::convex : (down ? curvature::concave : curvature::linear);
    }
    /// Where the interpolant changes from convex to concave or back: the partition's edges.
    [[nodiscard]] std::vector<T> split_points() const { return splits_; }
    [[nodiscard]] T domain_min() const noexcept { return T(0); }

    /// Throws sectan::invalid_argument naming the first bad row.
    void validate() const {
        using sectan::message;
        if (speeds_.size() != values_.size())
            throw invalid_argument(message(name_, ": ", speeds_.size(), " speeds but ", values_.size(), " resistances"));
        if (speeds_.size() < 2) throw invalid_argument(message(name_, ": needs at least two rows (speed 0 and one more), has ", speeds_.size()));
        for (std::size_t i = 0; i < speeds_.size(); ++i) {
            const T u = speeds_[i], r = values_[i];
            if (!numeric::is_finite(u) || !numeric::is_finite(r))
                throw invalid_argument(message(name_, ": row ", i, " (speed ", u, ", resistance ", r, ") is not finite"));
            if (r < T(0)) throw invalid_argument(message(name_, ": row ", i, ": resistance ", r, " at speed ", u, " is negative"));
            if (i == 0 && u != T(0))
                throw invalid_argument(message(name_, ": row 0: the first speed is ", u,
                                               ", but the table must start at speed 0 (add a row 0, 0)"));
            if (i > 0 && !(u > speeds_[i - 1]))
                throw invalid_argument(message(name_, ": row ", i, ": speed ", u, " is not greater than row ", i - 1, "'s speed ",
                                               speeds_[i - 1], " (speeds must be strictly increasing)"));
            if (i > 0 && r < values_[i - 1])
                throw invalid_argument(message(name_, ": row ", i, ": resistance ", r, " at speed ", u, " is less than row ", i - 1,
                                               "'s ", values_[i - 1], " (resistance must not decrease with speed)"));
        }
    }

    /// The same interpolant times k > 0 (e.g. 1/m for the equation divided by the mass).
    [[nodiscard]] resistance_table scaled(T k) const {
        if (!(k > T(0)) || !numeric::is_finite(k))
            throw invalid_argument(message(name_, ": scale factor ", k, " must be finite and > 0"));
        resistance_table out = *this;
        for (auto& v : out.values_) v *= k;
        for (auto& p : out.pieces_) {
            p.value *= k;
            p.slope *= k;
            p.coeff *= k;
        }
        return out;
    }

    [[nodiscard]] const std::vector<T>& speeds() const noexcept { return speeds_; }
    [[nodiscard]] const std::vector<T>& resistances() const noexcept { return values_; }
    [[nodiscard]] const std::vector<piece>& pieces() const noexcept { return pieces_; }
    [[nodiscard]] const std::string& name() const noexcept { return name_; }

private:
    [[nodiscard]] std::size_t index(T y) const noexcept {
        auto it = std::upper_bound(pieces_.begin(), pieces_.end(), y, [](T v, const piece& p) { return v < p.start; });
        return it == pieces_.begin() ? 0 : static_cast<std::size_t>(it - pieces_.begin()) - 1;
    }
    [[nodiscard]] const piece& at(T y) const noexcept { return pieces_[index(y)]; }

    void build() {
        const std::size_t n = speeds_.size();
        std::vector<T> delta(n - 1), s(n);
        for (std::size_t i = 0; i + 1 < n; ++i) delta[i] = (values_[i + 1] - values_[i]) / (speeds_[i + 1] - speeds_[i]);
        for (std::size_t i = 1; i + 1 < n; ++i) s[i] = (delta[i - 1] + delta[i]) / T(2);
        if (n == 2) {
            s[0] = s[1] = delta[0];
        } else {
            s[0] = std::max(T(0), T(2) * delta[0] - s[1]);
            s[n - 1] = std::max(T(0), T(2) * delta[n - 2] - s[n - 2]);
        }
        // An interval whose end slopes both exceed its secant slope bends concave then convex;
        // its middle slope 2 delta - (s_i + s_i+1)/2 stays >= 0 when both are <= 2 delta.
        for (std::size_t i = 0; i + 1 < n; ++i) {
            if (s[i] > delta[i] && s[i + 1] > delta[i]) {
                s[i] = std::min(s[i], T(2) * delta[i]);
                s[i + 1] = std::min(s[i + 1], T(2) * delta[i]);
            }
        }
        pieces_.clear();
        splits_.clear();
        // The slope each interval starts and ends with: s, or delta where it is the secant. A jump
        // between them at a data point is a kink; inside an interval the pieces join C1 exactly.
        T left_end = T(0);
        for (std::size_t i = 0; i + 1 < n; ++i) {
            const std::size_t first = pieces_.size();
            const bool straight = add_interval(speeds_[i], values_[i], speeds_[i + 1], delta[i], s[i], s[i + 1]);
            const T right_start = straight ? delta[i] : s[i];
            if (i > 0) pieces_[first].kink = right_start > left_end ? 1 : (right_start < left_end ? -1 : 0);
            left_end = straight ? delta[i] : s[i + 1];
        }
        // Beyond the last sample: continue a convex or straight last piece, else its tangent.
        piece last = pieces_.back();
        last.end = numeric::infinity<T>;
        if (last.coeff < T(0)) {
            const T x = speeds_.back() - last.start;
            last = {speeds_.back(), numeric::infinity<T>, values_.back(), last.slope + T(2) * last.coeff * x, T(0), 0};
            pieces_.push_back(last);
        } else {
            pieces_.back().end = numeric::infinity<T>;
        }
        // Split points: where the sign of the bending flips (straight pieces fit either side).
        int prev = 0;
        for (std::size_t i = 0; i < pieces_.size(); ++i) {
            const int sgn = pieces_[i].coeff > T(0) ? 1 : (pieces_[i].coeff < T(0) ? -1 : 0);
            for (int v : {pieces_[i].kink, sgn}) {
                if (v != 0 && prev != 0 && v != prev && (splits_.empty() || splits_.back() != pieces_[i].start))
                    splits_.push_back(pieces_[i].start);
                if (v != 0) prev = v;
            }
        }
    }

    /// Appends the pieces of one data interval; true when it is the straight secant.
    bool add_interval(T x0, T y0, T x1, T delta, T s0, T s1) {
        const T h = x1 - x0;
        const T a = s0 - delta, b = s1 - delta;
        auto quad = [&](T xs, T xe, T ys, T ss, T se) { pieces_.push_back({xs, xe, ys, ss, (se - ss) / (T(2) * (xe - xs)), 0}); };
        if ((a == T(0) && b == T(0)) || (a == T(0)) != (b == T(0))) {
            pieces_.push_back({x0, x1, y0, delta, T(0), 0}); // straight secant (C1 impossible or not needed)
            return true;
        }
        T w, sm;
        if ((a < T(0)) != (b < T(0))) { // convex or concave: the slope at xi is the secant slope
            w = b / (b - a);
            sm = delta;
        } else { // an inflection at the middle
            w = T(0.5);
            sm = T(2) * delta - (s0 + s1) / T(2);
        }
        const T xi = x0 + w * h;
        if (!(xi > x0 && xi < x1)) { // rounding put xi on an end: the secant is the safe choice
            pieces_.push_back({x0, x1, y0, delta, T(0), 0});
            return true;
        }
        quad(x0, xi, y0, s0, sm);
        const piece& p = pieces_.back();
        const T yi = p.value + (xi - x0) * (p.slope + (xi - x0) * p.coeff);
        quad(xi, x1, yi, sm, s1);
        return false;
    }

    std::vector<T> speeds_, values_;
    std::string name_;
    std::vector<piece> pieces_;
    std::vector<T> splits_;
};

template <class T>
resistance_table(std::vector<T>, std::vector<T>) -> resistance_table<T>;
template <class T>
resistance_table(std::vector<T>, std::vector<T>, std::string) -> resistance_table<T>;

} // namespace sectan::ship
