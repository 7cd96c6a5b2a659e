// sectan::detail: advancing one bound (lower or upper) through the partition: moving on the
// closed form of its cell's line until the crossing search (crossing.hpp) finds it at a
// switching level, then into the neighbouring cell, or holding on an edge (sliding mode) or at
// the end of the domain while the forcing keeps it there.
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/engine/bisection.hpp>
#include <sectan/engine/checks.hpp>
#include <sectan/engine/closed_form.hpp>
#include <sectan/engine/crossing.hpp>
#include <sectan/engine/partition.hpp>
#include <sectan/engine/widen.hpp>
#include <sectan/forcing.hpp>
#include <sectan/numeric/rounding.hpp>
#include <sectan/segment.hpp>

#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

namespace sectan::detail {

/// Which line drives a bound, besides its value and the time (what a fleet keeps per ship-bound).
struct line_state {
    int cell = 0, hold_lo = 0, hold_hi = 0;
    bool holding = false, domain_hold = false;
};

template <class T, class R>
class tracker {
public:
    tracker() = default;
    tracker(partition<T, R>& part, bound side, T t0, T y0, int cell) : part_(&part), side_(side), t_(t0), y_(y0) { line_.cell = cell; }

    [[nodiscard]] T time() const noexcept { return t_; }
    [[nodiscard]] T value() const noexcept { return y_; }
    [[nodiscard]] int cell_index() const noexcept { return line_.cell; }
    [[nodiscard]] bool holding() const noexcept { return line_.holding; }
    [[nodiscard]] bound side() const noexcept { return side_; }

    /// Where to record segments and events (nullptr: record nothing, allocate nothing).
    void record(std::vector<segment<T>>* segments, std::vector<switch_event<T>>* events) noexcept {
        segments_ = segments;
        events_ = events;
    }
    void rebind(partition<T, R>& part) noexcept { part_ = &part; }

    /// Everything that determines the bound's future (for checkpoint/restore).
    struct state : line_state {
        T t, y;
    };
    [[nodiscard]] state save() const noexcept { return {line_, t_, y_}; }
    void load(const state& s) noexcept {
        line_ = s;
        t_ = s.t;
        y_ = s.y;
    }
    /// Re-seats the bound at (t, y) in cell k, moving (after a change of resistance).
    void reseat(T t, T y, int k) noexcept { load({{k, 0, 0, false, false}, t, y}); }

    /// What a constant-forcing step of length dt needs once the active line is known
    /// (constant_step: decay, its integral, the outward constant term, the levels). Reused while
    /// the cell and dt stay the same.
    struct step_cache {
        int cell = -1 << 30;
        T dt = T(-1);
        constant_step<T> step{};
    };
    /// The O(1) path of a step under constant forcing: the solution of a linear autonomous ODE is
    /// monotone, so no crossing happened iff the end value lies strictly between the levels.
    /// Three multiplies and adds and two compares: the outward rounding is folded into k (the
    /// allowance holds for any forcing once start and end lie in the cell, constant_step_allowance).
    /// Returns false (state untouched) when the slow path must run.
    [[nodiscard]] bool try_constant_step(T dt, T force, step_cache& c) noexcept {
        if (line_.holding) return false;
        if (c.cell != line_.cell || c.dt != dt) {
            if (!part_->has_below(line_.cell)) return false; // the domain floor needs the full logic
            c = {line_.cell, dt, constant_step_of(part_->at(line_.cell), dt)};
        }
        const constant_step<T>& s = c.step;
        if (!(y_ >= s.y_min && y_ <= s.y_max)) return false; // the allowance assumes a start in the cell
        // Exactly the arithmetic of run_moving under constant forcing, so a stepper equals solve.
        const T y = constant_step_end(y_, s.decay, force, s.integral, s.k(side_));
        if (!(y < s.up && y > s.dn)) return false;
        y_ = y;
        t_ += dt;
        return true;
    }
    std::size_t max_events = 50'000'000;

    /// Moves the bound to t_target under forcing f (a ForcingModel whose breaks are respected).
    template <class F>
    void advance(const F& f, T t_target) {
        int stalls = 0;
        std::size_t events = 0;
        while (t_ < t_target) {
            const T t_before = t_;
            const T t_w = std::min(t_target, T(f.next_break(t_)));
            const auto piece = localize(f, t_); // exact on [t_, t_w): no piece searches below
            if (line_.holding)
                run_holding(piece, t_w);
            else
                run_moving(piece, t_w);
            if (t_ > t_before) {
                stalls = 0;
            } else if (++stalls > 8) {
                throw solver_error(message("no progress at t = ", t_, " (bound at y = ", y_, "): the switching logic is stuck"));
            }
            if (++events > max_events)
                throw solver_error(message("more than ", max_events, " segments by t = ", t_, ": the bound switches without end"));
        }
    }

private:
    [[nodiscard]] T sgn() const noexcept { return side_ == bound::lower ? T(-1) : T(1); }

    /// The Riccati branch needs F constant on the piece: a piecewise-constant piece, or a view of
    /// a model that is (localize's forcing_ref, e.g. of forcing::constant).
    template <class F>
    static constexpr bool constant_piece = PiecewiseConstantForcing<F, T> || requires(const F& f, T t) {
        { f.f->piece_value(t) } -> std::convertible_to<T>;
    };
    template <class F>
    [[nodiscard]] static T piece_value_of(const F& f, T t) {
        if constexpr (PiecewiseConstantForcing<F, T>)
            return T(f.piece_value(t));
        else
            return T(f.f->piece_value(t));
    }

    template <class F>
    void run_moving(const F& f, T t_w) {
        if constexpr (constant_piece<F> && std::is_floating_point_v<T>) {
            if (part_->at(line_.cell).q2 != T(0) && run_riccati(f, t_w)) return;
        }
        const cell<T>& c = part_->at(line_.cell);
        const T a = c.slope;
        const T shift = sgn() * T(f.band(t_)) - c.intercept(side_);
        const bool floor_cell = !part_->has_below(line_.cell);
        const T up = c.level_up();
        const T dn = floor_cell ? c.lo : c.level_down();
        const T eta = c.pad_hi;
        const T t_s = t_, y_s = y_;

        if (floor_cell && y_s <= dn && !(T(f(t_s)) + shift - a * y_s > T(0))) {
            enter_domain_hold(f, t_s);
            return;
        }
        const crossing_search<T, F> search(f, {a, shift, t_s, y_s, t_w, up, dn, eta, side_});
        const crossing<T> h = search.first();
        const T t_e = h.found ? h.t : t_w;
        // A crossing located only to the first representable time past the level: the segment
        // runs on its cell widened to cover the overshoot (widen.hpp).
        const T widened = h.widened ? widened_allowance(part_->resistance(), c, side_,
                                                        range<T>{std::min({h.reach.lo, dn, y_s}), std::max({h.reach.hi, up, y_s})}, t_e - t_s)
                                    : T(0);
        if (!(widened >= T(0))) throw unlocatable_crossing(side_, h.dir > 0 ? up : dn, t_e, eta);
        T y_end, rounding;
        if constexpr (PiecewiseConstantForcing<F, T>) {
            // The allowance of a constant step depends on the cell and the step length only, so
            // the end value is the one try_constant_step computes from its cached factors.
            using std::abs;
            const auto [e, i0] = decay_and_integral(a, t_e - t_s);
            const T force = T(f.piece_value(t_s));
            rounding = constant_step_rounding(c, y_s, e, i0, abs(shift), abs(force) * i0) + widened;
            y_end = h.found ? h.y + sgn() * rounding : constant_step_end(y_s, e, force, i0, constant_step_term(shift, i0, sgn(), rounding));
        } else {
            // One decay pair for the allowance and (no crossing) the end value.
            const auto d = decay_and_integral(a, t_e - t_s);
            rounding = rounding_of(f, shift, t_s, y_s, t_e, d) + widened;
            y_end = (h.found ? h.y : closed_form(f, t_s, y_s, a, shift, t_w, d)) + sgn() * rounding;
        }
        if (!is_finite(y_end) || detail::abs_of(y_end) > T(1e250))
            throw blow_up_error(message("the ", side_ == bound::lower ? "lower" : "upper", " bound reached y = ", y_end, " at t = ", t_e,
                                        ": finite-time blow-up"));
        t_ = t_e;
        y_ = y_end;
        push_segment({t_s, t_e, y_s, y_, a, c.intercept(side_), c.lo, c.hi, rounding, motion::moving, line_.cell});
        if (!h.found) return;
        if (h.dir > 0) {
            enter(f, part_->up(line_.cell), +1);
        } else if (floor_cell) {
            enter_domain_hold(f, t_);
        } else {
            enter(f, part_->down(line_.cell), -1);
        }
    }

    /// A Riccati cell under constant forcing: y' = g - q1 y - q2 y^2 is autonomous, so the bound
    /// moves monotonically and meets the level ahead of it at most once, at a time known in
    /// closed form (riccati_flow::time_to; bisection on the closed form if rounding puts that
    /// time off the level). The segment's allowance covers every time inside it and is kept
    /// below eta/8 (else the step is halved), so the exact flow stays in the padded cell.
    /// false: this segment cannot be certified on the quadratics (its crossing is finer than a
    /// rounding unit of t, or the closed form's rounding stays above eta/8): nothing has changed,
    /// and the caller runs it on the cell's lines, which bound R on the same padded cell and
    /// can be widened over such a crossing (widen.hpp).
    template <class F>
    [[nodiscard]] bool run_riccati(const F& f, T t_w) {
        using std::abs;
        const cell<T>& c = part_->at(line_.cell);
        const T up = c.level_up(), dn = c.level_down(), eta = c.pad_hi;
        const T t_s = t_, y_s = y_;
        const T force = piece_value_of(f, t_s);
        check_forcing_value(force, t_s);
        const auto flow = riccati_flow_of(c.q2, c.q1, c.q_intercept(side_), force, T(f.band(t_s)), sgn());
        const T v = flow.g - (c.q2 * y_s + c.q1) * y_s;
        if ((v > T(0) && !(y_s < up)) || (v < T(0) && !(y_s > dn))) { // on the level already: switch now
            switch_cell(f, v > T(0) ? +1 : -1);
            return true;
        }
        auto at = [&](T t) { return flow.value(y_s, flow.t_of(t - t_s).t); };
        T t_lim = std::min(t_w, t_s + flow.max_step());
        for (int attempt = 0; attempt < 64; ++attempt, t_lim = t_s + (t_lim - t_s) / T(2)) {
            T t_e = t_lim, y_e = at(t_e);
            // The direction from the end value: the flow is monotone, so it left through the
            // level it ended beyond, or stayed strictly between both.
            const int dir = !(y_e < up) ? +1 : (!(y_e > dn) ? -1 : 0);
            const bool found = dir != 0;
            const T level = dir > 0 ? up : dn;
            auto beyond = [&](T y) { return dir > 0 ? !(y < level) : !(y > level); };
            if (found) {
                const T tau = flow.time_to(y_s, level);
                T t_c = t_s + tau;
                if (!(t_c > t_s && t_c <= t_e)) t_c = t_e;
                T y_c = at(t_c);
                if (!(abs(y_c - level) <= eta / T(8))) {
                    T a = t_s, b = t_e;
                    bool met = false;
                    for (int i = 0; i < 400 && !met; ++i) {
                        const T m = a + (b - a) / T(2);
                        if (!(m > a && m < b)) break;
                        const T ym = at(m);
                        if (abs(ym - level) <= eta / T(8)) {
                            t_c = m;
                            y_c = ym;
                            met = true;
                        } else {
                            (beyond(ym) ? b : a) = m;
                        }
                    }
                    // Bisected to adjacent times with the level between their values: either
                    // within 3 eta/8 of it lies in both cells' padding (with the allowance <= eta/8).
                    for (const T t_end : {a, b}) {
                        const T y_end = at(t_end);
                        if (!met && abs(y_end - level) <= T(3) * eta / T(8)) {
                            t_c = t_end;
                            y_c = y_end;
                            met = true;
                        }
                    }
                    if (!met) return false;
                }
                t_e = t_c;
                y_e = y_c;
            }
            const auto tt = flow.t_of(t_e - t_s);
            const T rounding = flow.allowance(y_s, tt.t, tt.err, std::max(abs(y_s), abs(y_e)) + eta);
            if (!(rounding <= eta / T(8))) continue;
            const T y_end = y_e + sgn() * rounding;
            if (!is_finite(y_end) || detail::abs_of(y_end) > T(1e250))
                throw blow_up_error(message("the ", side_ == bound::lower ? "lower" : "upper", " bound reached y = ", y_end, " at t = ", t_e,
                                            ": finite-time blow-up"));
            t_ = t_e;
            y_ = y_end;
            segment<T> seg{t_s, t_e, y_s, y_, c.q1, c.q_intercept(side_), c.lo, c.hi, rounding, motion::moving, line_.cell};
            seg.quad = c.q2;
            push_segment(seg);
            if (found) switch_cell(f, dir);
            return true;
        }
        return false;
    }
    /// After reaching a switching level in direction dir (never a floor cell: no quadratics there).
    template <class F>
    void switch_cell(const F& f, int dir) {
        if (dir > 0)
            enter(f, part_->up(line_.cell), +1);
        else
            enter(f, part_->down(line_.cell), -1);
    }

    /// Outward allowance for the rounding of the closed form on [t_s, t_e].
    template <class F>
    [[nodiscard]] T rounding_of(const F& f, T shift, T t_s, T y_s, T t_e, const decay_pair<T>& d) const {
        using std::abs;
        const range<T> g = f.range_on(t_s, t_e);
        return rounding::closed_form_allowance(y_s, d.e, std::max(abs(g.lo + shift), abs(g.hi + shift)), shift, d.i0);
    }

    /// After a crossing into cell k_new in direction dir: move on, or hold on the edge when the
    /// new line pushes the bound straight back while the old one pushed it across (sliding mode).
    template <class F>
    void enter(const F& f, int k_new, int dir) {
        const int k_old = line_.cell;
        const cell<T>& cn = part_->at(k_new);
        const cell<T>& co = part_->at(k_old);
        const T fb = T(f(t_)) + sgn() * T(f.band(t_));
        check_forcing_value(fb, t_);
        const T v_new = fb - cn.line(side_, y_);
        const T v_old = fb - co.line(side_, y_);
        const T edge = dir > 0 ? co.hi : co.lo;
        const bool back = dir > 0 ? !(v_new > T(0)) : !(v_new < T(0));
        const bool pushed = dir > 0 ? v_old >= T(0) : v_old <= T(0);
        if (back && pushed) {
            line_.holding = true;
            line_.domain_hold = false;
            line_.hold_lo = dir > 0 ? k_old : k_new;
            line_.hold_hi = dir > 0 ? k_new : k_old;
            line_.cell = k_new;
            push_event({t_, side_, event_kind::slide_start, y_, edge, k_old, k_new});
            return;
        }
        line_.cell = k_new;
        push_event({t_, side_, event_kind::crossing, y_, edge, k_old, k_new});
    }

    template <class F>
    void enter_domain_hold(const F& f, T t) {
        const cell<T>& c = part_->at(line_.cell);
        const T dmin = c.lo;
        const T band = T(f.band(t));
        const T fb = T(f(t)) + sgn() * band;
        check_forcing_value(fb, t_);
        const T r0 = T(part_->resistance().value(dmin));
        // Below R(dmin) by more than the forcing's own uncertainty band: the solution leaves.
        if (fb + T(2) * band < r0) throw_domain(t, fb, r0, dmin);
        if (side_ == bound::lower)
            y_ = dmin; // valid: with F >= R(dmin) at dmin the true solution cannot go below dmin
        else
            y_ = std::max(y_, dmin);
        line_.holding = true;
        line_.domain_hold = true;
        line_.hold_hi = line_.cell;
        push_event({t, side_, event_kind::domain_hold, y_, dmin, line_.cell, line_.cell});
    }

    [[noreturn]] void throw_domain(T t, T fb, T r0, T dmin) const {
        throw domain_error(message("the solution may leave the resistance's domain y >= ", dmin, " at t = ", t, ": the ",
                                   side_ == bound::lower ? "lower" : "upper", " bound is at ", dmin, " and the forcing F = ", fb,
                                   " is below R(", dmin, ") = ", r0, " there (a ship going astern needs signed_power_law)"));
    }

    /// Held at y_: leaves when F exceeds the upper cell's line at y_ (moves up) or drops below the
    /// lower cell's line (moves down); while held both lines certify y' = 0 as a valid bound.
    template <class F>
    void run_holding(const F& f, T t_w) {
        using std::abs;
        const T band = sgn() * T(f.band(t_));
        const cell<T>& ch = part_->at(line_.hold_hi);
        const T r0 = line_.domain_hold ? T(part_->resistance().value(ch.lo)) : T(0);
        const T lo_line = line_.domain_hold ? r0 - T(2) * detail::abs_of(band) : part_->at(line_.hold_lo).line(side_, y_);
        const T hi_line = ch.line(side_, y_);
        bisection_stack<std::pair<T, T>> stack;
        stack.push({t_, t_w});
        T t_exit = t_w;
        int dir = 0;
        while (!stack.empty()) {
            const auto [t1, t2] = stack.pop();
            const range<T> g = f.range_on(t1, t2) + band;
            check_enclosure(g, t1, t2);
            if (g.lo >= lo_line && g.hi <= hi_line) continue;
            const T t_min = rounding::hold_time<T> * std::max({abs(t1), abs(t2), T(1)});
            if (t2 - t1 <= t_min || !stack.can_split()) {
                const T f1 = T(f(t1)) + band, f2 = T(f(t2)) + band;
                // Only the enclosure's rounding pad reaches outside: the forcing's values at
                // both ends are inside the band, so the hold goes on.
                if (f1 >= lo_line && f1 <= hi_line && f2 >= lo_line && f2 <= hi_line && stack.can_split())
                    continue;
                dir = f2 > hi_line ? +1 : (f2 < lo_line ? -1 : (g.hi > hi_line ? +1 : -1));
                // Leave at the slab's start when holding longer could break the bound (the
                // lower bound needs F >= its lower line, the upper bound F <= its upper line);
                // otherwise at its end, which guarantees progress when F leaves the band at t_.
                const bool critical = side_ == bound::lower ? dir < 0 : dir > 0;
                t_exit = critical ? t1 : t2;
                break;
            }
            const T m = t1 + (t2 - t1) / T(2);
            stack.push({m, t2});
            stack.push({t1, m});
        }
        push_segment({t_, t_exit, y_, y_, T(0), T(0), ch.lo, ch.hi, T(0), motion::holding, line_.hold_hi});
        t_ = t_exit;
        if (dir == 0) return;
        if (dir < 0 && line_.domain_hold) throw_domain(t_, T(f(t_)) + band, r0, ch.lo);
        line_.holding = false;
        // Move with the line of the cell whose switching levels are not right at y_.
        int k = dir > 0 ? line_.hold_hi : line_.hold_lo;
        if (!line_.domain_hold) {
            const cell<T>& c = part_->at(k);
            const T quarter = c.pad_hi / T(4);
            if (dir > 0 && y_ < c.level_down() + quarter) k = line_.hold_lo;
            if (dir < 0 && y_ > c.level_up() - quarter) k = line_.hold_hi;
        }
        push_event({t_, side_, event_kind::slide_end, y_, ch.lo, line_.hold_hi, k});
        line_.cell = k;
        line_.domain_hold = false;
    }

    void push_segment(const segment<T>& s) {
        if (segments_ && s.t_end > s.t_start) segments_->push_back(s);
    }
    void push_event(const switch_event<T>& e) {
        if (events_) events_->push_back(e);
    }

    partition<T, R>* part_ = nullptr;
    bound side_ = bound::lower;
    T t_ = T(0);
    T y_ = T(0);
    line_state line_;
    std::vector<segment<T>>* segments_ = nullptr;
    std::vector<switch_event<T>>* events_ = nullptr;
};

} // namespace sectan::detail
