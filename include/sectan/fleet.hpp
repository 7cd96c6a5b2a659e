// sectan: N ships of one hull stepped at once, structure of arrays.
//
//   sectan::fleet f(sectan::power_law{d, 2.0}, y0 /* Eigen array, one per ship */, o);
//   f.step(dt, thrust_over_mass);     // Eigen array: forcing held over the step, per ship
//   f.lower(), f.upper()              // Eigen arrays
//
// A step runs block by block (fleet::block ships each). Pass 1 over a block is one branch-free
// loop the compiler vectorises (detail::fleet_fast_pass): for both bounds of every ship it applies
// the closed form and the outward rounding of tracker::try_constant_step, term for term, with the
// step factors of the bound's cell (decay, its integral, the line's shift, the switching levels).
// It writes every result in place, keeps the values it overwrote in a block-sized scratch, and
// flags the ships whose end value is not strictly between the levels of either bound. Pass 2
// restores the flagged ships of that block and runs exactly what stepper::step runs
// (try_constant_step, then the full crossing logic), so a fleet gives bit for bit the results of
// N single steppers. Bounds that hold on an edge or sit in the cell at the bottom of the domain
// get levels (-inf, +inf) in pass 1: always flagged, always scalar.
//
// The step factors depend only on the cell and dt: they are computed once per cell (for the
// current dt) into a table. Pass 1 reads them either from a copy per ship (fleet_layout::per_ship:
// contiguous loads, 112 bytes a ship; best while that fits in the cache) or through a 4-byte cell
// index per bound (fleet_layout::per_cell: gathered loads, 8 bytes a ship; best for large fleets).
// docs/benchmarks.md ("Stepper and fleet benchmarks") has the measurements behind both.
#pragma once

#include <sectan/stepper.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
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
// Unrolls the short vectorised reductions below (fewer loop instructions per ship).
#if defined(__GNUC__) || defined(__clang__)
#define SECTAN_UNROLL4 _Pragma("GCC unroll 4")
#else
#define SECTAN_UNROLL4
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
        SECTAN_UNROLL4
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
        for (; i + 128 <= n; i += 128) {
            SECTAN_UNROLL4
            for (int j = 0; j < 128; ++j) acc |= (std::bit_cast<U>(x[i + j]) & exponent) + step;
        }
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
/// from the factors instead of recomputed). Results are written in place; the values overwritten
/// go to old_lo/old_hi; flag[i] = 1 when ship i's end value of either bound is not strictly inside
/// its switching levels (then the caller restores it and takes the scalar path). One loop without
/// branches (no select: the overwritten values are kept instead), which the compiler vectorises.
/// Lo and Hi give factor k of ship i as lo(k, i): fleet_per_ship or fleet_per_cell.
/// Returns whether any ship is flagged.
template <class T, int Block, bool Full, class Lo, class Hi>
[[nodiscard]] inline bool fleet_fast_pass(int m, const T* SECTAN_RESTRICT force, T* SECTAN_RESTRICT y_lo, T* SECTAN_RESTRICT y_hi, const Lo lo,
                                          const Hi hi, T* SECTAN_RESTRICT old_lo, T* SECTAN_RESTRICT old_hi, T* SECTAN_RESTRICT flag) noexcept {
    using std::abs;
    const T u32 = T(32) * unit_roundoff<T>;
    const T tiny = std::numeric_limits<T>::min();
    if constexpr (Full) m = Block; // a constant trip count: vectorised even at -O2 (no epilogue)
    for (int i = 0; i < m; ++i) {
        const T f = force[i];
        // Lower bound (rounded down).
        const T a = y_lo[i];
        old_lo[i] = a;
        const T ga = f + lo(ff_shift, i);
        const T na = a * lo(ff_decay, i) + ga * lo(ff_integral, i);
        const T ra = u32 * (abs(a) * lo(ff_decay_max, i) + (abs(ga) + lo(ff_abs_shift, i)) * lo(ff_integral, i)) + tiny;
        y_lo[i] = na - ra;
        const bool ka = (na < lo(ff_up, i)) & (na > lo(ff_down, i));
        // Upper bound (rounded up).
        const T b = y_hi[i];
        old_hi[i] = b;
        const T gb = f + hi(ff_shift, i);
        const T nb = b * hi(ff_decay, i) + gb * hi(ff_integral, i);
        const T rb = u32 * (abs(b) * hi(ff_decay_max, i) + (abs(gb) + hi(ff_abs_shift, i)) * hi(ff_integral, i)) + tiny;
        y_hi[i] = nb + rb;
        const bool kb = (nb < hi(ff_up, i)) & (nb > hi(ff_down, i));
        flag[i] = (ka & kb) ? T(0) : T(1);
    }
    return any_flagged(flag, m);
}

/// Factors copied per ship: factor k of ship i of a block at p[k * Block + i] (contiguous loads).
template <class T, int Block>
struct fleet_per_ship {
    const T* SECTAN_RESTRICT p;
    [[nodiscard]] T operator()(int k, int i) const noexcept { return p[k * Block + i]; }
};
/// Factors shared by the ships of a cell: factor k of the cell in slot j at f[k][j]; ship i's slot
/// is slot[i] (loads gathered through the index; slot 0 sends the ship to the scalar path).
template <class T>
struct fleet_per_cell {
    const T* SECTAN_RESTRICT f[ff_count];
    const std::int32_t* SECTAN_RESTRICT slot;
    [[nodiscard]] T operator()(int k, int i) const noexcept { return f[k][slot[i]]; }
};

} // namespace detail

/// Where a fleet keeps the step factors its pass 1 reads (see fleet's constructor).
enum class fleet_layout {
    automatic, ///< per_ship up to fleet::per_ship_limit ships, per_cell above
    per_ship,  ///< each ship-bound has its own copy (14 values per ship: contiguous loads, the most bytes)
    per_cell,  ///< ships hold a 4-byte cell index per bound; one table per cell (gathered loads, few bytes)
};

template <class T, class R>
class fleet {
    using partition_type = detail::partition<T, R>;
    using tracker_type = detail::tracker<T, R>;
    using array = Eigen::Array<T, Eigen::Dynamic, 1>;

public:
    /// Ships per block of the step: pass 1 runs over a block, then pass 2 over its flagged ships.
    static constexpr int block = 128;
    /// fleet_layout::automatic picks per_ship up to this many ships: their factors (112 bytes a
    /// ship) then stay in a 2 MB cache, where contiguous loads beat gathers; above, the compact
    /// per-cell layout reads 8 bytes of factors a ship instead (measured in docs/benchmarks.md).
    static constexpr Eigen::Index per_ship_limit = 12000;

    /// N ships of one hull at y0 (one value a ship) at time t0, sharing one partition anchored at
    /// options.anchor (default: y0(0)); a stepper built with the same options and anchor gives ship
    /// i's bounds bit for bit.
    fleet(R r, const array& y0, const options& o = {}, T t0 = T(0), fleet_layout layout = fleet_layout::automatic)
        : r_(std::move(r)), t_(t0) {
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
        per_cell_ = layout == fleet_layout::per_cell || (layout == fleet_layout::automatic && n > per_ship_limit);
        // Every ship starts on the scalar path; the first step fills the factors for its dt.
        if (per_cell_)
            for (auto* s : {&lo_slot_, &hi_slot_}) s->assign(static_cast<std::size_t>(n), 0);
        else
            cache_.assign(static_cast<std::size_t>((n + block - 1) / block), cache_block{});
        scratch_.assign(3 * static_cast<std::size_t>(block), T(0));
        reserve_table();
        max_events_ = o.max_segments;
    }

    /// Advances every ship by dt with its forcing held constant over the step. A forcing that is
    /// not finite throws before any ship moves.
    void step(T dt, const array& force) {
        if (!(dt > T(0)) || !detail::is_finite(dt)) throw invalid_argument(detail::message("dt = ", dt, " must be finite and > 0"));
        if (force.size() != lo_.size())
            throw invalid_argument(detail::message("fleet::step: ", force.size(), " forcing values for ", lo_.size(), " ships"));
        if (!detail::all_finite(force.data(), force.size()))
            throw invalid_argument(detail::message("fleet::step: a forcing value at t = ", t_, " is not finite"));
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
        for (int start = 0; start < n; start += block) {
            const int m = std::min(block, n - start);
            const bool flagged = m == block ? pass<true>(m, force.data() + start, start, old_lo, old_hi, flag)
                                            : pass<false>(m, force.data() + start, start, old_lo, old_hi, flag);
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
        reserve_table(); // the first step fills the table without allocating
        if (dt_ > T(0)) extend_table();
    }
    [[nodiscard]] std::size_t intervals() const noexcept { return part_->size(); }
    /// The layout the fleet chose (fleet_layout::per_ship or per_cell).
    [[nodiscard]] fleet_layout layout() const noexcept { return per_cell_ ? fleet_layout::per_cell : fleet_layout::per_ship; }
    /// How many ship-bounds took the scalar path in the last step (crossings, holds, floors).
    [[nodiscard]] Eigen::Index slow_last_step() const noexcept { return slow_; }

private:
    /// What a bound's future depends on besides its value and the time (tracker::state).
    struct bound_state {
        int cell = 0, hold_lo = 0, hold_hi = 0;
        bool holding = false, domain_hold = false;
    };
    /// per_ship layout: the step factors of `block` ships, lower bound then upper bound, factor
    /// by factor (detail::fleet_field). Levels (-inf, +inf) send a ship to the scalar path.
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
    /// The table of step factors for dt_, one slot per cell of the partition (cell k in slot
    /// 1 + k - table_first_) and slot 0 with levels (-inf, +inf): the scalar path. The shift and
    /// |shift| differ between the bounds (the lower one follows the line above R).
    enum table_field : int { t_decay, t_decay_max, t_integral, t_up, t_down, t_shift_lo, t_abs_shift_lo, t_shift_hi, t_abs_shift_hi, t_count };

    template <bool Full>
    bool pass(int m, const T* force, int start, T* old_lo, T* old_hi, T* flag) noexcept {
        T* y_lo = lo_.data() + start;
        T* y_hi = hi_.data() + start;
        if (per_cell_) {
            detail::fleet_per_cell<T> lo{{}, lo_slot_.data() + start}, hi{{}, hi_slot_.data() + start};
            for (auto* x : {&lo, &hi}) {
                x->f[detail::ff_decay] = table_[t_decay].data();
                x->f[detail::ff_decay_max] = table_[t_decay_max].data();
                x->f[detail::ff_integral] = table_[t_integral].data();
                x->f[detail::ff_up] = table_[t_up].data();
                x->f[detail::ff_down] = table_[t_down].data();
            }
            lo.f[detail::ff_shift] = table_[t_shift_lo].data();
            lo.f[detail::ff_abs_shift] = table_[t_abs_shift_lo].data();
            hi.f[detail::ff_shift] = table_[t_shift_hi].data();
            hi.f[detail::ff_abs_shift] = table_[t_abs_shift_hi].data();
            return detail::fleet_fast_pass<T, block, Full>(m, force, y_lo, y_hi, lo, hi, old_lo, old_hi, flag);
        }
        const cache_block& c = cache_[static_cast<std::size_t>(start / block)];
        return detail::fleet_fast_pass<T, block, Full>(m, force, y_lo, y_hi, detail::fleet_per_ship<T, block>{c.side[0]},
                                                       detail::fleet_per_ship<T, block>{c.side[1]}, old_lo, old_hi, flag);
    }

    static constexpr int side_index(bound b) noexcept { return b == bound::lower ? 0 : 1; }

    void reserve_table() {
        for (auto& v : table_) v.reserve(part_->size() + 1);
    }
    /// The factors of every cell of the partition for dt_. Cells are only ever added (at either
    /// end), so entries stay valid until dt changes; new cells are added as they appear.
    void rebuild_table() {
        for (auto& v : table_) v.clear(); // keeps the capacity: a change of dt allocates nothing
        extend_table();
    }
    void extend_table() {
        const int first = part_->first_index();
        const int end = first + static_cast<int>(part_->size());
        if (table_[0].empty()) {
            table_first_ = first;
            for (auto& v : table_) v.push_back(T(0));
            table_[t_up][0] = -detail::infinity<T>;
            table_[t_down][0] = detail::infinity<T>;
        }
        if (first < table_first_) { // cells appeared below: every slot moves up (O(ships) per_cell; prebuild avoids it)
            const auto added = static_cast<std::size_t>(table_first_ - first);
            for (auto& v : table_) v.insert(v.begin() + 1, added, T(0));
            for (int k = first; k < table_first_; ++k) fill_slot(static_cast<std::size_t>(1 + k - first), k);
            if (per_cell_)
                for (auto* s : {&lo_slot_, &hi_slot_})
                    for (auto& j : *s) j += j > 0 ? static_cast<std::int32_t>(added) : 0;
            table_first_ = first;
        }
        for (int k = table_first_ + static_cast<int>(table_[0].size()) - 1; k < end; ++k) {
            for (auto& v : table_) v.push_back(T(0));
            fill_slot(table_[0].size() - 1, k);
        }
    }
    /// The factors try_constant_step computes for cell k (levels (-inf, +inf) for the cell at
    /// the bottom of the domain, which only the full logic handles).
    void fill_slot(std::size_t j, int k) {
        using std::abs;
        using std::max;
        const detail::cell<T>& c = part_->at(k);
        const auto [e, i0] = detail::decay_and_integral(c.slope, dt_);
        const bool floor = !part_->has_below(k);
        table_[t_decay][j] = e;
        table_[t_decay_max][j] = max(T(1), e);
        table_[t_integral][j] = i0;
        table_[t_up][j] = floor ? -detail::infinity<T> : c.level_up();
        table_[t_down][j] = floor ? detail::infinity<T> : c.level_down();
        table_[t_shift_lo][j] = -c.intercept(bound::lower);
        table_[t_abs_shift_lo][j] = abs(table_[t_shift_lo][j]);
        table_[t_shift_hi][j] = -c.intercept(bound::upper);
        table_[t_abs_shift_hi][j] = abs(table_[t_shift_hi][j]);
    }
    /// The table slot of cell k (the table grows to cover it first).
    std::size_t slot(int k) {
        if (table_[0].empty() || k < table_first_ || k - table_first_ + 1 >= static_cast<int>(table_[0].size())) extend_table();
        return static_cast<std::size_t>(1 + k - table_first_);
    }

    /// Points ship i's bound b at the factors of its cell, or at the scalar path while it holds.
    void refresh(bound b, Eigen::Index i) {
        const int s = side_index(b);
        const bound_state& st = (s == 0 ? lo_state_ : hi_state_)[static_cast<std::size_t>(i)];
        const std::size_t j = st.holding ? 0 : slot(st.cell);
        if (per_cell_) {
            (s == 0 ? lo_slot_ : hi_slot_)[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(j);
            return;
        }
        T* c = cache_[static_cast<std::size_t>(i / block)].side[s] + i % block;
        c[detail::ff_decay * block] = table_[t_decay][j];
        c[detail::ff_decay_max * block] = table_[t_decay_max][j];
        c[detail::ff_integral * block] = table_[t_integral][j];
        c[detail::ff_shift * block] = table_[s == 0 ? t_shift_lo : t_shift_hi][j];
        c[detail::ff_abs_shift * block] = table_[s == 0 ? t_abs_shift_lo : t_abs_shift_hi][j];
        c[detail::ff_up * block] = table_[t_up][j];
        c[detail::ff_down * block] = table_[t_down][j];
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
            if (const std::size_t j = slot(st.cell); table_[t_up][j] != -detail::infinity<T>)
                sc = {st.cell, dt, table_[t_decay][j], table_[t_integral][j], table_[s == 0 ? t_shift_lo : t_shift_hi][j], table_[t_up][j],
                      table_[t_down][j]};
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
    bool per_cell_ = false;
    std::vector<cache_block> cache_;              // per_ship layout
    std::vector<std::int32_t> lo_slot_, hi_slot_; // per_cell layout: each bound's table slot
    std::vector<T> scratch_;                      // old lower values, old upper values, flags: one block each
    std::array<std::vector<T>, t_count> table_;
    int table_first_ = 0;
    T t_;
    T dt_ = T(-1);
    Eigen::Index slow_ = 0;
    std::size_t max_events_ = 50'000'000;
};

template <class R, class Derived>
fleet(R, const Eigen::ArrayBase<Derived>&, const options&) -> fleet<typename Derived::Scalar, R>;
template <class R, class Derived>
fleet(R, const Eigen::ArrayBase<Derived>&, const options&, typename Derived::Scalar, fleet_layout) -> fleet<typename Derived::Scalar, R>;

} // namespace sectan

// Local to this header: do not leak the helper macros into user code.
#undef SECTAN_RESTRICT
#undef SECTAN_UNROLL4
