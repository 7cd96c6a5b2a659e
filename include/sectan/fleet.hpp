// sectan: N ships of one hull stepped at once, structure of arrays.
//
//   sectan::fleet f(sectan::power_law{d, 2.0}, y0 /* Eigen array, one per ship */, o);
//   f.step(dt, thrust_over_mass);     // Eigen array: forcing held over the step, per ship
//   f.lower(), f.upper()              // Eigen arrays
//
// A step runs block by block (fleet::block ships each). Pass 1 over a block is one branch-free
// loop the compiler vectorises (detail::fleet_fast_pass): for every ship whose two bounds move in
// the same cell (nearly all: the bracket is far narrower than a cell) it applies the constant-step
// closed form of tracker::try_constant_step to both bounds, y e + (F i0 + k), with the step
// factors of that cell (decay, its integral, the outward constant terms of both bounds, the
// switching levels; detail::constant_step). It writes the results in place, except for the ships
// whose lower end value is not above the lower level or whose upper end value is not below the
// upper level: those keep their values and are flagged. Pass 2, once pass 1 has run over all
// blocks, redoes the flagged ships from their values before the step with exactly what
// stepper::step runs (try_constant_step, then the full crossing logic), so a fleet gives bit for
// bit the results of N single steppers.
// Ships whose bounds sit in different cells, hold on an edge or sit in the cell at the bottom of
// the domain are kept on a list that pass 2 steps every time (pass 1 gives them zero factors and
// levels (-inf, +inf): never flagged, so they do not make pass 1 search their block; their
// values are kept aside and put back before pass 2). A forcing that is not finite throws before
// any ship moves: one vectorised check over the forcing runs first.
//
// The step factors depend only on the cell and dt: they are computed once per cell (for the
// current dt) into a table. Pass 1 reads them either from a copy per ship (fleet_layout::per_ship:
// contiguous loads, 40 bytes a ship; best while that fits in the cache) or through a 4-byte cell
// index per ship (fleet_layout::per_cell: gathered loads; best for large fleets). Pass 1 is bound
// by the bytes it moves, hence float levels (detail::level_above) and values updated in place (no
// second pair of arrays to write, whose lines the cache would first have to fetch).
// docs/benchmarks.md ("Stepper and fleet benchmarks") has the measurements.
#pragma once

#include <sectan/detail/fleet_pass.hpp>
#include <sectan/stepper.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

namespace sectan {

/// Where a fleet keeps the step factors its pass 1 reads (see fleet's constructor).
enum class fleet_layout {
    automatic, ///< per_ship up to fleet::per_ship_limit ships, per_cell above
    per_ship,  ///< each ship has its own copy (40 bytes: contiguous loads, the most bytes)
    per_cell,  ///< ships hold a 4-byte cell index; one table per cell (gathered loads, few bytes)
};

template <class T, class R>
class fleet {
    using partition_type = detail::partition<T, R>;
    using tracker_type = detail::tracker<T, R>;
    using array = Eigen::Array<T, Eigen::Dynamic, 1>;

public:
    /// Ships per block of pass 1 (the per_ship layout keeps its factors block by block).
    static constexpr int block = 128;
    /// fleet_layout::automatic picks per_ship up to this many ships: their factors (40 bytes a
    /// ship, 80 bytes a ship in all with the values) then stay in a 2 MB L2, where contiguous loads
    /// beat gathers; above, the compact per-cell layout reads 4 bytes of factors a ship instead
    /// (crossover measured between 24,000 and 32,000 ships, docs/benchmarks.md).
    static constexpr Eigen::Index per_ship_limit = 24000;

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
            slot_.assign(static_cast<std::size_t>(n), 0);
        else
            cache_.assign(static_cast<std::size_t>((n + block - 1) / block), cache_block{});
        flag_.assign(static_cast<std::size_t>(block), T(0));
        flagged_.assign(static_cast<std::size_t>(n), 0);
        listed_values_.assign(static_cast<std::size_t>(2 * n), T(0));
        // Slot 0 for every ship, so all are on the scalar list until the first step refreshes them.
        listed_.resize(static_cast<std::size_t>(n));
        list_at_.resize(static_cast<std::size_t>(n));
        for (Eigen::Index i = 0; i < n; ++i) listed_[static_cast<std::size_t>(i)] = list_at_[static_cast<std::size_t>(i)] = static_cast<int>(i);
        reserve_table();
        max_events_ = o.max_segments;
    }

    /// Advances every ship by dt with its forcing held constant over the step. A forcing that is
    /// not finite throws before any ship moves. force may be lower() or upper() itself.
    void step(T dt, const array& force) {
        if (!(dt > T(0)) || !detail::is_finite(dt)) throw invalid_argument(detail::message("dt = ", dt, " must be finite and > 0"));
        if (force.size() != lo_.size())
            throw invalid_argument(detail::message("fleet::step: ", force.size(), " forcing values for ", lo_.size(), " ships"));
        const int n = static_cast<int>(size());
        if (!detail::all_finite(force.data(), n))
            for (int i = 0; i < n; ++i)
                if (!detail::is_finite(force(i)))
                    throw invalid_argument(detail::message("fleet::step: force(", i, ") = ", force(i), " at t = ", t_, " is not finite"));
        if (dt != dt_) {
            dt_ = dt;
            rebuild_table();
            for (Eigen::Index i = 0; i < size(); ++i) refresh(i, lo_(i), hi_(i));
        }
        slow_ = 0;
        int flagged = 0;
        // Pass 1 overwrites the listed ships' values (zero factors): kept aside, put back below.
        const std::size_t listed = listed_.size();
        for (std::size_t k = 0; k < listed; ++k) {
            listed_values_[2 * k] = lo_(listed_[k]);
            listed_values_[2 * k + 1] = hi_(listed_[k]);
        }
        // Eigen aligns its arrays to 16 bytes unless told not to (EIGEN_MAX_ALIGN_BYTES = 0).
        const bool aligned = ((address(force.data()) | address(lo_.data()) | address(hi_.data())) & 15u) == 0;
        for (int start = 0; start < n; start += block) {
            const int m = std::min(block, n - start);
            if (m == block)
                pass<true>(m, force.data() + start, start, aligned, flagged);
            else
                pass<false>(m, force.data() + start, start, aligned, flagged);
        }
        for (std::size_t k = 0; k < listed; ++k) {
            lo_(listed_[k]) = listed_values_[2 * k];
            hi_(listed_[k]) = listed_values_[2 * k + 1];
        }
        scalar_ = flagged + static_cast<Eigen::Index>(listed);
        // The listed ships first, from the back: one that leaves the list (refresh) is replaced
        // by the last entry, already stepped. Flagged ships that join the list in the loop after
        // this one are stepped there only.
        for (auto k = static_cast<std::ptrdiff_t>(listed_.size()) - 1; k >= 0; --k) {
            const int i = listed_[static_cast<std::size_t>(k)];
            scalar_step(i, dt, force(i));
        }
        for (int k = 0; k < flagged; ++k) {
            const int i = flagged_[static_cast<std::size_t>(k)];
            scalar_step(i, dt, force(i));
        }
        t_ += dt;
    }

    [[nodiscard]] T time() const noexcept { return t_; }
    /// The bounds of every ship (updated in place: the references and their data() stay valid).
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
    /// How many ship-bounds took the full logic in the last step (their constant step failed:
    /// crossings, holds, the domain floor).
    [[nodiscard]] Eigen::Index slow_last_step() const noexcept { return slow_; }
    /// How many ships the last step redid on the scalar path (pass 2): the flagged ones and those
    /// whose bounds sit in different cells or hold. Each costs about a single stepper's step.
    [[nodiscard]] Eigen::Index scalar_last_step() const noexcept { return scalar_; }

private:
    /// What a bound's future depends on besides its value and the time (tracker::state).
    struct bound_state {
        int cell = 0, hold_lo = 0, hold_hi = 0;
        bool holding = false, domain_hold = false;
    };
    /// per_ship layout: the step factors of `block` ships, factor by factor (detail::fleet_field),
    /// then their float levels, down then up. Initially slot 0's: zero factors, levels (-inf, +inf).
    struct alignas(64) cache_block {
        T f[detail::ff_count * block];
        float lv[2 * block];
        cache_block() {
            for (int i = 0; i < block; ++i) {
                for (int k = 0; k < detail::ff_count; ++k) f[k * block + i] = T(0);
                lv[i] = -std::numeric_limits<float>::infinity();
                lv[block + i] = std::numeric_limits<float>::infinity();
            }
        }
    };
    /// The table of step factors for dt_, one slot per cell of the partition (cell k in slot
    /// 1 + k - table_first_) and slot 0, the listed ships' (zero factors, float levels (-inf,
    /// +inf): pass 1 never flags them; exact levels (+inf, -inf): no cached factors). The first
    /// fields are laid out as detail::fleet_field; then the exact levels and the padded cell,
    /// where both bounds must start (detail::constant_step). Pass 1's float levels are in
    /// level_table_ (down, up).
    enum table_field : int {
        t_decay = detail::ff_decay,
        t_integral = detail::ff_integral,
        t_k_lower = detail::ff_k_lower,
        t_k_upper = detail::ff_k_upper,
        t_up = detail::ff_count,
        t_down,
        t_y_min,
        t_y_max,
        t_count
    };

    /// Pass 1 over the m ships of the block at start, in place (aligned: the SSE2 loop may run);
    /// the ships that leave their levels keep their values before the step and are appended to
    /// flagged_[flagged...].
    template <bool Full>
    void pass(int m, const T* force, int start, [[maybe_unused]] bool aligned, int& flagged) noexcept {
        T* y_lo = lo_.data() + start;
        T* y_hi = hi_.data() + start;
        auto run = [&](const auto& x) {
#if SECTAN_FLEET_SSE2
            if constexpr (std::is_same_v<T, double>)
                if (aligned) {
                    detail::fleet_fast_pass_sse2<block, Full>(m, force, y_lo, y_hi, x,
                                                              [&](int i) { flagged_[static_cast<std::size_t>(flagged++)] = start + i; });
                    return;
                }
#endif
            if (!detail::fleet_fast_pass<T, block, Full>(m, force, y_lo, y_hi, x, flag_.data())) return;
            for (int i = 0; i < m; ++i) // rare: find them
                if (flag_[static_cast<std::size_t>(i)] != T(0)) flagged_[static_cast<std::size_t>(flagged++)] = start + i;
        };
        if (per_cell_) {
            detail::fleet_per_cell<T> x{{}, level_table_[0].data(), level_table_[1].data(), slot_.data() + start};
            for (int k = 0; k < detail::ff_count; ++k) x.f[k] = table_[static_cast<std::size_t>(k)].data();
            run(x);
        } else {
            const cache_block& c = cache_[static_cast<std::size_t>(start / block)];
            run(detail::fleet_per_ship<T, block>{c.f, c.lv});
        }
    }

    void reserve_table() {
        each_column([&](auto& v) { v.reserve(part_->size() + 1); });
    }
    /// The factors of every cell of the partition for dt_. Cells are only ever added (at either
    /// end), so entries stay valid until dt changes; new cells are added as they appear.
    void rebuild_table() {
        each_column([](auto& v) { v.clear(); }); // keeps the capacity: a change of dt allocates nothing
        extend_table();
    }
    void extend_table() {
        const int first = part_->first_index();
        const int end = first + static_cast<int>(part_->size());
        if (table_[0].empty()) {
            table_first_ = first;
            each_column([](auto& v) { v.emplace_back(); });
            table_[t_up][0] = -detail::infinity<T>;
            table_[t_down][0] = detail::infinity<T>;
            level_table_[0][0] = -std::numeric_limits<float>::infinity();
            level_table_[1][0] = std::numeric_limits<float>::infinity();
        }
        if (first < table_first_) { // cells appeared below: every slot moves up (O(ships) per_cell; prebuild avoids it)
            const auto added = static_cast<std::size_t>(table_first_ - first);
            each_column([&](auto& v) { v.insert(v.begin() + 1, added, {}); });
            for (int k = first; k < table_first_; ++k) fill_slot(static_cast<std::size_t>(1 + k - first), k);
            if (per_cell_)
                for (auto& j : slot_) j += j > 0 ? static_cast<std::int32_t>(added) : 0;
            table_first_ = first;
        }
        for (int k = table_first_ + static_cast<int>(table_[0].size()) - 1; k < end; ++k) {
            each_column([](auto& v) { v.emplace_back(); });
            fill_slot(table_[0].size() - 1, k);
        }
    }
    /// The factors try_constant_step computes for cell k (levels (+inf, -inf) for the cell at
    /// the bottom of the domain, which only the full logic handles: refresh lists its ships).
    void fill_slot(std::size_t j, int k) {
        const detail::constant_step<T> c = detail::constant_step_of(part_->at(k), dt_);
        const bool floor = !part_->has_below(k);
        table_[t_decay][j] = c.decay;
        table_[t_integral][j] = c.integral;
        table_[t_k_lower][j] = c.k_lower;
        table_[t_k_upper][j] = c.k_upper;
        table_[t_up][j] = floor ? -detail::infinity<T> : c.up;
        table_[t_down][j] = floor ? detail::infinity<T> : c.dn;
        table_[t_y_min][j] = c.y_min;
        table_[t_y_max][j] = c.y_max;
        level_table_[0][j] = detail::level_above(table_[t_down][j]);
        level_table_[1][j] = detail::level_below(table_[t_up][j]);
    }
    /// Slot j's factors as fill_slot wrote them (detail::constant_step's fields are the table's).
    [[nodiscard]] detail::constant_step<T> table_step(std::size_t j) const noexcept {
        return {table_[t_decay][j], table_[t_integral][j], table_[t_k_lower][j], table_[t_k_upper][j],
                table_[t_up][j],    table_[t_down][j],     table_[t_y_min][j],   table_[t_y_max][j]};
    }
    /// Applies op to every column of the table (the exact factors and pass 1's float levels).
    template <class Op>
    void each_column(Op op) {
        for (auto& v : table_) op(v);
        for (auto& v : level_table_) op(v);
    }
    /// The table slot of cell k (the table grows to cover it first).
    std::size_t slot(int k) {
        if (table_[0].empty() || k < table_first_ || k - table_first_ + 1 >= static_cast<int>(table_[0].size())) extend_table();
        return static_cast<std::size_t>(1 + k - table_first_);
    }

    /// Points ship i at the factors of its cell when both bounds move in that cell from values
    /// inside it (what try_constant_step checks), else at slot 0 and on the scalar list.
    void refresh(Eigen::Index i, T y_lo, T y_hi) {
        const auto u = static_cast<std::size_t>(i);
        const bound_state &a = lo_state_[u], &b = hi_state_[u];
        std::size_t j = 0;
        if (!a.holding && !b.holding && a.cell == b.cell) {
            j = slot(a.cell);
            if (!(y_lo >= table_[t_y_min][j] && y_hi <= table_[t_y_max][j] && y_lo <= y_hi) || table_[t_up][j] == -detail::infinity<T>) j = 0;
        }
        list(static_cast<int>(i), j == 0);
        if (per_cell_) {
            slot_[u] = static_cast<std::int32_t>(j);
            return;
        }
        cache_block& c = cache_[u / block];
        const std::size_t at = u % block;
        for (int k = 0; k < detail::ff_count; ++k) c.f[static_cast<std::size_t>(k) * block + at] = table_[static_cast<std::size_t>(k)][j];
        c.lv[at] = level_table_[0][j];
        c.lv[block + at] = level_table_[1][j];
    }

    /// Ship i from its values before the step, exactly as stepper::step does it. Should a later
    /// ship throw, every ship's value still matches its state (pass 1 moved the others within
    /// their cells).
    void scalar_step(int i, T dt, T force) {
        for (const bound b : {bound::lower, bound::upper}) {
            const bool lower = b == bound::lower;
            bound_state& st = (lower ? lo_state_ : hi_state_)[static_cast<std::size_t>(i)];
            T& y = lower ? lo_(i) : hi_(i);
            tracker_type tr(*part_, b, t_, y, st.cell);
            tr.load({t_, y, st.cell, st.hold_lo, st.hold_hi, st.holding, st.domain_hold});
            tr.max_events = max_events_;
            // The cell's factors from the table (the values try_constant_step would compute, no
            // exponential); left empty for the floor cell, whose check try_constant_step makes.
            typename tracker_type::step_cache sc;
            if (const std::size_t j = slot(st.cell); table_[t_up][j] != -detail::infinity<T>) sc = {st.cell, dt, table_step(j)};
            if (!tr.try_constant_step(dt, force, sc)) {
                tr.advance(forcing::constant<T>{force}, t_ + dt);
                ++slow_;
            }
            const auto after = tr.save();
            y = after.y;
            st = {after.cell, after.hold_lo, after.hold_hi, after.holding, after.domain_hold};
        }
        refresh(i, lo_(i), hi_(i));
    }

    /// Puts ship i on the scalar list or takes it off (O(1): the last entry fills its place).
    void list(int i, bool on) noexcept {
        int& at = list_at_[static_cast<std::size_t>(i)];
        if (on == (at >= 0)) return;
        if (on) {
            at = static_cast<int>(listed_.size());
            listed_.push_back(i); // never reallocates: reserved for every ship
            return;
        }
        const int last = listed_.back();
        listed_[static_cast<std::size_t>(at)] = last;
        list_at_[static_cast<std::size_t>(last)] = at;
        listed_.pop_back();
        at = -1;
    }

    static std::uintptr_t address(const T* p) noexcept { return reinterpret_cast<std::uintptr_t>(p); }

    R r_;
    std::shared_ptr<partition_type> part_;
    array lo_, hi_; // the bounds, stepped in place
    std::vector<bound_state> lo_state_, hi_state_;
    bool per_cell_ = false;
    std::vector<cache_block> cache_;              // per_ship layout
    std::vector<std::int32_t> slot_;              // per_cell layout: each ship's table slot
    std::vector<T> flag_;                         // the generic pass 1's flags for one block
    std::vector<T> listed_values_;                // the listed ships' values during pass 1 (room for all)
    std::vector<int> flagged_;                    // the ships pass 2 redoes (room for all)
    std::vector<int> listed_;                     // the ships in slot 0, stepped by pass 2 every step
    std::vector<int> list_at_;                    // each ship's place in listed_ (-1: not listed)
    std::array<std::vector<T>, t_count> table_;
    std::array<std::vector<float>, 2> level_table_; // pass 1's levels, rounded inward: down, up
    int table_first_ = 0;
    T t_;
    T dt_ = T(-1);
    Eigen::Index slow_ = 0, scalar_ = 0;
    std::size_t max_events_ = 50'000'000;
};

template <class R, class Derived>
fleet(R, const Eigen::ArrayBase<Derived>&, const options&) -> fleet<typename Derived::Scalar, R>;
template <class R, class Derived>
fleet(R, const Eigen::ArrayBase<Derived>&, const options&, typename Derived::Scalar, fleet_layout) -> fleet<typename Derived::Scalar, R>;

} // namespace sectan

