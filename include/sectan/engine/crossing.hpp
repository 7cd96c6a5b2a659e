// sectan::detail: the first time a moving bound reaches a switching level.
//
// Why no crossing is ever missed. On a segment the bound solves y' = g(t) - a*y with g = F - b
// (plus the forcing's band). On a time slab [t1, t2] the forcing's range enclosure gives
// g in [gmin, gmax]; by the comparison theorem y lies between the solutions of y' = gmin - a*y and
// y' = gmax - a*y from y(t1), and those are monotone (autonomous scalar ODEs), so the hull of
// y(t1) and their values at t2 encloses y on the whole slab. A slab is discarded only when this
// enclosure provably misses both switching levels; otherwise it is bisected (left half first, so
// the FIRST crossing is found) until y' has a certified sign there (then at most one root, found by
// a bracketing solver) or the enclosure is narrower than a quarter of the cell padding (then the
// crossing is declared at the slab's start: a grazing touch, an asymptotic approach or fast
// oscillation all end this way, and switching early is safe because near an edge the lines of both
// neighbouring cells are valid). Rounding is absorbed by the padding and by outward rounding of
// every value that starts a new segment.
//
// When the forcing's local model has an enclosure of F' (engine/forcing_derivative.hpp), y' is
// enclosed more tightly: z = y' solves z' = F'(t) - a z (the ODE differentiated), so on a slab z
// lies between the flows from z(t1) under F's extreme slopes, as y does under F's extremes. This
// is intersected with the enclosure above, and it accepts Newton's root outright: y' of one sign
// on [t_s, root] means y moved monotonically from y_s to within eta/8 of the level, so it met
// neither level before (no slab, no value past the root).
//
// When the bound moves more than eta/4 within one rounding unit of t (tiny paddings near y = 0,
// large |t|), no representable time puts it within eta/4 of the level. The search then ends the
// segment at the first representable time past the level and reports the enclosure of the last
// slab (`widened`): the tracker shifts the segment's line outward by what R's curvature allows
// beyond the padded cell (engine/widen.hpp), so the bound switches late but stays a bound.
#pragma once

#include <sectan/engine/bisection.hpp>
#include <sectan/engine/checks.hpp>
#include <sectan/engine/closed_form.hpp>
#include <sectan/engine/forcing_derivative.hpp>
#include <sectan/lines.hpp>
#include <sectan/numeric/kernels.hpp>
#include <sectan/numeric/roots.hpp>
#include <sectan/numeric/rounding.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace sectan::detail {

/// One moving segment: the bound solves y' = f(t) + shift - a y from (t_s, y_s) until t_w at
/// most, and switches at `up` or `dn`; eta is the cell's padding.
template <class T>
struct crossing_window {
    T a, shift, t_s, y_s, t_w, up, dn, eta;
    bound side;
};

/// What the search found: found == false means the bound stays between the levels until t_w.
template <class T>
struct crossing {
    bool found;
    T t;
    T y;
    int dir; // +1 reached the level above, -1 the level below
    /// The level could not be met within eta/4 (see the file comment): t is the first
    /// representable time past it, and `reach` encloses the segment's exact flow on its last slab.
    bool widened = false;
    range<T> reach{T(0), T(0)};
};

/// The refusal left when not even a widened line can cover the overshoot (widen.hpp).
template <class T>
[[nodiscard]] solver_error unlocatable_crossing(bound side, T level, T t, T eta) {
    return solver_error(message("cannot locate the time the ", side == bound::lower ? "lower" : "upper", " bound crosses y = ", level,
                                " near t = ", t, " finely enough (it moves more than the cell padding ", eta,
                                " within one rounding unit of t): use a wider scalar type or rescale time"));
}

template <class T, class F>
class crossing_search {
public:
    crossing_search(const F& f, const crossing_window<T>& w) : f_(f), w_(w) {}

    /// The closed form of the segment at t.
    [[nodiscard]] T value(T t) const { return closed_form(f_, w_.t_s, w_.y_s, w_.a, w_.shift, t); }

    [[nodiscard]] crossing<T> first() const {
        using std::abs;
        if constexpr (PiecewiseConstantForcing<F, T>) {
            if (const auto h = constant()) return *h;
        }
        bisection_stack<slab> stack;
        // Predict the crossing (Newton on the closed form) and search [t_s, just past the
        // prediction] first: that slab is usually short and monotone, so the search rarely
        // bisects. The rest of the window follows, so the FIRST crossing is still the one found.
        const prediction pred = predict();
        if constexpr (slope_known) {
            if (pred.dir != 0) {
                const range<T> slope = slope_on(w_.t_s, w_.y_s, T(0), pred.t_root, pred.d);
                if (pred.dir > 0 ? slope.lo > T(0) : slope.hi < T(0)) return {true, pred.t_root, pred.y_root, pred.dir};
            }
        }
        const T t_pred = pred.t_past;
        if (t_pred < w_.t_w) stack.push({t_pred, value(t_pred), w_.t_w});
        stack.push({w_.t_s, w_.y_s, t_pred});
        while (!stack.empty()) {
            const slab s = stack.pop();
            const T y2 = value(s.t2);
            const T dt = s.t2 - s.t1;
            const auto [g, enc, d, pad] = enclose(s, y2);
            if (enc.hi < w_.up && enc.lo > w_.dn) continue;
            range<T> slope = g + (-w_.a) * enc;
            if constexpr (slope_known) {
                slope = intersect(slope, slope_on(s.t1, s.y1, pad, s.t2, d));
                if (!(slope.lo <= slope.hi))
                    throw forcing_error(message("the forcing's derivative_range_on(", s.t1, ", ", s.t2, ") contradicts its range_on there: y' = F + shift - a y has no value in both enclosures"));
            }
            // Monotone slab that ends past a level: its only crossing is the one Newton already
            // converged to when the slab is the predicted one, else a bracketed root.
            const bool predicted = s.t1 == w_.t_s && s.t2 == t_pred && pred.t_root > s.t1 && pred.t_root < s.t2;
            if (slope.lo > T(0)) {
                if (!(y2 >= w_.up)) continue;
                if (pred.dir > 0 && predicted) return {true, pred.t_root, pred.y_root, +1};
                return root(s, y2, w_.up, +1);
            }
            if (slope.hi < T(0)) {
                if (!(y2 <= w_.dn)) continue;
                if (pred.dir < 0 && predicted) return {true, pred.t_root, pred.y_root, -1};
                return root(s, y2, w_.dn, -1);
            }
            const T t_min = rounding::crossing_time<T> * std::max(abs(s.t1), abs(s.t2)) + std::numeric_limits<T>::min();
            if (enc.width() <= w_.eta / T(4) || dt <= t_min || !stack.can_split()) {
                const int dir = enc.hi >= w_.up ? +1 : -1;
                return {true, s.t1, s.y1, dir};
            }
            const T m = s.t1 + dt / T(2);
            const T ym = value(m);
            stack.push({m, ym, s.t2});
            stack.push({s.t1, s.y1, m});
        }
        return {false, w_.t_w, T(0), 0};
    }

private:
    struct slab {
        T t1, y1, t2;
    };
    struct slab_bounds {
        range<T> g;       // the right-hand side's forcing part F + shift on the slab
        range<T> enc;     // every value the exact flow takes on the slab
        decay_pair<T> d;  // decay and its integral over the slab
        T pad;            // the rounding allowed for y(t1)
    };
    static constexpr bool slope_known = forcing_derivative_known<1, std::remove_cvref_t<F>>();
    /// The slab's enclosure (file comment): the hull of y(t1), y(t2) and the ends of the flows
    /// under the forcing's extremes, padded for rounding.
    [[nodiscard]] slab_bounds enclose(const slab& s, T y2) const {
        using std::abs;
        const decay_pair<T> d = decay_and_integral(w_.a, s.t2 - s.t1);
        const range<T> g = f_.range_on(s.t1, s.t2) + w_.shift;
        check_enclosure(g, s.t1, s.t2);
        const T lo_end = s.y1 * d.e + g.lo * d.i0, hi_end = s.y1 * d.e + g.hi * d.i0;
        const T pad = rounding::slab<T> * (abs(s.y1) + std::max(abs(g.lo), abs(g.hi)) * d.i0);
        return {g, widen(range<T>{std::min({s.y1, lo_end, y2}), std::max({s.y1, hi_end, y2})}, pad), d, pad};
    }
    /// y' of the exact flow on [t1, t2] from y(t1) in y1 +- py, d the decay pair over the slab
    /// (file comment): the hull of z(t1) and the ends of the flows of z' = F'(t) - a z under F''s
    /// extremes, padded for rounding as `enclose` is.
    [[nodiscard]] range<T> slope_on(T t1, T y1, T py, T t2, const decay_pair<T>& d) const {
        using std::abs;
        const range<T> fd = forcing_derivative_on<1>(f_, t1, t2);
        const range<T> f1 = f_.range_on(t1, t1);
        check_enclosure(fd, t1, t2, "derivative_range_on");
        const range<T> z1 = f1 + w_.shift + (-w_.a) * range<T>{y1 - py, y1 + py};
        const T lo_end = z1.lo * d.e + fd.lo * d.i0, hi_end = z1.hi * d.e + fd.hi * d.i0;
        const T mz = std::max(abs(z1.lo), abs(z1.hi)), mf = std::max(abs(f1.lo), abs(f1.hi));
        const T pad = rounding::slab<T> * (mf + abs(w_.shift) + abs(w_.a) * (abs(y1) + py) + mz + std::max(abs(fd.lo), abs(fd.hi)) * d.i0);
        return widen(range<T>{std::min(z1.lo, lo_end), std::max(z1.hi, hi_end)}, pad);
    }
    /// Newton on y(t) = level (the level y' points to): t_past a little beyond its landing point
    /// (t_w when there is no clear prediction), and the landing point itself when Newton met the
    /// level to within eta/8 there (dir = 0 otherwise).
    struct prediction {
        T t_past, t_root, y_root;
        int dir;
        decay_pair<T> d; // dir != 0: the decay pair over [t_s, t_root] that y_root was computed with
    };

    [[nodiscard]] prediction predict() const {
        const prediction none{w_.t_w, w_.t_w, T(0), 0, {T(1), T(0)}};
        T v = T(f_(w_.t_s)) + w_.shift - w_.a * w_.y_s;
        if (!(v != T(0)) || !is_finite(v)) return none;
        const int dir = v > T(0) ? +1 : -1;
        const T level = dir > 0 ? w_.up : w_.dn;
        T t = w_.t_s + (level - w_.y_s) / v;
        T y = T(0);
        decay_pair<T> d{T(1), T(0)};
        bool met = false;
        for (int it = 0; it < 8; ++it) {
            if (!(t > w_.t_s) || !(t < w_.t_w)) return none;
            d = decay_and_integral(w_.a, t - w_.t_s);
            y = closed_form(f_, w_.t_s, w_.y_s, w_.a, w_.shift, t, d);
            if (abs_of(y - level) <= w_.eta / T(8)) {
                met = true;
                break;
            }
            v = T(f_(t)) + w_.shift - w_.a * y;
            if (!(v != T(0))) break;
            t -= (y - level) / v;
        }
        if (!(t > w_.t_s) || !(t < w_.t_w)) return none;
        const T past = w_.t_s + (t - w_.t_s) * T(1.02);
        return {past < w_.t_w ? past : w_.t_w, t, y, met ? dir : 0, d};
    }

    /// Constant forcing: y moves monotonically from y_s towards y_eq = g/a (a > 0), so it meets
    /// the level on that side at most once, at a time known in closed form. nullopt hands the
    /// decision to the general search (a <= 0, y_s not strictly between the levels, or rounding
    /// puts the closed form's value at that time off the level).
    [[nodiscard]] std::optional<crossing<T>> constant() const {
        using std::log1p;
        if (!(w_.a > T(0)) || !(w_.y_s < w_.up && w_.y_s > w_.dn)) return std::nullopt;
        const T y_eq = (T(f_.piece_value(w_.t_s)) + w_.shift) / w_.a;
        if (!is_finite(y_eq)) return std::nullopt;
        const bool rising = y_eq > w_.y_s;
        if (rising ? !(y_eq > w_.up) : !(y_eq < w_.dn)) return crossing<T>{false, w_.t_w, T(0), 0}; // settles inside
        const T level = rising ? w_.up : w_.dn;
        const T t = w_.t_s + log1p((w_.y_s - level) / (level - y_eq)) / w_.a;
        if (!is_finite(t) || !(t > w_.t_s)) return std::nullopt;
        if (!(t < w_.t_w)) return crossing<T>{false, w_.t_w, T(0), 0};
        const T y = value(t);
        if (!(abs_of(y - level) <= w_.eta / T(8))) return std::nullopt;
        return crossing<T>{true, t, y, rising ? +1 : -1};
    }

    [[nodiscard]] crossing<T> root(const slab& s, T y2, T level, int dir) const {
        using std::abs;
        T t_last = s.t1, y_last = s.y1; // Newton asks h'(t) right after h(t): one closed form each
        auto h = [&](T t) {
            t_last = t;
            y_last = value(t);
            return y_last - level;
        };
        auto dh = [&](T t) { return T(f_(t)) + w_.shift - w_.a * (t == t_last ? y_last : value(t)); }; // y' from the ODE itself
        const T t = newton_root(h, dh, s.t1, s.y1 - level, s.t2, y2 - level, w_.eta / T(8));
        const T y = value(t);
        const char* side = w_.side == bound::lower ? "lower" : "upper";
        if (!(abs(y - level) <= w_.eta / T(4)) && w_.a < T(0))
            throw blow_up_error(message("the ", side, " bound grows without limit: it reached y = ", y, " at t = ", t, " on the cell [", w_.dn,
                                        ", ", w_.up, "], whose line has slope ", w_.a,
                                        " < 0 (the resistance decreases there). Either the exact solution blows up in finite "
                                        "time, or the cell is too wide to bracket it: narrower cells (options.edges, width_tol) give a bracket"));
        if (!(abs(y - level) <= w_.eta / T(4))) return overshoot(s, level, dir, t);
        return {true, t, y, dir};
    }

    /// The monotone slab s ends past the level, but no time puts the bound within eta/4 of it:
    /// bisect to adjacent representable times a < b with the level reached at b only, and end at
    /// b with the enclosure of [a, b] (the flow is monotone on s, so before a it stayed on the near
    /// side of y(a), inside the padded cell).
    [[nodiscard]] crossing<T> overshoot(const slab& s, T level, int dir, T t_newton) const {
        auto beyond = [&](T y) { return dir > 0 ? !(y < level) : !(y > level); };
        T ta = s.t1, tb = s.t2;
        if (t_newton > ta && t_newton < tb) (beyond(value(t_newton)) ? tb : ta) = t_newton;
        for (T m = ta + (tb - ta) / T(2); m > ta && m < tb; m = ta + (tb - ta) / T(2)) (beyond(value(m)) ? tb : ta) = m;
        const T yb = value(tb);
        crossing<T> c{true, tb, yb, dir};
        c.widened = true;
        c.reach = enclose({ta, value(ta), tb}, yb).enc;
        return c;
    }

    const F& f_;
    crossing_window<T> w_;
};

} // namespace sectan::detail
