// sectan: solve y' + R(y) = F(t), y(t0) = y0 on [t0, t_end] as a guaranteed bracket.
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/engine/checks.hpp>
#include <sectan/engine/defect.hpp>
#include <sectan/engine/engine.hpp>
#include <sectan/engine/width.hpp>
#include <sectan/forcing.hpp>
#include <sectan/options.hpp>
#include <sectan/sampled_forcing.hpp>
#include <sectan/solution.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <type_traits>
#include <vector>

namespace sectan {

namespace detail {

/// One solve on the engine of the given refinement (adaptive mode: cells for 0.9 width_tol / 4^k).
/// `expect`: segments per bound to reserve room for, so the trackers never reallocate mid-run.
template <class T, class R, class FM>
solution<T, FM> solve_once(const R& r, const FM& f, T t0, T y0, T t_end, const options& o, int refinement, std::size_t expect = 64) {
    engine<T, R> eng = make_engine<T>(r, o, t_end - t0, refinement, riccati_order<T, R, FM>(o));
    const T f0 = T(f(t0));
    check_forcing_value(f0, t0);
    const int k0 = eng.start(y0, f0 - T(r.value(y0)));
    solution_builder<T, FM> sol(f, t0, t_end);
    for (bound b : {bound::lower, bound::upper}) sol.segments(b).reserve(expect);
    sol.events().reserve(expect);
    std::size_t lower_events = 0;
    for (bound b : {bound::lower, bound::upper}) {
        auto tr = eng.bound_at(b, t0, y0, k0);
        tr.record(&sol.segments(b), &sol.events());
        tr.advance(f, t_end);
        if (b == bound::lower) lower_events = sol.events().size();
    }
    // Each bound records its events in time order: one stable merge orders them all.
    auto& events = sol.events();
    std::inplace_merge(events.begin(), events.begin() + static_cast<std::ptrdiff_t>(lower_events), events.end(),
                       [](const auto& a, const auto& b) { return a.t < b.t; });
    for (const auto& c : eng.cells().cells()) sol.add_interval({c.lo, c.hi, c.slope, c.above, c.below, c.kind});
    const width_certifier<T, R, FM> width(sol.forcing(), sol.segments(bound::lower), sol.segments(bound::upper));
    sol.set_max_width(width.max_width(eng.width_tol(), eng.adaptive() ? 24 : 6));
    return std::move(sol).finish();
}

/// The width_tol of the coarse secant/tangent bracket the corrected order is intersected with.
inline constexpr double corrected_first_tol = 1e-2;

/// The corrected order (docs/method.md "Corrected brackets"): a coarse secant/tangent bracket
/// intersected with the defect-corrected one; nullopt when the correction cannot reach width_tol
/// (the caller runs the secant/tangent order instead).
template <class T, class R, class FM>
std::optional<solution<T, FM>> solve_corrected(const R& r, const FM& f, T t0, T y0, T t_end, const options& o) {
    const T tol = T(o.width_tol.value_or(1e-6));
    options first = o;
    first.order = bracket_order::linear;
    first.width_tol = std::max(o.width_tol.value_or(1e-6), corrected_first_tol);
    auto sol = solve_once(r, f, t0, y0, t_end, first, 0);
    const T horizon = o.horizon ? T(*o.horizon) : t_end - t0;
    for (const T share : {T(0.45), T(0.15)}) { // a second try when the carried error adds up
        auto c = correct(r, sol.forcing(), t0, y0, t_end, tol, horizon, o.max_segments, share);
        if (!c) return std::nullopt;
        if (c->max_width <= tol) {
            solution_builder<T, FM>::attach_correction(sol, std::move(c->steps), c->max_width);
            return sol;
        }
    }
    return std::nullopt;
}

/// The refinement loop. `give_up(sol)` is asked after each solve that misses width_tol; when it
/// says yes, that solution is returned as it is (its max_width() > width_tol tells the caller).
template <class T, class R, class FM, class GiveUp>
auto refine(const R& r, const FM& f, T t0, T y0, T t_end, const options& o, GiveUp&& give_up) {
    if (!o.edges.empty()) return solve_once(r, f, t0, y0, t_end, o, 0);
    if constexpr (corrected_applies<T, R, FM>)
        if (corrected_order<T, R, FM>(o))
            if (auto sol = solve_corrected(r, f, t0, y0, t_end, o)) return std::move(*sol);
    const T tol = T(o.width_tol.value_or(1e-6));
    std::size_t expect = 64;
    T last_width = T(0);
    for (int k = 0;; ++k) {
        // A refinement that runs out of sub-intervals after one that solved: the tolerance is
        // what cannot be met (e.g. below a forcing band's floor ~2 band / a), not a blow-up.
        auto sol = [&] {
            if (k == 0) return solve_once(r, f, t0, y0, t_end, o, k, expect);
            try {
                return solve_once(r, f, t0, y0, t_end, o, k, expect);
            } catch (const blow_up_error&) {
                throw solver_error(message("width_tol = ", tol, " not reached: refinement ", k, " needs more than max_intervals = ", o.max_intervals,
                                           " sub-intervals or the representable range (certified width ", last_width, " after refinement ", k - 1,
                                           "): the forcing's band or a non-contracting resistance keeps the bracket wider"));
            }
        }();
        if (sol.max_width() <= tol || give_up(sol)) return sol;
        last_width = sol.max_width();
        // A refinement quarters the strip target, so cells halve: about twice the segments.
        expect = 2 * std::max(sol.segments(bound::lower).size(), sol.segments(bound::upper).size()) + 16;
        if (k >= o.max_refinements)
            throw solver_error(message("width_tol = ", tol, " not reached after ", k, " refinements (certified width ", sol.max_width(),
                                       "): the forcing's band or a non-contracting resistance keeps the bracket wider"));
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
    // Checked here as well as by make_engine, so bad input fails before a callable is resampled.
    detail::validate_options(o);
    detail::require_time_span(t0, t_end);
    sectan::validate_model(r);
    detail::require_in_domain(y0, detail::domain_min_of<R, T>(r), "y0");
    if constexpr (ForcingModel<std::remove_cvref_t<F>>) {
        sectan::validate_model(f);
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
