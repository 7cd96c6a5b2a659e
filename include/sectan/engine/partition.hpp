// sectan::detail: the partition of the y axis into cells, built lazily where the bounds go.
//
// Explicit mode: the user's edges, extended beyond the outermost ones by cells of the adjacent
// width. Adaptive mode: each new cell is as wide as it can be while its strip width
// (above - below) / slope stays below a target. In both modes the resistance's split points
// (inflections, 0 for signed_power_law) and the lower end of its domain are always edges.
#pragma once

#include <sectan/engine/cell.hpp>

#include <cmath>
#include <deque>
#include <optional>
#include <type_traits>
#include <vector>

namespace sectan::detail {

template <class T, class R>
class partition {
public:
    /// Explicit edges (at least two, strictly increasing).
    partition(const R& r, std::vector<T> edges, T horizon) : r_(r), edges_(std::move(edges)), horizon_(horizon) { init(); }
    /// Adaptive: cells with strip width <= target.
    partition(const R& r, T target, T horizon) : r_(r), target_(target), horizon_(horizon) { init(); }

    [[nodiscard]] const cell<T>& at(int k) const noexcept { return cells_[static_cast<std::size_t>(k - first_)]; }
    [[nodiscard]] std::size_t size() const noexcept { return cells_.size(); }
    [[nodiscard]] int first_index() const noexcept { return first_; }
    [[nodiscard]] const std::deque<cell<T>>& cells() const noexcept { return cells_; }
    [[nodiscard]] T domain_min() const noexcept { return domain_min_; }
    [[nodiscard]] const R& resistance() const noexcept { return r_; }
    [[nodiscard]] bool has_below(int k) const noexcept { return at(k).lo > domain_min_; }

    /// The cell a bound starting at y0 uses; on an edge, the one the solution moves into
    /// (direction = sign of y' there; 0 picks the cell above).
    [[nodiscard]] int start(T y0, T direction) {
        if (!cells_.empty()) throw std::logic_error("partition::start called twice");
        seat_ = y0;
        seat_direction_ = direction;
        // Padding floor: 1e-3 of the problem's size in y, and 100 strip targets, so a bound that
        // crosses a cell near 0 fast (steep R, l < 1) still resolves within the padding.
        scale_ = std::max({abs_of(y0) * T(1e-3), pad_scale,
                           adaptive() ? T(100) * target_ : std::max(abs_of(edges_.front()), abs_of(edges_.back())) * T(1e-3)});
        T lo, hi;
        if (adaptive()) {
            const bool on_split = is_split(y0) || y0 == domain_min_;
            if (on_split && !(direction < T(0))) {
                lo = y0;
                hi = grow_from(y0, +1, initial_width(y0)).edge;
            } else if (on_split) {
                hi = y0;
                lo = grow_from(y0, -1, initial_width(y0)).edge;
            } else {
                const T h = width_at(y0);
                lo = std::max(y0 - h / T(2), split_below(y0));
                hi = std::min(y0 + h / T(2), split_above(y0));
            }
        } else {
            hi = edge_above(y0);
            lo = edge_below(hi);
            if (lo == y0 && direction < T(0) && y0 > domain_min_) {
                hi = lo;
                lo = edge_below(hi);
            }
        }
        cells_.push_back(make(lo, hi));
        first_ = 0;
        return 0;
    }

    /// The neighbour above cell k (created on first use).
    [[nodiscard]] int up(int k) {
        if (k + 1 - first_ < static_cast<int>(cells_.size())) return k + 1;
        check_size();
        const T lo = cells_.back().hi;
        cells_.push_back(adaptive() ? checked(grow_from(lo, +1, cells_.back().hi - cells_.back().lo).built) : make(lo, edge_above(lo)));
        return k + 1;
    }
    /// The neighbour below cell k; only when has_below(k).
    [[nodiscard]] int down(int k) {
        if (k - 1 >= first_) return k - 1;
        check_size();
        const T hi = cells_.front().lo;
        cells_.push_front(adaptive() ? checked(grow_from(hi, -1, cells_.front().hi - cells_.front().lo).built) : make(edge_below(hi), hi));
        --first_;
        return k - 1;
    }
    /// Creates the cells needed so that [lo, hi] is covered (for prebuilding a speed range).
    void cover(T lo, T hi) {
        while (cells_.back().hi < hi) (void)up(first_ + static_cast<int>(cells_.size()) - 1);
        while (cells_.front().lo > std::max(lo, domain_min_)) (void)down(first_);
    }
    /// The index of the cell that holds y (creating cells up to it); on an edge, the upper one.
    [[nodiscard]] int locate(T y) {
        cover(y, y);
        auto it = std::upper_bound(cells_.begin(), cells_.end(), y, [](T v, const cell<T>& c) { return v < c.lo; });
        const int k = first_ + static_cast<int>(it - cells_.begin()) - 1;
        return std::max(k, first_);
    }
    /// As locate(y), but on an edge the cell the solution moves into (direction < 0: below).
    [[nodiscard]] int locate(T y, T direction) {
        int k = locate(y);
        if (at(k).lo == y && direction < T(0) && has_below(k)) k = down(k);
        return k;
    }
    [[nodiscard]] bool started() const noexcept { return !cells_.empty(); }
    /// What start() was given: with the resistance and the options they determine every cell.
    [[nodiscard]] T seat() const noexcept { return seat_; }
    [[nodiscard]] T seat_direction() const noexcept { return seat_direction_; }
    /// start(y0, direction), then the cells first .. first + count - 1 (a saved partition again).
    void regrow(T y0, T direction, int first, std::size_t count) {
        (void)start(y0, direction);
        if (first > 0 || count > max_cells || static_cast<long long>(count) + first <= 0)
            throw invalid_argument(message("partition state: cells ", first, " .. ", static_cast<long long>(count) + first - 1,
                                           " do not include the seat's cell 0 (or exceed max_intervals = ", max_cells, ")"));
        while (first_ > first) {
            if (!has_below(first_))
                throw invalid_argument(message("partition state: cell ", first_ - 1, " would lie below the domain's end y = ", domain_min_));
            (void)down(first_);
        }
        while (cells_.size() < count) (void)up(first_ + static_cast<int>(cells_.size()) - 1);
    }
    std::size_t max_cells = 1'000'000;
    /// Extra floor for the padding scale (solve sets 100 x width_tol, kept through refinements).
    T pad_scale = T(0);
    /// options.width_tol and the refinement, for the message when T cannot resolve a cell (set by the engine).
    double width_tol = 0.0;
    int refinement = 0;
    /// Riccati bracket order: cells add quadratics where they are tighter (make_cell); the
    /// strip then shrinks like h^3, so cells grow by cube roots. Set before start().
    bool riccati = false;

private:
    [[nodiscard]] bool adaptive() const noexcept { return edges_.empty(); }

    void init() {
        domain_min_ = domain_min_of<R, T>(r_);
        splits_ = split_points_of<R, T>(r_);
        std::sort(splits_.begin(), splits_.end());
        if (!adaptive()) {
            std::sort(edges_.begin(), edges_.end());
            if (edges_.size() < 2) throw invalid_argument("options.edges needs at least two edges");
        }
    }
    void check_size() const {
        if (cells_.size() >= max_cells)
            throw blow_up_error(message("the partition reached ", max_cells, " sub-intervals (y in [", cells_.front().lo, ", ",
                                        cells_.back().hi, "]): the bounds grow without limit (finite-time blow-up?)"));
    }
    [[nodiscard]] cell<T> make(T lo, T hi) const {
        check_ends(lo, hi);
        return make_cell(r_, lo, hi, domain_min_, scale_, riccati);
    }
    /// c, once its ends are checked as make() checks them (a cell grow_from built already).
    [[nodiscard]] static const cell<T>& checked(const cell<T>& c) {
        check_ends(c.lo, c.hi);
        return c;
    }
    static void check_ends(T lo, T hi) {
        if (!is_finite(lo) || !is_finite(hi) || !(lo < hi))
            throw blow_up_error(message("cannot build a sub-interval [", lo, ", ", hi, "]: the bounds left the representable range"));
    }
    [[nodiscard]] bool is_split(T y) const { return std::binary_search(splits_.begin(), splits_.end(), y); }
    [[nodiscard]] T split_above(T y) const {
        auto it = std::upper_bound(splits_.begin(), splits_.end(), y);
        return it == splits_.end() ? infinity<T> : *it;
    }
    [[nodiscard]] T split_below(T y) const {
        auto it = std::lower_bound(splits_.begin(), splits_.end(), y);
        return it == splits_.begin() ? domain_min_ : std::max(domain_min_, *(it - 1));
    }

    // ---- explicit edges, extended by the adjacent width beyond the outermost ones; split points
    // and the end of the domain cut them further
    [[nodiscard]] T edge_above(T y) const { return std::min(grid_above(y), split_above(y)); }
    [[nodiscard]] T edge_below(T y) const { return std::max(grid_below(y), split_below(y)); }
    // Extended edges come from ONE formula each, top(k) = back + k*w and bot(k) = front - k*w, so
    // neighbouring cells share bit-identical edges whichever way they are computed (multiply_add:
    // a compiler could otherwise contract the formula into an FMA in one place and not another).
    [[nodiscard]] T top(long k) const {
        return k == 0 ? edges_.back() : multiply_add(T(k), edges_.back() - edges_[edges_.size() - 2], edges_.back());
    }
    [[nodiscard]] T bot(long k) const { return k == 0 ? edges_.front() : multiply_add(-T(k), edges_[1] - edges_[0], edges_.front()); }
    [[nodiscard]] long steps(T x) const { return static_cast<long>(scalar_part(floor_of(x))); }
    /// The smallest edge > y.
    [[nodiscard]] T grid_above(T y) const {
        if (y < edges_.front()) { // the largest k with bot(k) > y
            long k = std::max(0L, steps((edges_.front() - y) / (edges_[1] - edges_[0])));
            while (k > 0 && !(bot(k) > y)) --k;
            while (bot(k + 1) > y) ++k;
            return bot(k);
        }
        if (y >= edges_.back()) { // the smallest k >= 1 with top(k) > y
            long k = std::max(1L, steps((y - edges_.back()) / (edges_.back() - edges_[edges_.size() - 2])) + 1);
            while (!(top(k) > y)) ++k;
            while (k > 1 && top(k - 1) > y) --k;
            return top(k);
        }
        return *std::upper_bound(edges_.begin(), edges_.end(), y);
    }
    /// The largest edge < y.
    [[nodiscard]] T grid_below(T y) const {
        if (y > edges_.back()) { // the largest k >= 0 with top(k) < y
            long k = std::max(0L, steps((y - edges_.back()) / (edges_.back() - edges_[edges_.size() - 2])));
            while (k > 0 && !(top(k) < y)) --k;
            while (top(k + 1) < y) ++k;
            return top(k);
        }
        if (y <= edges_.front()) { // the smallest k >= 1 with bot(k) < y
            long k = std::max(1L, steps((edges_.front() - y) / (edges_[1] - edges_[0])));
            while (!(bot(k) < y)) ++k;
            while (k > 1 && bot(k - 1) < y) --k;
            return bot(k);
        }
        return *(std::lower_bound(edges_.begin(), edges_.end(), y) - 1);
    }

    // ---- adaptive widths. Deterministic (no state carried between calls): the cells grown from
    // an anchor are a pure function of it, so a partition built lazily in any order, or prebuilt,
    // or grown by several steppers sharing it, always holds the same cells.
    [[nodiscard]] T initial_width(T y) const {
        using std::abs;
        using std::sqrt;
        return std::max(abs(y), T(1)) * sqrt(target_) ;
    }
    [[nodiscard]] T width_at(T y) {
        using std::abs;
        T h = initial_width(y);
        auto strip = [&](T lo, T hi) { return make_cell(r_, lo, hi, domain_min_, scale_, riccati).strip(horizon_); };
        auto lo_of = [&](T w) { return std::max(y - w / T(2), split_below(y)); };
        auto hi_of = [&](T w) { return std::min(y + w / T(2), split_above(y)); };
        T narrowest = infinity<T>;
        for (int i = 0; i < 400; ++i) {
            if (!(lo_of(h) < hi_of(h))) throw_unresolved(y, narrowest);
            const T s = strip(lo_of(h), hi_of(h));
            if (!(s > target_)) break;
            narrowest = std::min(narrowest, s);
            h /= T(2);
        }
        for (int i = 0; i < 200 && strip(lo_of(T(2) * h), hi_of(T(2) * h)) <= target_ && hi_of(T(2) * h) - lo_of(T(2) * h) > hi_of(h) - lo_of(h); ++i)
            h *= T(2);
        return h;
    }
    /// A grown cell: its far edge, and the cell itself (make() of the same ends, built already).
    struct grown {
        T edge;
        cell<T> built;
    };
    /// The far edge of a cell that starts at `from`, goes in direction dir (+1/-1) and is about
    /// as wide as the strip target allows. The strip grows like h^2, so a square-root update
    /// from the neighbour's width (`guess`) lands in a step or two.
    [[nodiscard]] grown grow_from(T from, int dir, T guess) {
        using std::sqrt;
        const T limit = dir > 0 ? split_above(from) : split_below(from);
        auto far = [&](T h) { return dir > 0 ? std::min(from + h, limit) : std::max(from - h, limit); };
        cell<T> built{}; // the cell of the last strip() call
        auto strip = [&](T h) {
            const T e = far(h);
            built = dir > 0 ? make_cell(r_, from, e, domain_min_, scale_, riccati) : make_cell(r_, e, from, domain_min_, scale_, riccati);
            return built.strip(horizon_);
        };
        using std::cbrt;
        auto root = [&](T x) { // the strip ~ h^3 (Riccati) or h^2
            if constexpr (std::is_floating_point_v<T>)
                if (riccati) return T(cbrt(x));
            return T(sqrt(x));
        };
        T h = guess > T(0) ? guess : initial_width(from);
        // With R'' at hand the strip is ~ h^2 |R''| / (8 R'): start from that width.
        if constexpr (requires { r_.second_derivative(from); }) {
            const T r1 = abs_of(T(r_.derivative(from))), r2 = abs_of(T(r_.second_derivative(from)));
            const T h0 = sqrt(T(8) * target_ * r1 / r2);
            if (is_finite(h0) && h0 > T(0)) h = h0;
        }
        T s = strip(h);
        T narrowest = s;
        int i = 0;
        for (; i < 400 && !(s <= target_); ++i) {
            const T f = s > T(0) && is_finite(s) ? T(0.95) * root(target_ / s) : T(0.5);
            h *= std::max(T(0.25), std::min(f, T(0.9)));
            if (!(far(h) != from)) throw_unresolved(from, narrowest);
            s = strip(h);
            narrowest = std::min(narrowest, s);
        }
        if (i == 400) throw curvature_error(message("no sub-interval next to y = ", from, " reaches the strip width ", target_));
        cell<T> kept = built; // the cell of width h
        // Riccati cells where R''' is 0 or tiny are exact up to rounding, which grows with the
        // cell: no wider than twice the distance from 0, so the bracket stays at rounding level.
        const T h_cap = riccati ? T(2) * std::max(abs_of(from), scale_) : infinity<T>;
        // Grow until the strip uses 0.9 of the target: solve strip(h) = 0.95 target by the
        // power-law update (the strip ~ h^2 or h^3 locally); a step that overshoots is retried
        // once at half the update in log h, else the last width that fits is kept.
        for (int j = 0; j < 60 && s < T(0.9) * target_ && far(h) != limit; ++j) {
            const T f = s > T(0) ? std::min(T(4), root(T(0.95) * target_ / s)) : T(4);
            T h2 = std::min(h * f, h_cap);
            if (!(h2 > h)) break;
            T s2 = strip(h2);
            if (!(s2 <= target_)) {
                h2 = h * sqrt(h2 / h);
                s2 = strip(h2);
                if (!(s2 <= target_)) break;
            }
            h = h2;
            s = s2;
            kept = built;
        }
        return {far(h), kept};
    }

    /// A cell shrunk to nothing at y without its strip reaching the target: the rounding margins
    /// of its lines ([line], [cell-pad]: u of R and of y) keep every strip there above `narrowest`.
    [[noreturn]] void throw_unresolved(T y, T narrowest) const {
        const char* name = std::is_same_v<T, float>         ? "float"
                           : std::is_same_v<T, double>      ? "double"
                           : std::is_same_v<T, long double> ? "long double"
                                                            : "this scalar type";
        throw invalid_argument(message("options.width_tol = ", width_tol, " is too small for ", name, " at y = ", y, ": its cells need strips of ",
                                       target_, " (0.9 width_tol / 4^k, refinement k = ", refinement, ") but none there is narrower than ", narrowest,
                                       " (the rounding margins of its lines): width_tol must exceed ", narrowest / T(0.9),
                                       " there (more if it needs refinements), or use a wider scalar type"));
    }

    R r_;
    std::vector<T> edges_;
    std::vector<T> splits_;
    T target_ = T(0);
    T horizon_;
    T domain_min_ = -infinity<T>;
    T scale_ = T(0); // padding floor, see start()
    std::deque<cell<T>> cells_;
    int first_ = 0;
    T seat_ = T(0), seat_direction_ = T(0);
};

} // namespace sectan::detail
