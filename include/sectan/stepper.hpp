// sectan: the bracket as a state a fixed-step simulator advances step by step.
//
//   sectan::options o; o.width_tol = 1e-3;
//   auto st = sectan::stepper(sectan::power_law{d, 2.0}, /*y0*/ 5.0, o);  // t starts at 0
//   st.step(dt, F);                                                        // F held over the step
//   double lo = st.lower(), hi = st.upper();
//
// Each bound keeps its active line; a step under constant forcing costs three multiplies and adds
// and two comparisons while no edge is crossed (decay, its integral and the outward constant term
// for the current line and dt are cached: detail::constant_step), and falls back to the full
// crossing logic of the engine otherwise. What that step touches is kept inline and small (time,
// both values, dt and one cell's step factors: 88 bytes for double), so a std::vector of
// steppers of different hulls streams through contiguous memory; the resistance, options,
// partition and the two trackers sit behind one pointer and are only used when the bounds are in
// different cells, hold, cross or the dt changes (the trackers' time and values are then synced
// from the inline copy, so every result is bit for bit what the trackers alone compute). The
// partition of y is shared by copies of a stepper: it is append-only and path-independent (the
// same cells whatever order they are created in), so a copy growing it cannot change what another
// copy sees. Prebuild the speed range with prebuild() to keep every step free of allocation;
// growing a shared partition from several threads at once is not safe.
// Under the Riccati order (options.order, decided as solve decides for constant forcing) a step
// with both bounds in one Riccati cell is the cell's cached Moebius map for (F, dt) instead
// (engine/moebius.hpp; kept behind the pointer, so the inline state stays 88 bytes).
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/engine/checks.hpp>
#include <sectan/engine/engine.hpp>
#include <sectan/engine/moebius.hpp>
#include <sectan/forcing.hpp>
#include <sectan/options.hpp>
#include <sectan/state.hpp>

#include <memory>
#include <type_traits>

namespace sectan {

/// What try_step reports instead of throwing.
enum class step_status { ok, invalid_argument, domain_error, blow_up, failed };

template <class T, class R>
class stepper {
    using engine_type = detail::engine<T, R>;
    using partition_type = typename engine_type::partition_type;
    using tracker_type = typename engine_type::tracker_type;

public:
    /// A bracket at y(t0) = y0 (width 0). options as for sectan::solve.
    stepper(R r, T y0, const options& o = {}, T t0 = T(0))
        : cold_(std::make_unique<cold_state>(cold_state{std::move(r), o, {}, {}, {}, {}, {}, {}, {}})) {
        detail::require_finite_arg(t0, "t0");
        init(t0, y0, y0);
    }

    /// Another ship of the same hull starting at (t0, y0): shares the prototype's partition (and
    /// what prebuild() made), so a fleet of steppers builds the sub-intervals once.
    stepper(const stepper& prototype, T y0, T t0) : stepper(prototype) {
        cold_->engine.require_start(y0, "y0");
        detail::require_finite_arg(t0, "t0");
        seat(t0, y0, y0, cold_->engine.locate(y0));
    }

    /// The stepper whose state() was s, rebuilt with the resistance and options it had: steps on
    /// exactly as that one would (in another process too). Throws invalid_argument when s does not
    /// fit them (the partition they grow differs, a cell is missing, a value is not finite).
    stepper(R r, const options& o, const stepper_state<T>& s)
        : cold_(std::make_unique<cold_state>(cold_state{std::move(r), o, {}, {}, {}, {}, {}, {}, {}})) {
        cold_state& c = *cold_;
        engine_type e = detail::make_engine<T>(c.r, c.opts, T(3600), 0, detail::stepper_riccati<T, R>(c.opts));
        e.rebuild(s.partition);
        c.engine = std::move(e);
        c.lo = c.engine.import_bound(bound::lower, s.lower, "stepper state: lower");
        c.hi = c.engine.import_bound(bound::upper, s.upper, "stepper state: upper");
        if (!(s.lower.t == s.upper.t) || !(s.lower.y <= s.upper.y))
            throw invalid_argument(detail::message("stepper state: the bounds (t = ", s.lower.t, ", y = ", s.lower.y, ") and (t = ", s.upper.t,
                                                   ", y = ", s.upper.y, ") are not one bracket"));
        pull();
    }

    /// Advances by dt with the forcing F held constant over [t, t + dt].
    void step(T dt, T force) {
        check_step(dt, force);
        // Both bounds in one cell with factors for this dt: tracker::try_constant_step's
        // arithmetic and tests on the inline copy; anything else takes the trackers' path.
        // (try_constant_step's start test y in [y_min, y_max] needs no repeating: share_step made
        // it, and an end strictly between the levels lies inside the padded cell again.)
        if (dt == dt_) {
            const inline_step& s = step_;
            const T lo = detail::constant_step_end(y_lo_, s.decay, force, s.integral, s.k_lower);
            const T hi = detail::constant_step_end(y_hi_, s.decay, force, s.integral, s.k_upper);
            if (lo < s.up && lo > s.dn && hi < s.up && hi > s.dn) {
                y_lo_ = lo;
                y_hi_ = hi;
                t_ += dt;
                return;
            }
        } else if (dt_ == moebius_mode() && moebius_step(dt, force)) {
            return;
        }
        on_trackers([&](cold_state& c) {
            if (!try_constant(c.lo, c.lo_cache, c.lo_mob, dt, force)) c.lo.advance(forcing::constant<T>{force}, c.lo.time() + dt);
            if (!try_constant(c.hi, c.hi_cache, c.hi_mob, dt, force)) c.hi.advance(forcing::constant<T>{force}, c.hi.time() + dt);
        });
        share_step(dt);
    }
    /// Advances by dt with the forcing linear from f_start to f_end over the step.
    void step(T dt, T f_start, T f_end) {
        check_step(dt, f_start);
        detail::require_finite_arg(f_end, "f_end");
        step(dt, forcing::linear<T>{f_start, (f_end - f_start) / dt, time()});
    }
    /// Advances by dt under any closed-form forcing (sectan::forcing::*), breaks respected.
    template <ForcingModel F>
    void step(T dt, const F& f) {
        check_step(dt, T(0));
        const T t_end = time() + dt;
        on_trackers([&](cold_state& c) {
            c.lo.advance(f, t_end);
            c.hi.advance(f, t_end);
        });
    }
    /// As step(dt, F), but reports bad input or a failure as a status instead of throwing.
    [[nodiscard]] step_status try_step(T dt, T force) noexcept {
        try {
            step(dt, force);
            return step_status::ok;
        } catch (const sectan::invalid_argument&) {
            return step_status::invalid_argument;
        } catch (const sectan::domain_error&) {
            return step_status::domain_error;
        } catch (const sectan::blow_up_error&) {
            return step_status::blow_up;
        } catch (...) {
            return step_status::failed;
        }
    }

    [[nodiscard]] T time() const noexcept { return t_; }
    [[nodiscard]] T lower() const noexcept { return y_lo_; }
    [[nodiscard]] T upper() const noexcept { return y_hi_; }
    [[nodiscard]] T mid() const noexcept { return (lower() + upper()) / T(2); }
    [[nodiscard]] T width() const noexcept { return upper() - lower(); }
    [[nodiscard]] const R& resistance() const noexcept { return cold_->r; }

    /// Changes the resistance (e.g. a sea-state change alters d and l): both bounds keep their
    /// values, which still bracket the true state, and continue on lines of the new resistance.
    void set_resistance(R r) {
        cold_->r = std::move(r);
        const T t = time(), lo = lower(), hi = upper();
        init(t, lo, hi);
    }

    /// Creates the sub-intervals covering [y_lo, y_hi] now, so that steps inside never allocate.
    void prebuild(T y_lo, T y_hi) { cold_->engine.cells().cover(y_lo, y_hi); }
    [[nodiscard]] std::size_t intervals() const noexcept { return cold_->engine.cells().size(); }

    /// The full state: restoring it and stepping on gives exactly what stepping on from here gives.
    struct checkpoint_type {
        std::shared_ptr<partition_type> part;
        R resistance;
        typename tracker_type::state lower, upper;
    };
    [[nodiscard]] checkpoint_type checkpoint() const {
        auto lo = cold_->lo.save(), hi = cold_->hi.save();
        lo.t = hi.t = t_;
        lo.y = y_lo_;
        hi.y = y_hi_;
        return {cold_->engine.shared(), cold_->r, lo, hi};
    }
    void restore(const checkpoint_type& c) {
        cold_state& k = *cold_;
        k.engine.adopt(c.part);
        k.r = c.resistance;
        k.lo.rebind(k.engine.cells());
        k.hi.rebind(k.engine.cells());
        k.lo.load(c.lower);
        k.hi.load(c.upper);
        k.lo_cache = {};
        k.hi_cache = {};
        k.lo_mob = {};
        k.hi_mob = {};
        pull();
    }

    /// The state as plain values (sectan::stepper_state): stepper(resistance(), options, state())
    /// continues bit for bit.
    [[nodiscard]] stepper_state<T> state() const {
        const auto c = checkpoint();
        return {cold_->engine.extent(), engine_type::export_bound(c.lower), engine_type::export_bound(c.upper)};
    }

    stepper(const stepper& o)
        : t_(o.t_), y_lo_(o.y_lo_), y_hi_(o.y_hi_), dt_(o.dt_), step_(o.step_), cold_(std::make_unique<cold_state>(*o.cold_)) {}
    stepper(stepper&&) noexcept = default;
    stepper& operator=(const stepper& o) { return *this = stepper(o); }
    stepper& operator=(stepper&&) noexcept = default;
    ~stepper() = default;

private:
    /// What the constant step does not touch: used on the trackers' path only.
    struct cold_state {
        R r;
        options opts;
        engine_type engine;    // copies share its partition
        tracker_type lo, hi;   // seated on engine's partition; time and value synced from the stepper
        typename tracker_type::step_cache lo_cache, hi_cache;
        detail::moebius_cache<T> lo_mob, hi_mob; // the Riccati order's step (lo_mob also the shared one)
    };

    /// Runs fn on the trackers with their time and values set from the inline copy, and copies
    /// the result back (also when fn throws: the state is then what the trackers reached).
    template <class Fn>
    void on_trackers(Fn&& fn) {
        cold_state& c = *cold_;
        for (auto* tr : {&c.lo, &c.hi}) {
            auto s = tr->save();
            s.t = t_;
            s.y = tr == &c.lo ? y_lo_ : y_hi_;
            tr->load(s);
        }
        dt_ = T(-1);
        try {
            fn(c);
        } catch (...) {
            pull();
            throw;
        }
        pull();
    }
    void pull() noexcept {
        t_ = cold_->lo.time();
        y_lo_ = cold_->lo.value();
        y_hi_ = cold_->hi.value();
        dt_ = T(-1);
    }
    /// Enables the inline step for dt when both bounds move in one cell that has one below, from
    /// values inside the padded cell (what try_constant_step requires); its factors are the ones
    /// try_constant_step caches.
    void share_step(T dt) {
        cold_state& c = *cold_;
        const int k = c.lo.cell_index();
        if (c.lo.holding() || c.hi.holding() || c.hi.cell_index() != k || !c.engine.cells().has_below(k)) return;
        if (const detail::cell<T>& ck = c.engine.cells().at(k); ck.q2 != T(0)) { // a Riccati cell: moebius_step
            if (y_lo_ >= ck.padded_lo() && y_lo_ <= ck.padded_hi() && y_hi_ >= ck.padded_lo() && y_hi_ <= ck.padded_hi()) dt_ = moebius_mode();
            return;
        }
        if (c.lo_cache.cell != k || c.lo_cache.dt != dt) c.lo_cache = {k, dt, detail::constant_step_of(c.engine.cells().at(k), dt)};
        const detail::constant_step<T>& s = c.lo_cache.step;
        if (!(y_lo_ >= s.y_min && y_lo_ <= s.y_max && y_hi_ >= s.y_min && y_hi_ <= s.y_max)) return;
        step_ = {s.decay, s.integral, s.k_lower, s.k_upper, s.up, s.dn};
        dt_ = dt;
    }
    /// Both bounds in one Riccati cell (dt_ == moebius_mode(), set by share_step): the cached
    /// Moebius step of that cell for (force, dt), exactly what try_moebius_step computes on the
    /// trackers' path. False when the trackers must run (a level crossed, no usable allowance).
    bool moebius_step(T dt, T force) {
        if constexpr (std::is_floating_point_v<T>) {
            cold_state& c = *cold_;
            detail::moebius_cache<T>& m = c.lo_mob;
            if (const int k = c.lo.cell_index(); m.cell != k || m.dt != dt || !(m.force == force))
                m = {k, dt, force, detail::moebius_step_of(c.engine.cells().at(k), force, dt)};
            const detail::moebius_step<T>& s = m.step;
            if (!s.usable) return false;
            const T lo = detail::moebius_end(y_lo_, s.lower, T(-1)), hi = detail::moebius_end(y_hi_, s.upper, T(1));
            if (!(lo < s.up && lo > s.dn && hi < s.up && hi > s.dn)) return false;
            y_lo_ = lo;
            y_hi_ = hi;
            t_ += dt;
            return true;
        } else {
            (void)dt;
            (void)force;
            return false;
        }
    }
    /// One bound's O(1) step on the trackers' path: the Moebius step in a Riccati cell, else the
    /// linear constant step.
    bool try_constant(tracker_type& tr, typename tracker_type::step_cache& lc, detail::moebius_cache<T>& mc, T dt, T force) {
        if constexpr (std::is_floating_point_v<T>)
            if (cold_->engine.cells().at(tr.cell_index()).q2 != T(0)) return detail::try_moebius_step(tr, cold_->engine.cells(), dt, force, mc);
        (void)mc;
        return tr.try_constant_step(dt, force, lc);
    }
    /// dt_ when both bounds move in one Riccati cell (no dt is negative).
    static T moebius_mode() noexcept { return T(-2); }

    /// The engine for the resistance (a new partition), the bounds at (t0, [y_lo, y_hi]).
    void init(T t0, T y_lo, T y_hi) {
        cold_state& c = *cold_;
        // The time scale only enters the strip measure where R' is tiny (options.horizon).
        engine_type e = detail::make_engine<T>(c.r, c.opts, T(3600), 0, detail::stepper_riccati<T, R>(c.opts));
        e.require_start(y_lo, "y0");
        const int k = e.start(y_lo, T(0));
        c.engine = std::move(e);
        seat(t0, y_lo, y_hi, k, c.engine.locate(y_hi));
    }
    void seat(T t0, T y_lo, T y_hi, int k_lo, int k_hi) {
        cold_state& c = *cold_;
        c.lo = c.engine.bound_at(bound::lower, t0, y_lo, k_lo);
        c.hi = c.engine.bound_at(bound::upper, t0, y_hi, k_hi);
        c.lo_cache = {};
        c.hi_cache = {};
        c.lo_mob = {};
        c.hi_mob = {};
        pull();
    }
    void seat(T t0, T y_lo, T y_hi, int k) { seat(t0, y_lo, y_hi, k, k); }
    void check_step(T dt, T force) const {
        detail::require_step(dt);
        if (!detail::is_finite(force)) throw invalid_argument(detail::message("forcing F = ", force, " at t = ", time(), " is not finite"));
    }

    /// detail::constant_step without the padded cell (tested once, in share_step).
    struct inline_step {
        T decay, integral, k_lower, k_upper, up, dn;
    };
    // Inline: what a constant step reads and writes.
    T t_ = T(0), y_lo_ = T(0), y_hi_ = T(0);
    T dt_ = T(-1);       // step_ is for this dt (-1: use the trackers, -2: moebius_step)
    inline_step step_{}; // both bounds' cell for dt_
    std::unique_ptr<cold_state> cold_;
};

template <class R, class T>
stepper(R, T, const options&) -> stepper<T, R>;
template <class R, class T>
stepper(R, T) -> stepper<T, R>;
template <class R, class T>
stepper(R, const options&, const stepper_state<T>&) -> stepper<T, R>;

} // namespace sectan
