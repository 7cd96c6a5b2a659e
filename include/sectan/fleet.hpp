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
// Under the Riccati order (options.order) ships in a Riccati cell stay on the scalar list: pass 2
// steps them with stepper's cached Moebius step (engine/moebius.hpp), one cache per ship-bound.
#pragma once

#include <sectan/engine/checks.hpp>
#include <sectan/engine/engine.hpp>
#include <sectan/fleet/detail/pass.hpp>
#include <sectan/fleet/detail/table.hpp>
#include <sectan/options.hpp>
#include <sectan/state.hpp>
#include <sectan/stepper.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>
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
    using engine_type = detail::engine<T, R>;
    using tracker_type = typename engine_type::tracker_type;
    using array = Eigen::Array<T, Eigen::Dynamic, 1>;
    using table_type = detail::step_table<T>;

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
        if (y0.size() == 0) throw invalid_argument("fleet: y0 is empty (no ships)");
        if (y0.size() > Eigen::Index(std::numeric_limits<int>::max() - block))
            throw invalid_argument(detail::message("fleet: ", y0.size(), " ships are too many"));
        // One shared partition, anchored at options.anchor (default: the first ship's y0): every
        // ship sees the same cells as a stepper with that anchor.
        engine_ = detail::make_engine<T>(r_, o, T(3600), 0, detail::stepper_riccati<T, R>(o));
        const Eigen::Index n = y0.size();
        const T dmin = engine_.cells().domain_min();
        for (Eigen::Index i = 0; i < n; ++i) // the check's name is built only for a bad value
            if (!detail::is_finite(y0(i)) || !(y0(i) >= dmin)) engine_.require_start(T(y0(i)), detail::message("y0(", i, ")"));
        (void)engine_.start(T(y0(0)), T(0));
        lo_ = y0;
        hi_ = y0;
        for (auto* s : {&lo_state_, &hi_state_}) s->assign(static_cast<std::size_t>(n), detail::line_state{});
        for (Eigen::Index i = 0; i < n; ++i)
            lo_state_[static_cast<std::size_t>(i)].cell = hi_state_[static_cast<std::size_t>(i)].cell = engine_.locate(y0(i));
        allocate(layout == fleet_layout::per_cell || (layout == fleet_layout::automatic && n > per_ship_limit));
    }

    /// The fleet whose state() was s, rebuilt with the resistance and options it had: steps on
    /// bit for bit as that one would. Throws invalid_argument when s does not fit them.
    fleet(R r, const options& o, const fleet_state<T>& s) : r_(std::move(r)), t_(s.t) {
        const std::size_t n = s.lower.size();
        if (n == 0 || s.upper.size() != n || n > std::size_t(std::numeric_limits<int>::max() - block))
            throw invalid_argument(detail::message("fleet state: ", n, " lower and ", s.upper.size(), " upper bounds"));
        detail::require_finite_arg(s.t, "fleet state: t");
        engine_ = detail::make_engine<T>(r_, o, T(3600), 0, detail::stepper_riccati<T, R>(o));
        engine_.rebuild(s.partition);
        lo_.resize(static_cast<Eigen::Index>(n));
        hi_.resize(static_cast<Eigen::Index>(n));
        for (auto* v : {&lo_state_, &hi_state_}) v->resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            for (const bound b : {bound::lower, bound::upper}) {
                const bound_state<T>& bs = (b == bound::lower ? s.lower : s.upper)[i];
                const auto name = detail::message("fleet state: ", b == bound::lower ? "lower" : "upper", "(", i, ")");
                if (!(bs.t == s.t)) throw invalid_argument(detail::message(name, ": t = ", bs.t, ", the fleet's t = ", s.t));
                const auto st = engine_.import_bound(b, bs, name.c_str()).save();
                (b == bound::lower ? lo_state_ : hi_state_)[i] = st;
                (b == bound::lower ? lo_ : hi_)(static_cast<Eigen::Index>(i)) = st.y;
            }
            if (!(lo_(static_cast<Eigen::Index>(i)) <= hi_(static_cast<Eigen::Index>(i))))
                throw invalid_argument(detail::message("fleet state: ship ", i, ": lower ", lo_(static_cast<Eigen::Index>(i)), " > upper ",
                                                       hi_(static_cast<Eigen::Index>(i))));
        }
        allocate(s.per_cell);
    }

    /// The state as plain values (sectan::fleet_state): fleet(resistance, options, state())
    /// continues bit for bit.
    [[nodiscard]] fleet_state<T> state() const {
        fleet_state<T> s{engine_.extent(), t_, {}, {}, per_cell_};
        for (auto [from, to] : {std::pair{&lo_state_, &s.lower}, std::pair{&hi_state_, &s.upper}}) {
            const array& y = from == &lo_state_ ? lo_ : hi_;
            to->reserve(from->size());
            for (std::size_t i = 0; i < from->size(); ++i) to->push_back(engine_type::export_bound({(*from)[i], t_, y(static_cast<Eigen::Index>(i))}));
        }
        return s;
    }

    /// Advances every ship by dt with its forcing held constant over the step. A forcing that is
    /// not finite throws before any ship moves. force may be lower() or upper() itself.
    void step(T dt, const array& force) {
        detail::require_step(dt);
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
    [[nodiscard]] const R& resistance() const noexcept { return r_; }
    /// Creates the sub-intervals covering [y_lo, y_hi] now, so that steps inside never allocate.
    void prebuild(T y_lo, T y_hi) {
        engine_.cells().cover(y_lo, y_hi);
        reserve_table(); // the first step fills the table without allocating
        if (dt_ > T(0)) extend_table();
    }
    [[nodiscard]] std::size_t intervals() const noexcept { return engine_.cells().size(); }
    /// The layout the fleet chose (fleet_layout::per_ship or per_cell).
    [[nodiscard]] fleet_layout layout() const noexcept { return per_cell_ ? fleet_layout::per_cell : fleet_layout::per_ship; }
    /// How many ship-bounds took the full logic in the last step (their constant step failed:
    /// crossings, holds, the domain floor).
    [[nodiscard]] Eigen::Index slow_last_step() const noexcept { return slow_; }
    /// How many ships the last step redid on the scalar path (pass 2): the flagged ones and those
    /// whose bounds sit in different cells or hold. Each costs about a single stepper's step.
    [[nodiscard]] Eigen::Index scalar_last_step() const noexcept { return scalar_; }

private:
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
            detail::fleet_per_cell<T> x{{}, table_.levels(0), table_.levels(1), slot_.data() + start};
            for (int k = 0; k < detail::ff_count; ++k) x.f[k] = table_.column(k);
            run(x);
        } else {
            const cache_block& c = cache_[static_cast<std::size_t>(start / block)];
            run(detail::fleet_per_ship<T, block>{c.f, c.lv});
        }
    }

    /// The layout's arrays for size() ships, each on the scalar path until the first step fills
    /// the factors for its dt.
    void allocate(bool per_cell) {
        const Eigen::Index n = size();
        per_cell_ = per_cell;
        // Every ship starts on the scalar path; the first step fills the factors for its dt.
        if (per_cell_)
            slot_.assign(static_cast<std::size_t>(n), 0);
        else
            cache_.assign(static_cast<std::size_t>((n + block - 1) / block), cache_block{});
        flag_.assign(static_cast<std::size_t>(block), T(0));
        mob_.assign(engine_.cells().riccati ? static_cast<std::size_t>(2 * n) : 0, {});
        flagged_.assign(static_cast<std::size_t>(n), 0);
        listed_values_.assign(static_cast<std::size_t>(2 * n), T(0));
        // Slot 0 for every ship, so all are on the scalar list until the first step refreshes them.
        listed_.resize(static_cast<std::size_t>(n));
        list_at_.resize(static_cast<std::size_t>(n));
        for (Eigen::Index i = 0; i < n; ++i) listed_[static_cast<std::size_t>(i)] = list_at_[static_cast<std::size_t>(i)] = static_cast<int>(i);
        reserve_table();
    }

    void reserve_table() { table_.reserve(engine_.cells().size()); }
    /// The factors of every cell of the partition for dt_ (table_ keeps its capacity).
    void rebuild_table() {
        table_.clear();
        extend_table();
    }
    void extend_table() {
        const std::size_t added = table_.extend(engine_.cells(), dt_);
        if (per_cell_ && added > 0) // O(ships); prebuild avoids it
            for (auto& j : slot_) j += j > 0 ? static_cast<std::int32_t>(added) : 0;
    }
    /// The table slot of cell k (the table grows to cover it first).
    std::size_t slot(int k) {
        if (!table_.covers(k)) extend_table();
        return table_.slot(k);
    }

    /// Points ship i at the factors of its cell when both bounds move in that cell from values
    /// inside it (what try_constant_step checks), else at slot 0 and on the scalar list.
    void refresh(Eigen::Index i, T y_lo, T y_hi) {
        const auto u = static_cast<std::size_t>(i);
        const detail::line_state &a = lo_state_[u], &b = hi_state_[u];
        std::size_t j = 0;
        if (!a.holding && !b.holding && a.cell == b.cell && engine_.cells().at(a.cell).q2 == T(0)) { // Riccati cells: pass 2
            j = slot(a.cell);
            if (!(y_lo >= table_.at(table_type::y_min, j) && y_hi <= table_.at(table_type::y_max, j) && y_lo <= y_hi) || !table_.usable(j)) j = 0;
        }
        list(static_cast<int>(i), j == 0);
        if (per_cell_) {
            slot_[u] = static_cast<std::int32_t>(j);
            return;
        }
        cache_block& c = cache_[u / block];
        const std::size_t at = u % block;
        for (int k = 0; k < detail::ff_count; ++k) c.f[static_cast<std::size_t>(k) * block + at] = table_.at(static_cast<typename table_type::field>(k), j);
        c.lv[at] = table_.level(0, j);
        c.lv[block + at] = table_.level(1, j);
    }

    /// Ship i from its values before the step, exactly as stepper::step does it. Should a later
    /// ship throw, every ship's value still matches its state (pass 1 moved the others within
    /// their cells).
    void scalar_step(int i, T dt, T force) {
        if constexpr (std::is_floating_point_v<T>)
            if (moebius_step(i, dt, force)) return; // still in its Riccati cell: still listed
        for (const bound b : {bound::lower, bound::upper}) {
            const bool lower = b == bound::lower;
            detail::line_state& st = (lower ? lo_state_ : hi_state_)[static_cast<std::size_t>(i)];
            T& y = lower ? lo_(i) : hi_(i);
            tracker_type tr = engine_.bound_at(b, t_, y, st.cell);
            tr.load({st, t_, y});
            bool done = false;
            if constexpr (std::is_floating_point_v<T>) {
                if (engine_.cells().at(st.cell).q2 != T(0)) // the Riccati order: stepper's Moebius step
                    done = detail::try_moebius_step(tr, engine_.cells(), dt, force, mob_[2 * static_cast<std::size_t>(i) + (lower ? 0 : 1)]);
                else
                    done = try_linear(tr, st.cell, dt, force);
            } else {
                done = try_linear(tr, st.cell, dt, force);
            }
            if (!done) {
                tr.advance(forcing::constant<T>{force}, t_ + dt);
                ++slow_;
            }
            const auto after = tr.save();
            y = after.y;
            st = after; // its line_state
        }
        refresh(i, lo_(i), hi_(i));
    }

    /// Ship i with both bounds moving in one Riccati cell: stepper::moebius_step's arithmetic on
    /// the ship's values (its lower bound's cache serves both, as the stepper's does). False when
    /// the trackers must run.
    bool moebius_step(int i, T dt, T force) {
        const auto u = static_cast<std::size_t>(i);
        const detail::line_state &a = lo_state_[u], &b = hi_state_[u];
        if (a.holding || b.holding || a.cell != b.cell || engine_.cells().at(a.cell).q2 == T(0) || !engine_.cells().has_below(a.cell))
            return false;
        detail::moebius_cache<T>& m = mob_[2 * u];
        if (m.cell != a.cell || m.dt != dt || !(m.force == force)) m = {a.cell, dt, force, detail::moebius_step_of(engine_.cells().at(a.cell), force, dt)};
        const detail::moebius_step<T>& s = m.step;
        const T y_lo = lo_(i), y_hi = hi_(i);
        if (!s.usable || !(y_lo >= s.y_min && y_lo <= s.y_max && y_hi >= s.y_min && y_hi <= s.y_max)) return false;
        const T lo = detail::moebius_end(y_lo, s.lower, T(-1)), hi = detail::moebius_end(y_hi, s.upper, T(1));
        if (!(lo < s.up && lo > s.dn && hi < s.up && hi > s.dn)) return false;
        lo_(i) = lo;
        hi_(i) = hi;
        return true;
    }

    /// tracker::try_constant_step with the cell's factors from the table (the values it would
    /// compute, no exponential); left empty for the floor cell, whose check try_constant_step makes.
    bool try_linear(tracker_type& tr, int cell, T dt, T force) {
        typename tracker_type::step_cache sc;
        if (const std::size_t j = slot(cell); table_.usable(j)) sc = {cell, dt, table_.step(j)};
        return tr.try_constant_step(dt, force, sc);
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
    engine_type engine_;
    array lo_, hi_; // the bounds, stepped in place
    std::vector<detail::line_state> lo_state_, hi_state_;
    bool per_cell_ = false;
    std::vector<cache_block> cache_;              // per_ship layout
    std::vector<std::int32_t> slot_;              // per_cell layout: each ship's table slot
    std::vector<T> flag_;                         // the generic pass 1's flags for one block
    std::vector<T> listed_values_;                // the listed ships' values during pass 1 (room for all)
    std::vector<int> flagged_;                    // the ships pass 2 redoes (room for all)
    std::vector<int> listed_;                     // the ships in slot 0, stepped by pass 2 every step
    std::vector<int> list_at_;                    // each ship's place in listed_ (-1: not listed)
    table_type table_; // the step factors of every cell for dt_
    std::vector<detail::moebius_cache<T>> mob_; // the Riccati order: each ship-bound's Moebius step (lower, upper)
    T t_;
    T dt_ = T(-1);
    Eigen::Index slow_ = 0, scalar_ = 0;
};

template <class R, class Derived>
fleet(R, const Eigen::ArrayBase<Derived>&, const options&) -> fleet<typename Derived::Scalar, R>;
template <class R, class Derived>
fleet(R, const Eigen::ArrayBase<Derived>&, const options&, typename Derived::Scalar, fleet_layout) -> fleet<typename Derived::Scalar, R>;
template <class R, class T>
fleet(R, const options&, const fleet_state<T>&) -> fleet<T, R>;

} // namespace sectan

