// sectan: N ships of one hull stepped at once, structure of arrays.
//
//   sectan::fleet f(sectan::power_law{d, 2.0}, y0 /* Eigen array, one per ship */, o);
//   f.step(dt, thrust_over_mass);     // Eigen array: forcing held over the step, per ship
//   f.lower(), f.upper()              // Eigen arrays
//
// A step runs block by block (fleet::block ships each). Pass 1 over a block is one branch-free
// loop the compiler vectorises (detail::fleet_fast_pass): for both bounds of every ship it applies
// the closed form and the outward rounding of tracker::try_constant_step, term for term, with the
// step factors of the bound's cell (decay, its integral, the line's shift, the switching levels)
// read from per-ship arrays. It writes every result in place, keeps the values it overwrote in a
// block-sized scratch, and flags the ships whose end value is not strictly between the levels of
// either bound. Pass 2 restores the flagged ships of that block and runs exactly what
// stepper::step runs (try_constant_step, then the full crossing logic), so a fleet gives bit for
// bit the results of N single steppers. Bounds that hold on an edge or sit in the cell at the
// bottom of the domain get levels (-inf, +inf) in pass 1: always flagged, always scalar.
//
// The step factors depend only on the cell and dt: they are computed once per cell (for the
// current dt) and copied to a ship when it enters a cell, so no ship computes an exponential.
#pragma once

#include <sectan/stepper.hpp>

#include <Eigen/Core>

#include <bit>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#if defined(__GNUC__) || defined(__clang__) || defined(_MSC_VER)
#define SECTAN_RESTRICT __restrict
#else
#define SECTAN_RESTRICT
#endif

namespace sectan {

namespace detail {

/// Where a bound's step factors sit in a fleet block: field k of ship i at [k * Block + i].
enum fleet_field : int { ff_decay, ff_decay_max, ff_integral, ff_shift, ff_abs_shift, ff_up, ff_down, ff_count };

/// True when some flag among the first m is not +0 (the flags are 0 or 1).
template <class T>
[[nodiscard]] inline bool any_flagged(const T* SECTAN_RESTRICT flag, int m) noexcept {
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, float>) {
        using U = std::conditional_t<std::is_same_v<T, double>, std::uint64_t, std::uint32_t>;
        U acc = 0;
        for (int i = 0; i < m; ++i) acc |= std::bit_cast<U>(flag[i]); // vectorised OR
        return acc != 0;
    } else {
        for (int i = 0; i < m; ++i)
            if (flag[i] != T(0)) return true;
        return false;
    }
}

/// Whether all n values are finite. For float and double one branch-free OR over the exponent
/// fields (vectorised; the chunks of 128 have a constant trip count, so -O2 vectorises them too).
template <class T>
[[nodiscard]] inline bool all_finite(const T* SECTAN_RESTRICT x, std::ptrdiff_t n) noexcept {
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, float>) {
        using U = std::conditional_t<std::is_same_v<T, double>, std::uint64_t, std::uint32_t>;
        constexpr int mantissa = std::numeric_limits<T>::digits - 1;
        constexpr U exponent = (~U(0) >> 1) & ~((U(1) << mantissa) - 1); // all exponent bits
        constexpr U step = U(1) << mantissa;
        // (bits & exponent) + step reaches the sign bit exactly when the exponent is all ones.
        U acc = 0;
        std::ptrdiff_t i = 0;
        for (; i + 128 <= n; i += 128)
            for (int j = 0; j < 128; ++j) acc |= (std::bit_cast<U>(x[i + j]) & exponent) + step;
        for (; i < n; ++i) acc |= (std::bit_cast<U>(x[i]) & exponent) + step;
        return (acc >> (sizeof(U) * 8 - 1)) == 0;
    } else {
        for (std::ptrdiff_t i = 0; i < n; ++i)
            if (!is_finite(x[i])) return false;
        return true;
    }
}

/// Pass 1 of a fleet step for m <= Block ships: both bounds of each ship moved by the constant-step
/// closed form with its outward rounding, exactly the arithmetic of tracker::try_constant_step
/// (y e + (F + shift) I0, then rounding_allowance term for term, with max(1, e) and |shift| read
/// from the cache instead of recomputed). Results are written in place; the values overwritten go
/// to old_lo/old_hi; flag[i] = 1 when ship i's end value of either bound is not strictly inside
/// its switching levels (then the caller restores it and takes the scalar path). One loop without
/// branches (the select is a store of both candidates): the compiler vectorises it.
/// Returns whether any ship is flagged.
template <class T, int Block, bool Full>
[[nodiscard]] inline bool fleet_fast_pass(int m, const T* SECTAN_RESTRICT force, T* SECTAN_RESTRICT y_lo, T* SECTAN_RESTRICT y_hi,
                                          const T* SECTAN_RESTRICT c_lo, const T* SECTAN_RESTRICT c_hi, T* SECTAN_RESTRICT old_lo,
                                          T* SECTAN_RESTRICT old_hi, T* SECTAN_RESTRICT flag) noexcept {
    using std::abs;
    const T u32 = T(32) * unit_roundoff<T>;
    const T tiny = std::numeric_limits<T>::min();
    if constexpr (Full) m = Block; // a constant trip count: vectorised even at -O2 (no epilogue)
    for (int i = 0; i < m; ++i) {
        const T f = force[i];
        // Lower bound (rounded down).
        const T a = y_lo[i];
        old_lo[i] = a;
        const T ga = f + c_lo[ff_shift * Block + i];
        const T na = a * c_lo[ff_decay * Block + i] + ga * c_lo[ff_integral * Block + i];
        const T ra = u32 * (abs(a) * c_lo[ff_decay_max * Block + i] + (abs(ga) + c_lo[ff_abs_shift * Block + i]) * c_lo[ff_integral * Block + i]) +
                     tiny;
        y_lo[i] = na - ra;
        const bool ka = (na < c_lo[ff_up * Block + i]) & (na > c_lo[ff_down * Block + i]);
        // Upper bound (rounded up).
        const T b = y_hi[i];
        old_hi[i] = b;
        const T gb = f + c_hi[ff_shift * Block + i];
        const T nb = b * c_hi[ff_decay * Block + i] + gb * c_hi[ff_integral * Block + i];
        const T rb = u32 * (abs(b) * c_hi[ff_decay_max * Block + i] + (abs(gb) + c_hi[ff_abs_shift * Block + i]) * c_hi[ff_integral * Block + i]) +
                     tiny;
        y_hi[i] = nb + rb;
        const bool kb = (nb < c_hi[ff_up * Block + i]) & (nb > c_hi[ff_down * Block + i]);
        flag[i] = (ka & kb) ? T(0) : T(1);
    }
    return any_flagged(flag, m);
}

} // namespace detail

template <class T, class R>
class fleet {
    using partition_type = detail::partition<T, R>;
    using tracker_type = detail::tracker<T, R>;
    using array = Eigen::Array<T, Eigen::Dynamic, 1>;

public:
    /// Ships per block of the step: pass 1 runs over a block, then pass 2 over its flagged ships.
    static constexpr int block = 128;

    fleet(R r, const array& y0, const options& o = {}, T t0 = T(0)) : r_(std::move(r)), t_(t0) {
        detail::validate_options(o);
        detail::validate_resistance(r_);
        if (y0.size() == 0) throw invalid_argument("fleet: y0 is empty (no ships)");
        if (y0.size() > Eigen::Index(std::numeric_limits<int>::max() - block))
            throw invalid_argument(detail::message("fleet: ", y0.size(), " ships are too many"));
        const T tol = T(o.width_tol.value_or(1e-6));
        std::vector<T> edges(o.edges.begin(), o.edges.end());
        // One shared partition, anchored at options.anchor (default: the first ship's y0): every
        // ship sees the same cells as a stepper with that anchor.
        const T horizon = T(o.horizon.value_or(3600.0));
        part_ = edges.empty() ? std::make_shared<partition_type>(r_, tol * T(0.9), horizon)
                              : std::make_shared<partition_type>(r_, std::move(edges), horizon);
        part_->max_cells = o.max_intervals;
        part_->pad_scale = T(100) * tol; // as solve does
        (void)part_->start(o.anchor ? T(*o.anchor) : T(y0(0)), T(0));
        const Eigen::Index n = y0.size();
        lo_ = y0;
        hi_ = y0;
        for (auto* s : {&lo_state_, &hi_state_}) s->assign(static_cast<std::size_t>(n), bound_state{});
        for (Eigen::Index i = 0; i < n; ++i) {
            detail::require_finite_arg(y0(i), "y0");
            if (y0(i) < part_->domain_min())
                throw invalid_argument(detail::message("y0(", i, ") = ", y0(i), " is outside the resistance's domain"));
            lo_state_[static_cast<std::size_t>(i)].cell = hi_state_[static_cast<std::size_t>(i)].cell = part_->locate(y0(i));
        }
        // Every factor starts as "take the scalar path"; the first step fills them for its dt.
        cache_.assign(static_cast<std::size_t>((n + block - 1) / block), cache_block{});
        scratch_.assign(3 * static_cast<std::size_t>(block), T(0));
        table_.reserve(part_->size());
        max_events_ = o.max_segments;
    }

    /// Advances every ship by dt with its forcing held constant over the step.
    void step(T dt, const array& force) {
        if (!(dt > T(0)) || !detail::is_finite(dt)) throw invalid_argument(detail::message("dt = ", dt, " must be finite and > 0"));
        if (force.size() != lo_.size())
            throw invalid_argument(detail::message("fleet::step: ", force.size(), " forcing values for ", lo_.size(), " ships"));
        if (!detail::all_finite(force.data(), force.size())) throw invalid_argument(detail::message("fleet::step: a forcing value at t = ", t_, " is not finite"));
        if (dt != dt_) {
            dt_ = dt;
            rebuild_table();
            for (Eigen::Index i = 0; i < size(); ++i) {
                refresh(bound::lower, i);
                refresh(bound::upper, i);
            }
        }
        slow_ = 0;
        const int n = static_cast<int>(size());
        T* old_lo = scratch_.data();
        T* old_hi = old_lo + block;
        T* flag = old_hi + block;
        for (int start = 0, b = 0; start < n; start += block, ++b) {
            const int m = std::min(block, n - start);
            cache_block& c = cache_[static_cast<std::size_t>(b)];
            const bool flagged = m == block ? pass<true>(m, force.data() + start, start, c, old_lo, old_hi, flag)
                                            : pass<false>(m, force.data() + start, start, c, old_lo, old_hi, flag);
            if (!flagged) continue;
            for (int i = 0; i < m; ++i)
                if (flag[i] != T(0)) scalar_step(start + i, old_lo[i], old_hi[i], dt, force(start + i));
        }
        t_ += dt;
    }

    [[nodiscard]] T time() const noexcept { return t_; }
    [[nodiscard]] const array& lower() const noexcept { return lo_; }
    [[nodiscard]] const array& upper() const noexcept { return hi_; }
    [[nodiscard]] array mid() const { return (lo_ + hi_) / T(2); }
    [[nodiscard]] array width() const { return hi_ - lo_; }
    [[nodiscard]] Eigen::Index size() const noexcept { return lo_.size(); }
    /// Creates the sub-intervals covering [y_lo, y_hi] now, so that steps inside never allocate.
    void prebuild(T y_lo, T y_hi) {
        part_->cover(y_lo, y_hi);
        table_.reserve(part_->size()); // the first step fills the table without allocating
        if (dt_ > T(0)) extend_table();
    }
    [[nodiscard]] std::size_t intervals() const noexcept { return part_->size(); }
    /// How many ship-bounds took the scalar path in the last step (crossings, holds, floors).
    [[nodiscard]] Eigen::Index slow_last_step() const noexcept { return slow_; }

private:
    /// What a bound's future depends on besides its value and the time (tracker::state).
    struct bound_state {
        int cell = 0, hold_lo = 0, hold_hi = 0;
        bool holding = false, domain_hold = false;
    };
    /// The step factors of `block` ships, lower bound then upper bound, field by field
    /// (detail::fleet_field). Levels (-inf, +inf) send a ship to the scalar path.
    struct alignas(64) cache_block {
        T side[2][detail::ff_count * block];
        cache_block() {
            for (auto& s : side)
                for (int i = 0; i < block; ++i) {
                    for (int k = 0; k < detail::ff_count; ++k) s[k * block + i] = T(0);
                    s[detail::ff_up * block + i] = -detail::infinity<T>;
                    s[detail::ff_down * block + i] = detail::infinity<T>;
                }
        }
    };
    /// The step factors of one cell for the current dt (what tracker::step_cache holds).
    struct cell_factors {
        T decay, integral, up, dn;
        T shift[2]; // lower, upper
        bool floor; // the cell at the bottom of the domain: the full logic only
    };

    template <bool Full>
    bool pass(int m, const T* force, int start, const cache_block& c, T* old_lo, T* old_hi, T* flag) noexcept {
        return detail::fleet_fast_pass<T, block, Full>(m, force, lo_.data() + start, hi_.data() + start, c.side[0], c.side[1], old_lo, old_hi,
                                                       flag);
    }

    static constexpr int side_index(bound b) noexcept { return b == bound::lower ? 0 : 1; }

    /// The factors of every cell of the partition for dt_. Cells are only ever added (at either
    /// end), so entries stay valid until dt changes; new cells are appended as they appear.
    void rebuild_table() {
        table_.clear(); // keeps the capacity: a change of dt allocates nothing
        extend_table();
    }
    void extend_table() {
        const int first = part_->first_index();
        const int end = first + static_cast<int>(part_->size());
        if (table_.empty()) table_first_ = first;
        if (first < table_first_) {
            table_.insert(table_.begin(), static_cast<std::size_t>(table_first_ - first), cell_factors{});
            for (int k = first; k < table_first_; ++k) table_[static_cast<std::size_t>(k - first)] = factors_of(k);
            table_first_ = first;
        }
        for (int k = table_first_ + static_cast<int>(table_.size()); k < end; ++k) table_.push_back(factors_of(k));
    }
    [[nodiscard]] cell_factors factors_of(int k) const {
        const detail::cell<T>& c = part_->at(k);
        const auto [e, i0] = detail::decay_and_integral(c.slope, dt_);
        return {e, i0, c.level_up(), c.level_down(), {-c.intercept(bound::lower), -c.intercept(bound::upper)}, !part_->has_below(k)};
    }
    const cell_factors& factors(int k) {
        if (k < table_first_ || k - table_first_ >= static_cast<int>(table_.size())) extend_table();
        return table_[static_cast<std::size_t>(k - table_first_)];
    }

    /// Copies the factors of ship i's cell into its slot of the block cache.
    void refresh(bound b, Eigen::Index i) {
        using std::abs;
        using std::max;
        const int s = side_index(b);
        const bound_state& st = (s == 0 ? lo_state_ : hi_state_)[static_cast<std::size_t>(i)];
        const cell_factors& k = factors(st.cell);
        const bool fast = !st.holding && !k.floor;
        T* c = cache_[static_cast<std::size_t>(i / block)].side[s] + i % block;
        c[detail::ff_decay * block] = k.decay;
        c[detail::ff_decay_max * block] = max(T(1), k.decay);
        c[detail::ff_integral * block] = k.integral;
        c[detail::ff_shift * block] = k.shift[s];
        c[detail::ff_abs_shift * block] = abs(k.shift[s]);
        c[detail::ff_up * block] = fast ? k.up : -detail::infinity<T>;
        c[detail::ff_down * block] = fast ? k.dn : detail::infinity<T>;
    }

    /// Ship i from its values before the step, exactly as stepper::step does it.
    void scalar_step(int i, T y_lo, T y_hi, T dt, T force) {
        lo_(i) = y_lo;
        hi_(i) = y_hi;
        for (const bound b : {bound::lower, bound::upper}) {
            const int s = side_index(b);
            bound_state& st = (s == 0 ? lo_state_ : hi_state_)[static_cast<std::size_t>(i)];
            T& y = s == 0 ? lo_(i) : hi_(i);
            tracker_type tr(*part_, b, t_, y, st.cell);
            tr.load({t_, y, st.cell, st.hold_lo, st.hold_hi, st.holding, st.domain_hold});
            tr.max_events = max_events_;
            // The cell's factors from the table (the values try_constant_step would compute, no
            // exponential); left empty for the floor cell, whose check try_constant_step makes.
            typename tracker_type::step_cache sc;
            if (const cell_factors& k = factors(st.cell); !k.floor) sc = {st.cell, dt, k.decay, k.integral, k.shift[s], k.up, k.dn};
            if (!tr.try_constant_step(dt, force, sc)) {
                tr.advance(forcing::constant<T>{force}, t_ + dt);
                ++slow_;
            }
            const auto after = tr.save();
            y = after.y;
            st = {after.cell, after.hold_lo, after.hold_hi, after.holding, after.domain_hold};
            refresh(b, i);
        }
    }

    R r_;
    std::shared_ptr<partition_type> part_;
    array lo_, hi_;
    std::vector<bound_state> lo_state_, hi_state_;
    std::vector<cache_block> cache_;
    std::vector<T> scratch_; // old lower values, old upper values, flags: one block each
    std::vector<cell_factors> table_;
    int table_first_ = 0;
    T t_;
    T dt_ = T(-1);
    Eigen::Index slow_ = 0;
    std::size_t max_events_ = 50'000'000;
};

template <class R, class Derived>
fleet(R, const Eigen::ArrayBase<Derived>&, const options&) -> fleet<typename Derived::Scalar, R>;

} // namespace sectan
