// sectan: solve y' + R(y) = F(t), y(t0) = y0 on [t0, t_end] as a guaranteed bracket.
#pragma once

#include <sectan/detail/partition.hpp>
#include <sectan/detail/tracker.hpp>
#include <sectan/detail/width.hpp>
#include <sectan/forcing.hpp>
#include <sectan/sampled_forcing.hpp>
#include <sectan/solution.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <type_traits>
#include <vector>

namespace sectan {

/// How to partition y. Set width_tol (adaptive) or edges (explicit), not both; neither means
/// width_tol = 1e-6.
struct options {
    /// Adaptive mode: upper(t) - lower(t) <= width_tol for every t in [t0, t_end].
    std::optional<double> width_tol;
    /// Explicit mode: the edges of the sub-intervals (strictly increasing, at least two), extended
    /// beyond the outermost ones by intervals of the adjacent width.
    std::vector<double> edges;
    /// Where the adaptive partition starts (default: y0). Steppers and fleets that share an
    /// anchor use exactly the same sub-intervals.
    std::optional<double> anchor;
    /// Time scale of the strip measure: where R' is so small that the bracket would not contract
    /// within this time, sub-intervals are sized by (b - B) * horizon instead of (b - B) / a.
    /// Default: t_end - t0 for solve, 3600 s for a stepper; give both the same value to make a
    /// stepper reproduce solve.
    std::optional<double> horizon;
    /// Band allowed when a plain callable is resampled (0: derived from width_tol).
    double forcing_tol = 0.0;
    /// Safety limits: they turn a blow-up or endless switching into a clear error.
    std::size_t max_intervals = 1'000'000;
    std::size_t max_segments = 50'000'000;
    /// Adaptive mode: how often the partition may be refined (each time 2x finer) to meet width_tol.
    int max_refinements = 10;
};

namespace detail {

template <class T>
void require_finite_arg(T v, const char* name) {
    if (!is_finite(v)) throw invalid_argument(message(name, " = ", v, " must be finite"));
}

inline void validate_options(const options& o) {
    if (o.width_tol && !o.edges.empty())
        throw invalid_argument("options: set either width_tol (adaptive) or edges (explicit partition), not both");
    if (o.width_tol && !(*o.width_tol > 0.0 && std::isfinite(*o.width_tol)))
        throw invalid_argument(message("options.width_tol = ", *o.width_tol, " must be a finite number > 0"));
    if (!o.edges.empty()) {
        if (o.edges.size() < 2) throw invalid_argument("options.edges needs at least two edges");
        for (std::size_t i = 0; i < o.edges.size(); ++i) {
            if (!std::isfinite(o.edges[i])) throw invalid_argument(message("options.edges[", i, "] = ", o.edges[i], " must be finite"));
            if (i > 0 && !(o.edges[i] > o.edges[i - 1]))
                throw invalid_argument(message("options.edges must be strictly increasing, but edges[", i, "] = ", o.edges[i],
                                               " <= edges[", i - 1, "] = ", o.edges[i - 1]));
        }
    }
    if (o.horizon && !(*o.horizon > 0.0 && std::isfinite(*o.horizon)))
        throw invalid_argument(message("options.horizon = ", *o.horizon, " must be a finite number > 0"));
    if (!(o.forcing_tol >= 0.0)) throw invalid_argument(message("options.forcing_tol = ", o.forcing_tol, " must be >= 0"));
}

/// The cell a bound starting at y0 uses (on an edge: the one the solution moves into).
template <class T, class R>
int start_cell(partition<T, R>& part, const options& o, T y0, T direction) {
    if (!o.anchor) return part.start(y0, direction);
    require_finite_arg(T(*o.anchor), "options.anchor");
    (void)part.start(T(*o.anchor), T(0));
    return part.locate(y0, direction);
}

template <class T, class R, class FM>
solution<T, FM> solve_once(const R& r, const FM& f, T t0, T y0, T t_end, const options& o, T target, T tol) {
    const T horizon = o.horizon ? T(*o.horizon) : t_end - t0;
    std::vector<T> edges(o.edges.begin(), o.edges.end());
    partition<T, R> part = edges.empty() ? partition<T, R>(r, target, horizon) : partition<T, R>(r, std::move(edges), horizon);
    part.max_cells = o.max_intervals;
    part.pad_scale = T(100) * tol;
    const T f0 = T(f(t0));
    if (!is_finite(f0)) throw forcing_error(message("the forcing is ", f0, " at t = ", t0));
    const int k0 = start_cell(part, o, y0, f0 - T(r.value(y0)));
    solution<T, FM> sol(f, t0, t_end);
    std::size_t lower_events = 0;
    for (bound b : {bound::lower, bound::upper}) {
        tracker<T, R> tr(part, b, t0, y0, k0);
        tr.max_events = o.max_segments;
        tr.record(b == bound::lower ? &sol.lower_ : &sol.upper_, &sol.events_);
        tr.advance(f, t_end);
        if (b == bound::lower) lower_events = sol.events_.size();
    }
    // Each bound records its events in time order: one stable merge orders them all.
    std::inplace_merge(sol.events_.begin(), sol.events_.begin() + static_cast<std::ptrdiff_t>(lower_events), sol.events_.end(),
                       [](const auto& a, const auto& b) { return a.t < b.t; });
    for (const auto& c : part.cells()) sol.intervals_.push_back({c.lo, c.hi, c.slope, c.above, c.below, c.kind});
    sol.max_width_ = width_certifier<T, R, FM>(sol.forcing(), sol.lower_, sol.upper_).max_width(tol, o.edges.empty() ? 24 : 6);
    sol.index();
    return sol;
}

/// The refinement loop. `give_up(sol)` is asked after each solve that misses width_tol; when it
/// says yes, that solution is returned as it is (its max_width() > width_tol tells the caller).
template <class T, class R, class FM, class GiveUp>
auto refine(const R& r, const FM& f, T t0, T y0, T t_end, const options& o, GiveUp&& give_up) {
    if (!o.edges.empty()) return solve_once(r, f, t0, y0, t_end, o, T(0), T(0));
    const T tol = T(o.width_tol.value_or(1e-6));
    T target = tol * T(0.9);
    for (int k = 0;; ++k) {
        auto sol = solve_once(r, f, t0, y0, t_end, o, target, tol);
        if (sol.max_width() <= tol || give_up(sol)) return sol;
        if (k >= o.max_refinements)
            throw solver_error(message("width_tol = ", tol, " not reached after ", k, " refinements (certified width ", sol.max_width(),
                                       "): the forcing's band or a non-contracting resistance keeps the bracket wider"));
        target /= T(4);
    }
}

template <class T, class R, class FM>
auto solve_model(const R& r, const FM& f, T t0, T y0, T t_end, const options& o) {
    return refine(r, f, t0, y0, t_end, o, [](const auto&) { return false; });
}

/// The smallest contraction rate of the cells a solution used, floored at 1 / horizon: the band
/// of a resampled forcing widens the bracket by about 2 band / this.
template <class S, class T>
[[nodiscard]] T contraction_rate(const S& sol, T horizon) {
    T a = infinity<T>;
    for (const auto& c : sol.intervals()) a = std::min(a, c.slope);
    return std::max(a, T(1) / horizon);
}

} // namespace detail

/// Solves y' + R(y) = F(t), y(t0) = y0 on [t0, t_end]. R models Resistance; F is a ForcingModel
/// (sectan::forcing::*) or any callable T(T), resampled with an error band.
template <class R, class F, class T>
    requires Resistance<R, T> && Forcing<F, T>
[[nodiscard]] auto solve(const R& r, const F& f, T t0, T y0, T t_end, const options& o = {}) {
    detail::validate_options(o);
    detail::require_finite_arg(t0, "t0");
    detail::require_finite_arg(y0, "y0");
    detail::require_finite_arg(t_end, "t_end");
    if (!(t_end > t0)) throw invalid_argument(detail::message("t_end = ", t_end, " must be > t0 = ", t0));
    detail::validate_resistance(r);
    const T dmin = detail::domain_min_of<R, T>(r);
    if (y0 < dmin)
        throw invalid_argument(detail::message("y0 = ", y0, " is outside the resistance's domain y >= ", dmin,
                                               " (a non-integer exponent needs y >= 0; use signed_power_law astern)"));
    if constexpr (ForcingModel<std::remove_cvref_t<F>>) {
        detail::validate_forcing(f);
        return detail::solve_model(r, f, t0, y0, t_end, o);
    } else {
        // Resample the callable with a band far below the width it could cause (~2 band / a).
        // R'(y0) only guesses the contraction rate a along the bracket: it is infinite at rest
        // for l < 1 (then the floor 1 / (t_end - t0) is used), and it can be far above the rate
        // the bounds meet later (starting just above 0 with l < 1, slowing down with l > 1). Such
        // a band keeps the bracket wider than width_tol however fine the partition. So when a
        // solve misses width_tol with a band over twice what its own cells call for, the callable
        // is resampled once with that band (narrower only: no bound is loosened).
        using std::abs;
        const T horizon = t_end - t0;
        const T a0 = abs(T(r.derivative(y0)));
        const T a_ref = detail::is_finite(a0) ? std::max(a0, T(1) / horizon) : T(1) / horizon;
        const T width_tol = T(o.width_tol.value_or(1e-6));
        const T tol = o.forcing_tol > 0.0 ? T(o.forcing_tol) : T(0.02) * width_tol * a_ref;
        const forcing::sampled<T> model(f, t0, t_end, tol);
        if (o.forcing_tol > 0.0) return detail::solve_model(r, model, t0, y0, t_end, o);
        T needed = tol;
        auto sol = detail::refine(r, model, t0, y0, t_end, o, [&](const auto& s) {
            needed = T(0.02) * width_tol * detail::contraction_rate(s, horizon);
            return needed < T(0.5) * model.max_band();
        });
        if (!o.edges.empty() || sol.max_width() <= width_tol) return sol;
        return detail::solve_model(r, forcing::sampled<T>(f, t0, t_end, needed), t0, y0, t_end, o);
    }
}

} // namespace sectan
