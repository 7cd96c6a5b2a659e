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
// crossing logic of the engine otherwise. The partition of y is
// shared by copies of a stepper: it is append-only and path-independent (the same cells whatever
// order they are created in), so a copy growing it cannot change what another copy sees. Prebuild
// the speed range with prebuild() to keep every step free of allocation; growing a shared
// partition from several threads at once is not safe.
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/engine/checks.hpp>
#include <sectan/engine/engine.hpp>
#include <sectan/forcing.hpp>
#include <sectan/options.hpp>
#include <sectan/state.hpp>

#include <memory>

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
    stepper(R r, T y0, const options& o = {}, T t0 = T(0)) : r_(std::move(r)), options_(o) {
        detail::require_finite_arg(t0, "t0");
        init(t0, y0, y0);
    }

    /// Another ship of the same hull starting at (t0, y0): shares the prototype's partition (and
    /// what prebuild() made), so a fleet of steppers builds the sub-intervals once.
    stepper(const stepper& prototype, T y0, T t0) : stepper(prototype) {
        engine_.require_start(y0, "y0");
        detail::require_finite_arg(t0, "t0");
        seat(t0, y0, y0, engine_.locate(y0));
    }

    /// The stepper whose state() was s, rebuilt with the resistance and options it had: steps on
    /// exactly as that one would (in another process too). Throws invalid_argument when s does not
    /// fit them (the partition they grow differs, a cell is missing, a value is not finite).
    stepper(R r, const options& o, const stepper_state<T>& s) : r_(std::move(r)), options_(o) {
        engine_type e = detail::make_engine<T>(r_, options_, T(3600));
        e.rebuild(s.partition);
        engine_ = std::move(e);
        lo_ = engine_.import_bound(bound::lower, s.lower, "stepper state: lower");
        hi_ = engine_.import_bound(bound::upper, s.upper, "stepper state: upper");
        if (!(s.lower.t == s.upper.t) || !(s.lower.y <= s.upper.y))
            throw invalid_argument(detail::message("stepper state: the bounds (t = ", s.lower.t, ", y = ", s.lower.y, ") and (t = ", s.upper.t,
                                                   ", y = ", s.upper.y, ") are not one bracket"));
    }

    /// Advances by dt with the forcing F held constant over [t, t + dt].
    void step(T dt, T force) {
        check_step(dt, force);
        if (!lo_.try_constant_step(dt, force, lo_cache_)) lo_.advance(forcing::constant<T>{force}, lo_.time() + dt);
        if (!hi_.try_constant_step(dt, force, hi_cache_)) hi_.advance(forcing::constant<T>{force}, hi_.time() + dt);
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
        lo_.advance(f, t_end);
        hi_.advance(f, t_end);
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

    [[nodiscard]] T time() const noexcept { return lo_.time(); }
    [[nodiscard]] T lower() const noexcept { return lo_.value(); }
    [[nodiscard]] T upper() const noexcept { return hi_.value(); }
    [[nodiscard]] T mid() const noexcept { return (lower() + upper()) / T(2); }
    [[nodiscard]] T width() const noexcept { return upper() - lower(); }
    [[nodiscard]] const R& resistance() const noexcept { return r_; }

    /// Changes the resistance (e.g. a sea-state change alters d and l): both bounds keep their
    /// values, which still bracket the true state, and continue on lines of the new resistance.
    void set_resistance(R r) {
        r_ = std::move(r);
        const T t = time(), lo = lower(), hi = upper();
        init(t, lo, hi);
    }

    /// Creates the sub-intervals covering [y_lo, y_hi] now, so that steps inside never allocate.
    void prebuild(T y_lo, T y_hi) { engine_.cells().cover(y_lo, y_hi); }
    [[nodiscard]] std::size_t intervals() const noexcept { return engine_.cells().size(); }

    /// The full state: restoring it and stepping on gives exactly what stepping on from here gives.
    struct checkpoint_type {
        std::shared_ptr<partition_type> part;
        R resistance;
        typename tracker_type::state lower, upper;
    };
    [[nodiscard]] checkpoint_type checkpoint() const { return {engine_.shared(), r_, lo_.save(), hi_.save()}; }
    void restore(const checkpoint_type& c) {
        engine_.adopt(c.part);
        r_ = c.resistance;
        lo_.rebind(engine_.cells());
        hi_.rebind(engine_.cells());
        lo_.load(c.lower);
        hi_.load(c.upper);
        lo_cache_ = {};
        hi_cache_ = {};
    }

    /// The state as plain values (sectan::stepper_state): stepper(resistance(), options, state())
    /// continues bit for bit.
    [[nodiscard]] stepper_state<T> state() const {
        return {engine_.extent(), engine_type::export_bound(lo_.save()), engine_type::export_bound(hi_.save())};
    }

private:
    /// The engine for r_ (a new partition), the bounds at (t0, [y_lo, y_hi]).
    void init(T t0, T y_lo, T y_hi) {
        // The time scale only enters the strip measure where R' is tiny (options.horizon).
        engine_type e = detail::make_engine<T>(r_, options_, T(3600));
        e.require_start(y_lo, "y0");
        const int k = e.start(y_lo, T(0));
        engine_ = std::move(e);
        seat(t0, y_lo, y_hi, k, engine_.locate(y_hi));
    }
    void seat(T t0, T y_lo, T y_hi, int k_lo, int k_hi) {
        lo_ = engine_.bound_at(bound::lower, t0, y_lo, k_lo);
        hi_ = engine_.bound_at(bound::upper, t0, y_hi, k_hi);
        lo_cache_ = {};
        hi_cache_ = {};
    }
    void seat(T t0, T y_lo, T y_hi, int k) { seat(t0, y_lo, y_hi, k, k); }
    void check_step(T dt, T force) const {
        detail::require_step(dt);
        if (!detail::is_finite(force)) throw invalid_argument(detail::message("forcing F = ", force, " at t = ", time(), " is not finite"));
    }

    R r_;
    options options_;
    engine_type engine_;   // copies share its partition
    tracker_type lo_, hi_; // seated on engine_'s partition
    typename tracker_type::step_cache lo_cache_, hi_cache_;
};

template <class R, class T>
stepper(R, T, const options&) -> stepper<T, R>;
template <class R, class T>
stepper(R, T) -> stepper<T, R>;
template <class R, class T>
stepper(R, const options&, const stepper_state<T>&) -> stepper<T, R>;

} // namespace sectan
