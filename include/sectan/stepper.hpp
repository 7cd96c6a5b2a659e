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

#include <sectan/detail/partition.hpp>
#include <sectan/detail/tracker.hpp>
#include <sectan/forcing.hpp>
#include <sectan/solve.hpp>

#include <memory>

namespace sectan {

/// What try_step reports instead of throwing.
enum class step_status { ok, invalid_argument, domain_error, blow_up, failed };

template <class T, class R>
class stepper {
    using partition_type = detail::partition<T, R>;
    using tracker_type = detail::tracker<T, R>;

public:
    /// A bracket at y(t0) = y0 (width 0). options as for sectan::solve.
    stepper(R r, T y0, const options& o = {}, T t0 = T(0)) : r_(std::move(r)), options_(o) {
        detail::validate_options(o);
        detail::require_finite_arg(y0, "y0");
        detail::require_finite_arg(t0, "t0");
        init(t0, y0, y0);
    }

    /// Another ship of the same hull starting at (t0, y0): shares the prototype's partition (and
    /// what prebuild() made), so a fleet of steppers builds the sub-intervals once.
    stepper(const stepper& prototype, T y0, T t0) : stepper(prototype) {
        detail::require_finite_arg(y0, "y0");
        detail::require_finite_arg(t0, "t0");
        if (y0 < part_->domain_min())
            throw invalid_argument(detail::message("y0 = ", y0, " is outside the resistance's domain y >= ", part_->domain_min()));
        const int k = part_->locate(y0);
        lo_ = tracker_type(*part_, bound::lower, t0, y0, k);
        hi_ = tracker_type(*part_, bound::upper, t0, y0, k);
        lo_.max_events = hi_.max_events = options_.max_segments;
        lo_cache_ = {};
        hi_cache_ = {};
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
    void prebuild(T y_lo, T y_hi) { part_->cover(y_lo, y_hi); }
    [[nodiscard]] std::size_t intervals() const noexcept { return part_->size(); }

    /// The full state: restoring it and stepping on gives exactly what stepping on from here gives.
    struct checkpoint_type {
        std::shared_ptr<partition_type> part;
        R resistance;
        typename tracker_type::state lower, upper;
    };
    [[nodiscard]] checkpoint_type checkpoint() const { return {part_, r_, lo_.save(), hi_.save()}; }
    void restore(const checkpoint_type& c) {
        part_ = c.part;
        r_ = c.resistance;
        lo_.rebind(*part_);
        hi_.rebind(*part_);
        lo_.load(c.lower);
        hi_.load(c.upper);
        lo_cache_ = {};
        hi_cache_ = {};
    }

private:
    void init(T t0, T y_lo, T y_hi) {
        detail::validate_resistance(r_);
        const T dmin = detail::domain_min_of<R, T>(r_);
        if (y_lo < dmin)
            throw invalid_argument(detail::message("y0 = ", y_lo, " is outside the resistance's domain y >= ", dmin));
        const T tol = T(options_.width_tol.value_or(1e-6));
        // The time scale only enters the strip measure where R' is tiny (options.horizon).
        const T horizon = T(options_.horizon.value_or(3600.0));
        std::vector<T> edges(options_.edges.begin(), options_.edges.end());
        part_ = edges.empty() ? std::make_shared<partition_type>(r_, tol * T(0.9), horizon)
                              : std::make_shared<partition_type>(r_, std::move(edges), horizon);
        part_->max_cells = options_.max_intervals;
        part_->pad_scale = T(100) * tol; // as solve does
        (void)part_->start(options_.anchor ? T(*options_.anchor) : y_lo, T(0));
        lo_ = tracker_type(*part_, bound::lower, t0, y_lo, part_->locate(y_lo));
        hi_ = tracker_type(*part_, bound::upper, t0, y_hi, part_->locate(y_hi));
        lo_.max_events = hi_.max_events = options_.max_segments;
        lo_cache_ = {};
        hi_cache_ = {};
    }
    void check_step(T dt, T force) const {
        if (!(dt > T(0)) || !detail::is_finite(dt)) throw invalid_argument(detail::message("dt = ", dt, " must be finite and > 0"));
        if (!detail::is_finite(force)) throw invalid_argument(detail::message("forcing F = ", force, " at t = ", time(), " is not finite"));
    }

    R r_;
    options options_;
    std::shared_ptr<partition_type> part_;
    tracker_type lo_, hi_; // seated on *part_ by init(); copies share the partition object
    typename tracker_type::step_cache lo_cache_, hi_cache_;
};

template <class R, class T>
stepper(R, T, const options&) -> stepper<T, R>;
template <class R, class T>
stepper(R, T) -> stepper<T, R>;

} // namespace sectan
