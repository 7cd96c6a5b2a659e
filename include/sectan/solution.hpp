// sectan: a solved bracket [lower(t), upper(t)] of the solution of y' + R(y) = F(t).
#pragma once

#include <sectan/concepts.hpp>
#include <sectan/engine/closed_form.hpp>
#include <sectan/engine/defect.hpp>
#include <sectan/forcing.hpp>
#include <sectan/numeric/kernels.hpp>
#include <sectan/numeric/rounding.hpp>
#include <sectan/segment.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace sectan {

/// A sub-interval of y with the two lines the engine used there.
template <class T = double>
struct interval {
    T lo;
    T hi;
    T slope;
    T intercept_above; ///< slope*y + intercept_above >= R(y) on the interval (drives the lower bound)
    T intercept_below; ///< slope*y + intercept_below <= R(y) on the interval (drives the upper bound)
    curvature kind;
};

template <class T, class F>
class solution;

/// Everything a solution holds, as plain values: solution::parts() and solution::from_parts().
template <class T, class F>
struct solution_parts {
    F forcing; ///< as the engine used it (solution::forcing())
    T t0, t_end;
    std::vector<segment<T>> lower, upper;
    std::vector<switch_event<T>> switches;
    std::vector<interval<T>> intervals;
    T max_width;
    /// The corrected order's steps (empty for the other orders): the bracket is their
    /// intersection with the segments'.
    std::vector<detail::defect_step<T>> corrected{};
};

namespace detail {
/// Fills a solution piece by piece (what sectan::solve does) and hands it over, indexed, once:
/// a solution is never seen half-built and cannot be changed afterwards.
template <class T, class F>
class solution_builder {
public:
    solution_builder(F forcing, T t0, T t_end);
    /// Where a tracker records the segments of bound b, and both bounds' events.
    [[nodiscard]] std::vector<segment<T>>& segments(bound b) noexcept;
    [[nodiscard]] std::vector<switch_event<T>>& events() noexcept;
    [[nodiscard]] const F& forcing() const noexcept;
    void add_interval(const interval<T>& c);
    void set_max_width(T w) noexcept;
    /// Intersects a finished solution with a corrected bracket of certified width `w`.
    static void attach_correction(solution<T, F>& s, std::vector<defect_step<T>> steps, T w);
    /// The finished solution (its time index built).
    [[nodiscard]] solution<T, F> finish() &&;

private:
    solution<T, F> sol_;
};
} // namespace detail

/// The result of sectan::solve: both bounds as piecewise closed forms, evaluable anywhere in
/// [t0, t_end] in O(log segments) without allocating. Times within a few ulps outside [t0, t_end]
/// (an end time computed another way, e.g. T * 200 / 200.0) are taken as that end:
/// end_slack() says how far.
template <class T, class F>
class solution {
public:

    [[nodiscard]] T lower(T t) const { return eval(bound::lower, t); }
    [[nodiscard]] T upper(T t) const { return eval(bound::upper, t); }
    [[nodiscard]] T mid(T t) const { return (lower(t) + upper(t)) / T(2); }
    [[nodiscard]] T width(T t) const { return upper(t) - lower(t); }

    /// Vectorised evaluation at many times (any order; sorted input is walked linearly).
    template <class Derived>
    [[nodiscard]] Eigen::Array<T, Eigen::Dynamic, 1> lower(const Eigen::ArrayBase<Derived>& ts) const { return eval_many(bound::lower, ts); }
    template <class Derived>
    [[nodiscard]] Eigen::Array<T, Eigen::Dynamic, 1> upper(const Eigen::ArrayBase<Derived>& ts) const { return eval_many(bound::upper, ts); }
    template <class Derived>
    [[nodiscard]] Eigen::Array<T, Eigen::Dynamic, 1> mid(const Eigen::ArrayBase<Derived>& ts) const {
        return (lower(ts) + upper(ts)) / T(2);
    }
    template <class Derived>
    [[nodiscard]] Eigen::Array<T, Eigen::Dynamic, 1> width(const Eigen::ArrayBase<Derived>& ts) const {
        return upper(ts) - lower(ts);
    }

    /// Both bounds at the n evenly spaced times t_first + i dt, i = 0 .. n-1 (each computed as
    /// multiply_add(i, dt, t_first)), into lower_out and upper_out (resized to n). Checks dt and
    /// both ends first, so on bad input (a clear sectan::invalid_argument) the outputs are left
    /// as they were. Under piecewise-constant forcing the times inside one linear segment after
    /// its first are stepped by the recurrence y <- y E + G, one multiply-add a value, widened
    /// once per run by the rounding it can carry and by 2 end_slack() of time (so each value
    /// brackets the solution at the computed time and at the exact t_first + i dt;
    /// docs/method.md, "Evenly spaced outputs"). Under forcing::piecewise_linear the same with
    /// y <- y E + G_m, G_m = G_0 + m D (two multiply-adds a value), restarted from the closed
    /// form every 256 steps and short of the forcing's next break, each value widened by the
    /// rounding its steps can carry. A Riccati segment (piecewise-constant forcing) steps the
    /// stepper's Moebius map y <- (A y + B) / (C y + D) + allowance, one division a value.
    /// Other segments and forcings: lower(t), upper(t). Under the corrected order each value is
    /// also intersected with the corrected bracket at its computed time, as lower(t)/upper(t) are.
    void evaluate_evenly(T t_first, T dt, Eigen::Index n, Eigen::Array<T, Eigen::Dynamic, 1>& lower_out,
                         Eigen::Array<T, Eigen::Dynamic, 1>& upper_out) const {
        if (n < 0) throw invalid_argument(detail::message("evaluate_evenly: n = ", n, " must be >= 0"));
        if (n > 1 && !(detail::is_finite(dt) && dt > T(0)))
            throw invalid_argument(detail::message("evaluate_evenly: dt = ", dt, " must be finite and > 0"));
        if (n > 0) {
            (void)checked_time(t_first);
            (void)checked_time(evenly_time(t_first, dt, n - 1));
        }
        lower_out.resize(n);
        upper_out.resize(n);
        eval_evenly(bound::lower, t_first, dt, n, lower_out);
        eval_evenly(bound::upper, t_first, dt, n, upper_out);
    }

    [[nodiscard]] T t0() const noexcept { return t0_; }
    [[nodiscard]] T t_end() const noexcept { return t_end_; }
    /// The segments of one bound, in time order.
    [[nodiscard]] const std::vector<segment<T>>& segments(bound b) const noexcept { return b == bound::lower ? lower_ : upper_; }
    /// Every switching event of both bounds, in time order.
    [[nodiscard]] const std::vector<switch_event<T>>& switches() const noexcept { return events_; }
    /// The sub-intervals of y the solve created, in increasing y.
    [[nodiscard]] const std::vector<interval<T>>& intervals() const noexcept { return intervals_; }
    /// A certified bound on max over [t0, t_end] of upper(t) - lower(t).
    [[nodiscard]] T max_width() const noexcept { return max_width_; }
    /// The corrected order's steps, in time order (empty unless it ran, docs/method.md
    /// "Corrected brackets"): lower() and upper() are then also bounded by theirs.
    [[nodiscard]] const std::vector<detail::defect_step<T>>& corrected_steps() const noexcept { return corrected_; }
    /// The forcing as the engine used it (a resampled callable is a forcing::sampled).
    [[nodiscard]] const F& forcing() const noexcept { return forcing_; }

    /// The solution as plain values (to save it: a file, a pickle, another process).
    [[nodiscard]] solution_parts<T, F> parts() const { return {forcing_, t0_, t_end_, lower_, upper_, events_, intervals_, max_width_, corrected_}; }
    /// The solution whose parts() p are: evaluates to the same bits. A solution is only as good as
    /// its parts: this checks their structure (each bound's segments finite and joined end to start
    /// from t0 to t_end, the width finite), not the bracket, so give it what parts() returned.
    [[nodiscard]] static solution from_parts(solution_parts<T, F> p) {
        if (!(detail::is_finite(p.t0) && detail::is_finite(p.t_end) && p.t_end > p.t0))
            throw invalid_argument(detail::message("solution parts: [t0, t_end] = [", p.t0, ", ", p.t_end, "] is not a finite span"));
        if (!(detail::is_finite(p.max_width) && p.max_width >= T(0)))
            throw invalid_argument(detail::message("solution parts: max_width = ", p.max_width, " is not finite and >= 0"));
        for (const bound b : {bound::lower, bound::upper}) {
            const auto& segs = b == bound::lower ? p.lower : p.upper;
            const char* name = b == bound::lower ? "lower" : "upper";
            if (segs.empty()) throw invalid_argument(detail::message("solution parts: no ", name, " segments"));
            for (std::size_t i = 0; i < segs.size(); ++i) {
                const segment<T>& s = segs[i];
                const T start = i == 0 ? p.t0 : segs[i - 1].t_end;
                bool ok = s.t_start == start && s.t_end >= s.t_start && (i + 1 < segs.size() || s.t_end == p.t_end);
                for (T v : {s.y_start, s.y_end, s.slope, s.intercept, s.rounding}) ok = ok && detail::is_finite(v);
                if (!ok)
                    throw invalid_argument(detail::message("solution parts: ", name, " segment ", i, " on [", s.t_start, ", ", s.t_end,
                                                           "] is not finite or does not join the one before (t0 = ", p.t0,
                                                           ", t_end = ", p.t_end, ")"));
            }
        }
        for (std::size_t i = 0; i < p.corrected.size(); ++i) {
            const auto& c = p.corrected[i];
            bool ok = c.t_start == (i == 0 ? p.t0 : p.corrected[i - 1].t_end) && c.t_end > c.t_start &&
                      (i + 1 < p.corrected.size() || c.t_end == p.t_end) && c.below >= T(0) && c.above >= T(0);
            for (T v : {c.c[0], c.c[1], c.c[2], c.c[3], c.below, c.above}) ok = ok && detail::is_finite(v);
            if (!ok)
                throw invalid_argument(detail::message("solution parts: corrected step ", i, " on [", c.t_start, ", ", c.t_end,
                                                       "] is not finite or does not join the one before (t0 = ", p.t0,
                                                       ", t_end = ", p.t_end, ")"));
        }
        solution s(std::move(p.forcing), p.t0, p.t_end);
        s.corrected_ = std::move(p.corrected);
        s.lower_ = std::move(p.lower);
        s.upper_ = std::move(p.upper);
        s.events_ = std::move(p.switches);
        s.intervals_ = std::move(p.intervals);
        s.max_width_ = p.max_width;
        s.index();
        return s;
    }

    /// How far outside [t0, t_end] a time is still taken as the nearer end: 4 ulps of the larger
    /// of |t0|, |t_end| (and of 1).
    [[nodiscard]] T end_slack() const noexcept {
        using std::abs;
        return numeric::rounding::end_time<T> * std::max({abs(t0_), abs(t_end_), T(1)});
    }

private:
    friend class detail::solution_builder<T, F>;
    solution(F forcing, T t0, T t_end) : forcing_(std::move(forcing)), t0_(t0), t_end_(t_end) {}

    /// Builds the search index of the segments' start times (the builder's last step).
    void index() {
        for (auto [segs, starts] : {std::pair{&lower_, &lower_starts_}, std::pair{&upper_, &upper_starts_}}) {
            starts->resize(segs->size());
            for (std::size_t i = 0; i < segs->size(); ++i) (*starts)[i] = (*segs)[i].t_start;
        }
    }

    [[nodiscard]] const segment<T>& find(const std::vector<segment<T>>& segs, T t) const {
        const std::vector<T>& starts = &segs == &lower_ ? lower_starts_ : upper_starts_;
        const auto it = std::upper_bound(starts.begin(), starts.end(), t);
        return segs[it == starts.begin() ? 0 : static_cast<std::size_t>(it - starts.begin()) - 1];
    }
    /// t itself, or the nearer end when t lies within end_slack() outside [t0, t_end].
    [[nodiscard]] T checked_time(T t) const {
        if (t >= t0_ && t <= t_end_) return t;
        const T slack = end_slack();
        if (t < t0_ && t >= t0_ - slack) return t0_;
        if (t > t_end_ && t <= t_end_ + slack) return t_end_;
        throw invalid_argument(detail::message("t = ", t, " is outside the solved interval [", t0_, ", ", t_end_, "]"));
    }
    [[nodiscard]] T eval(bound b, T t) const {
        t = checked_time(t);
        const auto& segs = segments(b);
        return intersect(b, detail::segment_value(find(segs, t), forcing_, b, t), t);
    }
    /// v, tightened by the corrected bracket where there is one.
    [[nodiscard]] T intersect(bound b, T v, T t) const {
        if (corrected_.empty()) return v;
        const T c = detail::defect_value(corrected_, b, t);
        return b == bound::lower ? std::max(v, c) : std::min(v, c);
    }
    template <class Derived>
    [[nodiscard]] Eigen::Array<T, Eigen::Dynamic, 1> eval_many(bound b, const Eigen::ArrayBase<Derived>& ts) const {
        const auto& segs = segments(b);
        Eigen::Array<T, Eigen::Dynamic, 1> out(ts.size());
        std::size_t k = 0;
        for (Eigen::Index i = 0; i < ts.size();) {
            const T t = checked_time(T(ts(i)));
            if (!(t == T(ts(i)))) { // taken as an end: evaluated there, alone
                out(i) = detail::segment_value(find(segs, t), forcing_, b, t);
                ++i;
                continue;
            }
            // Walk forward for sorted input, fall back to bisection otherwise.
            if (!(k < segs.size() && t >= segs[k].t_start && (k + 1 == segs.size() || t < segs[k + 1].t_start))) {
                if (k + 1 < segs.size() && t >= segs[k + 1].t_start && (k + 2 == segs.size() || t < segs[k + 2].t_start))
                    ++k;
                else
                    k = static_cast<std::size_t>(&find(segs, t) - segs.data());
            }
            // The run of sorted times inside segment k.
            const T t_next = k + 1 < segs.size() ? segs[k + 1].t_start : detail::infinity<T>;
            Eigen::Index j = i + 1;
            while (j < ts.size() && T(ts(j)) >= t && T(ts(j)) < t_next && T(ts(j)) <= t_end_) ++j;
            eval_run(segs[k], b, ts, i, j, out);
            i = j;
        }
        if (!corrected_.empty())
            for (Eigen::Index i = 0; i < ts.size(); ++i) out(i) = intersect(b, out(i), checked_time(T(ts(i))));
        return out;
    }

    /// t_first + i dt; i = 0 is t_first whatever dt is (n = 1 needs no spacing).
    [[nodiscard]] static T evenly_time(T t_first, T dt, Eigen::Index i) noexcept {
        return i == 0 ? t_first : numeric::multiply_add(T(i), dt, t_first);
    }

    /// Steps of the piecewise-linear and Riccati output recurrences between two closed-form values.
    static constexpr Eigen::Index output_anchor = 256;

    /// evaluate_evenly for one bound (times already checked).
    void eval_evenly(bound b, T t_first, T dt, Eigen::Index n, Eigen::Array<T, Eigen::Dynamic, 1>& out) const {
        const auto& segs = segments(b);
        std::size_t k = 0;
        for (Eigen::Index i = 0; i < n;) {
            const T t_raw = evenly_time(t_first, dt, i);
            const T t = checked_time(t_raw);
            if (!(t == t_raw)) { // taken as an end: evaluated there, alone
                out(i++) = detail::segment_value(find(segs, t), forcing_, b, t);
                continue;
            }
            while (k + 1 < segs.size() && t >= segs[k + 1].t_start) ++k; // times increase: walk forward
            const segment<T>& s = segs[k];
            // The run of times inside segment k, short of its end (t_end returns y_end exactly).
            const T t_next = k + 1 < segs.size() ? segs[k + 1].t_start : t_end_;
            const Eigen::Index j = run_end(t_first, dt, i, n, std::min(t_next, s.t_end));
            const Eigen::Index done = eval_recurrence(s, b, t_first, dt, i, j, out);
            for (Eigen::Index m = done; m < j; ++m) out(m) = detail::segment_value(s, forcing_, b, evenly_time(t_first, dt, m));
            i = j;
        }
        if (!corrected_.empty()) // as lower(t)/upper(t): at the computed time
            for (Eigen::Index i = 0; i < n; ++i) out(i) = intersect(b, out(i), checked_time(evenly_time(t_first, dt, i)));
    }
    /// The first j in (i, n] with evenly_time(j) >= limit (n: none), from an estimate corrected
    /// both ways (the computed times are non-decreasing in j: the same j as a scan from i + 1).
    [[nodiscard]] static Eigen::Index run_end(T t_first, T dt, Eigen::Index i, Eigen::Index n, T limit) noexcept {
        const T guess = (limit - t_first) / dt; // NaN or huge only for a far limit: clamped
        Eigen::Index j = guess >= T(n) ? n : guess > T(i + 1) ? static_cast<Eigen::Index>(guess) : i + 1;
        while (j > i + 1 && !(evenly_time(t_first, dt, j - 1) < limit)) --j;
        while (j < n && evenly_time(t_first, dt, j) < limit) ++j;
        return j;
    }
    /// The output recurrence on the times t_first + m dt, m = i .. j-1 (out(i..j-1); the caller
    /// has checked evenly_time(i) as it is) of a linear segment with slope
    /// >= 0 under piecewise-constant or piecewise-linear forcing: writes out(i..done-1) and
    /// returns done (i: not applicable, nothing written; the caller evaluates the rest).
    /// The first value is segment_value at evenly_time(i); the others step y <- y E + G (G_m = G_0 + m D
    /// for a linear piece) from its unpadded closed form and get the [output-run] allowance
    /// ([output-run-linear] and [local-line]) for the steps plus the time term.
    [[nodiscard]] Eigen::Index eval_recurrence(const segment<T>& s, bound b, T t_first, T dt, Eigen::Index i, Eigen::Index j,
                                               Eigen::Array<T, Eigen::Dynamic, 1>& out) const {
        if constexpr (std::is_same_v<F, forcing::piecewise_linear<T>> && std::is_floating_point_v<T>) {
            return eval_linear_recurrence(s, b, t_first, dt, i, j, out);
        } else if constexpr (PiecewiseConstantForcing<F, T> && std::is_floating_point_v<T>) {
            using std::abs;
            if (s.quad != T(0)) return eval_riccati_recurrence(s, b, t_first, dt, i, j, out);
            j = recurrence_run_end(s, t_first, dt, i, j);
            if (j == i) return i;
            const T t = evenly_time(t_first, dt, i);
            const T sg = b == bound::lower ? T(-1) : T(1);
            const T a = s.slope;
            const T force = T(forcing_.piece_value(s.t_start)), band = T(forcing_.band(s.t_start));
            const T shift = sg * band - s.intercept;
            const T g = force + shift;
            T y = detail::closed_form(forcing_, s.t_start, s.y_start, a, shift, t); // = segment_value - sg rounding
            out(i) = y + sg * s.rounding;
            const auto step = numeric::decay_and_integral(a, dt);
            const T g_step = g * step.i0;
            T y_max = abs(y);
            for (Eigen::Index m = i + 1; m < j; ++m) {
                y = numeric::multiply_add(y, step.e, g_step);
                out(m) = y;
                y_max = std::max(y_max, abs(y));
            }
            const T steps = T(j - i - 1);
            // g's own rounding: u of its terms, not of g (they may cancel).
            const T run = numeric::rounding::output_run_allowance(steps, y_max, (abs(force) + abs(band) + abs(s.intercept)) * step.i0);
            // The values belong to the exact times t + m dt; a reported time is within 2
            // end_slack() of one, where the bound moves at |y'| = |g - a y| at most this fast
            // (|y| itself moves on the way: the factor 1 + 4 a end_slack(), recurrence_run_end).
            const T speed = (abs(g) + a * (y_max + run + s.rounding)) * (T(1) + T(4) * a * end_slack());
            const T pad = s.rounding + run + T(2) * end_slack() * speed * (T(1) + numeric::rounding::closed_form<T>);
            for (Eigen::Index m = i + 1; m < j; ++m) out(m) += sg * pad;
            return j;
        } else {
            (void)s, (void)b, (void)t_first, (void)dt, (void)j, (void)out;
            return i;
        }
    }
    /// The end of the run out(i..j-1) the output recurrence may step (i: none), for a linear
    /// segment with slope >= 0 (|y| may grow by at most half within 2 slack: 2 slack a <= 1/2,
    /// the time term's factor 1 + 4 a slack) or a Riccati segment (eval_riccati_recurrence
    /// bounds its speed itself): every exact time t_first + m dt (m > i) lies within 2 slack of
    /// a computed one, so it must lie in the segment's forcing piece, after t_start (dt > 4
    /// slack) and before the next break (the run stops 4 slack short of it).
    [[nodiscard]] Eigen::Index recurrence_run_end(const segment<T>& s, T t_first, T dt, Eigen::Index i, Eigen::Index j) const {
        if (!(s.kind == motion::moving && j - i >= 3)) return i;
        const T slack = end_slack();
        if (s.quad == T(0) && !(s.slope >= T(0) && T(2) * slack * s.slope <= T(0.5))) return i;
        if (!(dt > T(4) * slack)) return i;
        const T brk = T(forcing_.next_break(s.t_start));
        if (!(s.t_end <= brk)) return i; // the tracker ends every segment at the forcing's breaks
        while (j - i >= 3 && !(evenly_time(t_first, dt, j - 1) < brk - T(4) * slack)) --j;
        return j - i < 3 ? i : j;
    }
    /// eval_recurrence on a Riccati segment (s.quad != 0) under piecewise-constant forcing
    /// (docs/method.md, "Evenly spaced outputs"): the bound's flow over dt is the Moebius map of
    /// the stepper's constant step, y <- (A y + B) / (C y + D) + sg allowance ([moebius-step],
    /// valid for every start in a range around the segment's values). The flow is monotone in its
    /// start, so a value on the bound's side of the exact flow stays there; the run stops where
    /// a value leaves the range. Each value after the first also gets the time term.
    [[nodiscard]] Eigen::Index eval_riccati_recurrence(const segment<T>& s, bound b, T t_first, T dt, Eigen::Index i,
                                                       Eigen::Index j, Eigen::Array<T, Eigen::Dynamic, 1>& out) const {
        using std::abs;
        j = recurrence_run_end(s, t_first, dt, i, j);
        if (j == i) return i;
        const T sg = b == bound::lower ? T(-1) : T(1);
        const auto flow = detail::riccati_flow_of(s.quad, s.slope, s.intercept, T(forcing_.piece_value(s.t_start)),
                                                  T(forcing_.band(s.t_start)), sg);
        // The exact flow runs between its end values (monotone), each within `rounding` of the
        // recorded one; the margin leaves room for the steps' allowances and the time term.
        const T scale = std::max(abs(s.y_start), abs(s.y_end));
        const T margin = s.rounding + numeric::rounding::output_range<T> * scale + std::numeric_limits<T>::min();
        const T y_lo = std::min(s.y_start, s.y_end) - margin, y_hi = std::max(s.y_start, s.y_end) + margin;
        const T y_abs = scale + margin;
        const detail::moebius_map<T> step = detail::moebius_map_of(flow, dt, y_lo, y_hi, y_abs);
        // |y'| = |g - a y - c y^2| on the range; within 2 slack of a value's time the flow moves
        // by at most that times 2 slack, which must stay inside the range (half the margin).
        // The pad's own add rounds once: epsilon of |y| more.
        const T speed = (abs(flow.g) + abs(flow.a) * y_abs + abs(flow.c) * y_abs * y_abs) * (T(1) + numeric::rounding::closed_form<T>);
        const T time_pad = T(2) * end_slack() * speed + std::numeric_limits<T>::epsilon() * y_abs;
        if (!(step.allowance < margin && time_pad <= margin / T(2))) return i; // also: not finite
        // Four chains, each stepped by the map over 4 dt (the flow's own, with its own allowance),
        // hide the division's latency; their first values come from the one-step map.
        constexpr int chains = 4;
        const detail::moebius_map<T> step4 = detail::moebius_map_of(flow, T(chains) * dt, y_lo, y_hi, y_abs); // 4 dt exact
        const bool interleave = step4.allowance < margin;
        const T pad = sg * time_pad;
        // Outside the range the allowance does not hold (for that step's |y|, or the next
        // step's start): that value and the rest pointwise.
        const auto in_range = [y_lo, y_hi](T y) { return y >= y_lo && y <= y_hi; };
        // Restarted from the closed form every output_anchor steps, so the allowances carried
        // stay that many steps' worth however long the run (a stable flow contracts them only
        // over ~1/(a dt) steps).
        for (Eigen::Index c = i; c < j; c += output_anchor + 1) {
            const Eigen::Index c_end = std::min(j, c + output_anchor + 1);
            const bool chunk_interleave = interleave && c_end - c > 2 * chains;
            T z[chains]; // the chains' values, without the time term
            z[0] = detail::segment_value(s, forcing_, b, evenly_time(t_first, dt, c));
            out(c) = z[0];
            if (!in_range(z[0])) return c + 1;
            Eigen::Index m = c + 1;
            for (T y = z[0]; m < (chunk_interleave ? c + chains : c_end); ++m) {
                y = detail::moebius_end(y, step, sg);
                if (!in_range(y)) return m;
                if (chunk_interleave) z[m - c] = y; // m - c < chains
                out(m) = y + pad;
            }
            if (!chunk_interleave) continue;
            // Value m = c + r + 4 n comes from chain r; the four divisions are independent, so
            // they overlap (a value out of range ends the run at the first of its four).
            for (; m + chains <= c_end; m += chains) {
                bool ok = true;
                for (int r = 0; r < chains; ++r) {
                    z[r] = detail::moebius_end(z[r], step4, sg);
                    ok = ok & in_range(z[r]);
                }
                if (!ok) return m;
                for (int r = 0; r < chains; ++r) out(m + r) = z[r] + pad;
            }
            for (int r = 0; m < c_end; ++m, ++r) {
                const T y = detail::moebius_end(z[r], step4, sg);
                if (!in_range(y)) return m;
                out(m) = y + pad;
            }
        }
        return j;
    }
    /// eval_recurrence under forcing::piecewise_linear (docs/method.md, "Evenly spaced outputs"):
    /// on the segment's piece F is the line L = f0 + f1 (t - t_start) of local(t_start) (the
    /// closed form's, within local_rounding of F), so the bound's exact flow from the first
    /// value obeys y_(m+1) = y_m E + G_m, G_m = (L(t_m) + shift) I0 + f1 I1 = G_0 + m D.
    [[nodiscard]] Eigen::Index eval_linear_recurrence(const segment<T>& s, bound b, T t_first, T dt, Eigen::Index i,
                                                      Eigen::Index j, Eigen::Array<T, Eigen::Dynamic, 1>& out) const {
        using std::abs;
        j = recurrence_run_end(s, t_first, dt, i, j);
        if (j == i) return i;
        const T slack = end_slack();
        const T sg = b == bound::lower ? T(-1) : T(1);
        const T a = s.slope;
        const auto line = forcing_.local(s.t_start);
        const T f0 = line.value, f1 = line.slope;
        const T shift = sg * T(forcing_.band(s.t_start)) - s.intercept;
        const T e = numeric::decay_and_integral(a, dt).e;
        T i0 = T(0), i1 = T(0);
        numeric::monomial_convolutions(a, dt, 1, [&](int n, T in) { (n == 0 ? i0 : i1) = in; });
        const T d = f1 * dt * i0;
        // The flow under F, not L: |F - L| <= local_rounding on the piece, times dt a step.
        const T line_err = T(forcing_.local_rounding(s.t_start));
        // Restarted from the closed form every output_anchor steps: the allowance stays that
        // many steps' worth however long the run (a closed form costs some 30 of these steps).
        for (Eigen::Index c = i; c < j; c += output_anchor + 1) {
            const Eigen::Index c_end = std::min(j, c + output_anchor + 1);
            const T t_c = evenly_time(t_first, dt, c);
            const T tau0 = t_c - s.t_start; // the closed form's local time of the first value
            T y = detail::closed_form(forcing_, s.t_start, s.y_start, a, shift, t_c); // = segment_value - sg rounding
            out(c) = y + sg * s.rounding;
            if (c_end - c < 2) break;
            const T g0 = numeric::multiply_add(numeric::multiply_add(f1, tau0, f0 + shift), i0, f1 * i1);
            T y_max = abs(y), m = T(0);
            for (Eigen::Index k = c + 1; k < c_end; ++k) {
                y = numeric::multiply_add(y, e, numeric::multiply_add(m, d, g0));
                m += T(1);
                out(k) = y;
                y_max = std::max(y_max, abs(y));
            }
            const T steps = m;
            const T l_max = abs(f0) + abs(shift) + abs(f1) * (tau0 + steps * dt); // |L + shift| on the chunk
            const T g_max = abs(g0) + (steps - T(1)) * abs(d);                    // |G_m|, m < steps
            // m steps after the first value the error is within m times `rate`.
            const T rate = numeric::rounding::linear_output_step_allowance(steps, y_max, g_max, l_max * i0 + abs(f1) * i1, d) + line_err * dt;
            const T near = s.rounding + steps * rate + std::numeric_limits<T>::min();
            // Times within 2 slack of the values' exact ones: |y'| <= |F + shift| + a |y| there, and
            // |y| grows by |y'| 2 slack at most on the way (2 a slack <= 1/2: the factor 1 + 4 a slack).
            const T speed = (l_max + line_err + abs(f1) * T(2) * slack + a * (y_max + near)) * (T(1) + T(4) * a * slack);
            const T base = s.rounding + std::numeric_limits<T>::min() + T(2) * slack * speed * (T(1) + numeric::rounding::closed_form<T>);
            m = T(1);
            for (Eigen::Index k = c + 1; k < c_end; ++k, m += T(1)) out(k) += sg * numeric::multiply_add(m, rate, base);
        }
        return j;
    }

    /// Values of one segment at ts(i..j-1). Engine orders (piecewise-constant forcing) take one
    /// SIMD exponential per time (Eigen's vectorised exp, within the segment's rounding allowance
    /// of the scalar path); other forcings evaluate each time in turn.
    template <class Derived>
    void eval_run(const segment<T>& s, bound b, const Eigen::ArrayBase<Derived>& ts, Eigen::Index i, Eigen::Index j,
                  Eigen::Array<T, Eigen::Dynamic, 1>& out) const {
        if constexpr (PiecewiseConstantForcing<F, T> && std::is_floating_point_v<T>) {
            if (s.kind == motion::moving && s.quad == T(0) && j - i >= 4) {
                const T sg = b == bound::lower ? T(-1) : T(1);
                const T a = s.slope;
                const T g = T(forcing_.piece_value(s.t_start)) + sg * T(forcing_.band(s.t_start)) - s.intercept;
                // Fixed-size chunks: vectorised, and no heap allocation per run.
                constexpr Eigen::Index chunk = 16;
                Eigen::Array<T, chunk, 1> z, e, em1;
                for (Eigen::Index c0 = i; c0 < j; c0 += chunk) {
                    const Eigen::Index n = std::min(chunk, j - c0);
                    for (Eigen::Index m = 0; m < chunk; ++m) z(m) = m < n ? -a * (T(ts(c0 + m)) - s.t_start) : T(0);
                    e = z.exp();
                    // expm1 on |z| <= 1/2 (where 1 - e would cancel) as its Taylor polynomial, also
                    // vectorised: the terms up to z^16/16! leave < 1e-17 relative there.
                    em1.setConstant(detail::reciprocal_factorial<T>(16));
                    for (int k = 15; k >= 1; --k) em1 = em1 * z + detail::reciprocal_factorial<T>(k);
                    em1 *= z;
                    for (Eigen::Index m = 0; m < n; ++m) {
                        const T zm = z(m), t = T(ts(c0 + m));
                        const T i0 = zm == T(0) ? t - s.t_start : ((zm < T(-0.5) || zm > T(0.5)) ? (T(1) - e(m)) / a : -em1(m) / a);
                        out(c0 + m) = t == s.t_end ? s.y_end : s.y_start * e(m) + g * i0 + sg * s.rounding;
                    }
                }
                return;
            }
        }
        if constexpr (PiecewiseConstantForcing<F, T> && std::is_floating_point_v<T>) {
            if (s.kind == motion::moving && s.quad != T(0)) { // Riccati: segment_value with the flow built once
                const T sg = b == bound::lower ? T(-1) : T(1);
                const auto flow = detail::riccati_flow_of(s.quad, s.slope, s.intercept, T(forcing_.piece_value(s.t_start)),
                                                          T(forcing_.band(s.t_start)), sg);
                for (Eigen::Index m = i; m < j; ++m) {
                    const T t = T(ts(m));
                    out(m) = t == s.t_end     ? s.y_end
                             : t == s.t_start ? s.y_start + sg * s.rounding
                                              : flow.value(s.y_start, flow.t_of(t - s.t_start).t) + sg * s.rounding;
                }
                return;
            }
        }
        for (Eigen::Index m = i; m < j; ++m) out(m) = detail::segment_value(s, forcing_, b, T(ts(m)));
    }

    F forcing_;
    T t0_;
    T t_end_;
    std::vector<segment<T>> lower_, upper_;
    std::vector<switch_event<T>> events_;
    std::vector<interval<T>> intervals_;
    T max_width_ = T(0);
    std::vector<detail::defect_step<T>> corrected_;
    /// Start times alone, contiguous: a random look-up touches 8 bytes per probe, not a segment.
    std::vector<T> lower_starts_, upper_starts_;
};

namespace detail {
template <class T, class F>
solution_builder<T, F>::solution_builder(F forcing, T t0, T t_end) : sol_(std::move(forcing), t0, t_end) {}
template <class T, class F>
std::vector<segment<T>>& solution_builder<T, F>::segments(bound b) noexcept {
    return b == bound::lower ? sol_.lower_ : sol_.upper_;
}
template <class T, class F>
std::vector<switch_event<T>>& solution_builder<T, F>::events() noexcept {
    return sol_.events_;
}
template <class T, class F>
const F& solution_builder<T, F>::forcing() const noexcept {
    return sol_.forcing_;
}
template <class T, class F>
void solution_builder<T, F>::add_interval(const interval<T>& c) {
    sol_.intervals_.push_back(c);
}
template <class T, class F>
void solution_builder<T, F>::set_max_width(T w) noexcept {
    sol_.max_width_ = w;
}
template <class T, class F>
void solution_builder<T, F>::attach_correction(solution<T, F>& s, std::vector<defect_step<T>> steps, T w) {
    s.corrected_ = std::move(steps);
    s.max_width_ = std::min(s.max_width_, w);
}
template <class T, class F>
solution<T, F> solution_builder<T, F>::finish() && {
    sol_.index();
    return std::move(sol_);
}
} // namespace detail

} // namespace sectan
