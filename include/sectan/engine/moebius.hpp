// sectan::detail: the O(1) constant-forcing step of a bound in a Riccati cell (the Riccati order
// in stepper and fleet), the counterpart of the linear order's constant_step.
//
// Under constant forcing F the bound's Riccati flow y' = g - a y - c y^2 (riccati_flow_of) maps
// the start value by a linear-fractional (Moebius) map, riccati.hpp's value() regrouped:
//     y -> (A y + B) / (C y + D),  A = 1 - T a/2,  B = T g,  C = T c,  D = 1 + T a/2,  T = t_of(dt),
// so for one (cell, F, dt) the four coefficients and one outward allowance (valid for every start
// in the padded cell: riccati_flow::allowance_on) are computed once and each step costs two
// multiply-adds, a division and an add. As with the linear step, the autonomous flow is
// monotone, so no level was crossed iff the end value lies strictly between the levels; with the
// allowance at most eta/8 the exact flow then stays in the padded cell, where the quadratics hold.
// Where the allowance cannot be bounded (Dn = C y + D not bounded away from 0 over the cell: the
// flow's pole, i.e. blow-up, may lie inside the step; the tan branch beyond omega dt = 0.8; D
// within its error of 0, the 1/(1 + k t) case, over so long a step that t_of gives no bound) the
// step is not usable and the tracker's run_riccati (step halving, crossing times) runs instead.
// An equilibrium (P = 0) needs nothing: the map is continuous there. docs/method.md, "Rounding
// pads" [moebius-step].
#pragma once

#include <sectan/engine/cell.hpp>
#include <sectan/engine/closed_form.hpp>
#include <sectan/engine/engine.hpp>
#include <sectan/engine/partition.hpp>
#include <sectan/engine/tracker.hpp>
#include <sectan/numeric/fma.hpp>
#include <sectan/numeric/rounding.hpp>
#include <sectan/options.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sectan::detail {

/// Both bounds' steps of length dt in one Riccati cell under forcing F, for starts in
/// [y_min, y_max] (the padded cell); valid when the end value lies strictly between dn and up.
template <class T>
struct moebius_step {
    moebius_map<T> lower, upper;
    T up, dn, y_min, y_max;
    bool usable; // both allowances finite and at most eta/8
    [[nodiscard]] constexpr const moebius_map<T>& map(bound b) const noexcept { return b == bound::lower ? lower : upper; }
};

/// The step of Riccati cell c (q2 != 0) for forcing `force` and length dt: a pure function of
/// its arguments.
template <class T>
[[nodiscard]] moebius_step<T> moebius_step_of(const cell<T>& c, T force, T dt) noexcept {
    using std::abs;
    const T y_min = c.padded_lo(), y_max = c.padded_hi(), eta = c.pad_hi;
    const T y_abs = std::max(abs(y_min), abs(y_max)) + eta; // every value of the step, with its allowance
    bool usable = true;
    auto map = [&](bound b, T sg) {
        const auto m = moebius_map_of(riccati_flow_of(c.q2, c.q1, c.q_intercept(b), force, T(0), sg), dt, y_min, y_max, y_abs);
        usable = usable && m.allowance <= eta / T(8);
        return m;
    };
    const moebius_map<T> lo = map(bound::lower, T(-1)), hi = map(bound::upper, T(1));
    return {lo, hi, c.level_up(), c.level_down(), y_min, y_max, usable};
}

/// A bound's cached step: for its cell, dt and forcing value (recomputed when one changes).
template <class T>
struct moebius_cache {
    int cell = std::numeric_limits<int>::min();
    T dt = T(-1), force = T(0);
    moebius_step<T> step{};
};

/// The O(1) path of a constant-forcing step of a tracker whose active cell is a Riccati cell:
/// as tracker::try_constant_step, false (state untouched) when the full logic must run.
template <class T, class R>
[[nodiscard]] bool try_moebius_step(tracker<T, R>& tr, const partition<T, R>& part, T dt, T force, moebius_cache<T>& c) noexcept {
    auto s = tr.save();
    if (s.holding) return false;
    if (c.cell != s.cell || c.dt != dt || !(c.force == force)) {
        if (!part.has_below(s.cell) || part.at(s.cell).q2 == T(0)) return false;
        c = {s.cell, dt, force, moebius_step_of(part.at(s.cell), force, dt)};
    }
    const moebius_step<T>& m = c.step;
    if (!m.usable || !(s.y >= m.y_min && s.y <= m.y_max)) return false;
    const T y = moebius_end(s.y, m.map(tr.side()), tr.side() == bound::lower ? T(-1) : T(1));
    if (!(y < m.up && y > m.dn)) return false;
    s.y = y;
    s.t += dt;
    tr.load(s);
    return true;
}

/// Whether the stepping front ends run the Riccati order under options o (as solve does for
/// piecewise-constant forcing: riccati_order).
template <class T, class R>
[[nodiscard]] bool stepper_riccati(const options& o) {
    return riccati_order<T, R, forcing::constant<T>>(o);
}

} // namespace sectan::detail
