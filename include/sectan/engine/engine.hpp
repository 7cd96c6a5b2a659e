// sectan::detail: the engine, assembled once for every front end.
//
// solve, stepper and fleet all run the same machine: a partition of y built where the bounds go
// (partition.hpp), two trackers that move the bounds through it (tracker.hpp), and, for solve,
// the width certificate (width.hpp). make_engine is the one place that turns options into a
// partition, seats it, and checks the inputs that decide where the bounds start; the front ends
// differ only in the time scale they give it (solve: its span, steppers: 3600 s) and in how they
// drive the trackers.
#pragma once

#include <sectan/engine/checks.hpp>
#include <sectan/engine/partition.hpp>
#include <sectan/engine/tracker.hpp>
#include <sectan/options.hpp>
#include <sectan/state.hpp>

#include <memory>
#include <type_traits>
#include <vector>

namespace sectan::detail {

template <class T, class R>
class engine {
public:
    using partition_type = partition<T, R>;
    using tracker_type = tracker<T, R>;

    engine() = default;
    /// The partition options `o` ask for. default_horizon: the strip measure's time scale unless
    /// options.horizon is given; refinement k: adaptive cells sized for 0.9 width_tol / 4^k.
    /// riccati: cells add Riccati quadratics where tighter (solve with piecewise-constant forcing).
    engine(const R& r, const options& o, T default_horizon, int refinement, bool riccati = false) : max_segments_(o.max_segments) {
        const T horizon = o.horizon ? T(*o.horizon) : default_horizon;
        if (o.edges.empty()) {
            tol_ = T(o.width_tol.value_or(1e-6));
            T target = tol_ * T(0.9);
            for (int k = 0; k < refinement; ++k) target /= T(4);
            part_ = std::make_shared<partition_type>(r, target, horizon);
        } else {
            part_ = std::make_shared<partition_type>(r, std::vector<T>(o.edges.begin(), o.edges.end()), horizon);
        }
        part_->max_cells = o.max_intervals;
        part_->pad_scale = T(100) * tol_; // the padding floor follows width_tol (adaptive mode only)
        part_->width_tol = o.width_tol.value_or(1e-6);
        part_->refinement = refinement;
        part_->riccati = riccati;
        if (o.anchor) anchor_ = T(*o.anchor);
    }

    /// Seats the partition (at options.anchor, else at y0) and returns the cell of a bound that
    /// starts at y0; on an edge, the one the solution moves into (direction: the sign of y').
    [[nodiscard]] int start(T y0, T direction) {
        if (!anchor_) return part_->start(y0, direction);
        (void)part_->start(*anchor_, T(0));
        return part_->locate(y0, direction);
    }
    /// The cell that holds y (on an edge, the upper one), once started.
    [[nodiscard]] int locate(T y) { return part_->locate(y); }
    /// Checks a start value: finite and inside the resistance's domain.
    template <class Name>
    void require_start(T y, const Name& name) const {
        require_in_domain(y, part_->domain_min(), name);
    }
    /// A bound seated at (t0, y0) in cell k.
    [[nodiscard]] tracker_type bound_at(bound b, T t0, T y0, int k) const {
        tracker_type tr(*part_, b, t0, y0, k);
        tr.max_events = max_segments_;
        return tr;
    }

    /// The partition as values, and the bound a tracker state describes (stepper and fleet state).
    [[nodiscard]] partition_extent<T> extent() const {
        const partition_type& p = *part_;
        return {p.seat(), p.seat_direction(), p.first_index(), p.size(), p.cells().front().lo, p.cells().back().hi,
                p.riccati ? bracket_order::riccati : bracket_order::linear};
    }
    [[nodiscard]] static bound_state<T> export_bound(const typename tracker_type::state& s) noexcept {
        return {s.t, s.y, s.cell, s.hold_lo, s.hold_hi, s.holding, s.domain_hold};
    }
    /// Seats this (unstarted) engine's partition as e says and grows it to e's cells; they must
    /// span e's [lo, hi], else the resistance or the options differ from the state's.
    void rebuild(const partition_extent<T>& e) {
        require_in_domain(e.seat, part_->domain_min(), "partition state: seat");
        if ((e.order == bracket_order::riccati) != part_->riccati)
            throw invalid_argument(message("partition state: taken under the ", e.order == bracket_order::riccati ? "riccati" : "linear",
                                           " bracket order, these options give the ", part_->riccati ? "riccati" : "linear",
                                           " one: restore with the options the state was taken with"));
        part_->regrow(e.seat, e.direction, e.first, e.count);
        const T lo = part_->cells().front().lo, hi = part_->cells().back().hi;
        if (!(lo == e.lo && hi == e.hi))
            throw invalid_argument(message("partition state: the cells rebuilt from this resistance and these options span [", lo, ", ",
                                           hi, "], the state's [", e.lo, ", ", e.hi,
                                           "]: restore with the resistance and options the state was taken with"));
    }
    /// A tracker at bound state s, on the partition rebuild() made (its cells checked).
    [[nodiscard]] tracker_type import_bound(bound b, const bound_state<T>& s, const char* name) const {
        require_finite_arg(s.t, message(name, ".t"));
        require_in_domain(s.y, part_->domain_min(), message(name, ".y"));
        const int first = part_->first_index(), last = first + static_cast<int>(part_->size()) - 1;
        for (const int k : {s.cell, s.hold_lo, s.hold_hi})
            if (k < first || k > last)
                throw invalid_argument(message(name, ": cell ", k, " is not in the partition's cells ", first, " .. ", last));
        tracker_type tr = bound_at(b, s.t, s.y, s.cell);
        tr.load({{s.cell, s.hold_lo, s.hold_hi, s.holding, s.domain_hold}, s.t, s.y});
        return tr;
    }

    [[nodiscard]] partition_type& cells() const noexcept { return *part_; }
    /// The partition, shared by copies of the engine (steppers of one hull, checkpoints).
    [[nodiscard]] const std::shared_ptr<partition_type>& shared() const noexcept { return part_; }
    void adopt(std::shared_ptr<partition_type> part) noexcept { part_ = std::move(part); }
    /// Adaptive mode's width_tol (0 with explicit edges).
    [[nodiscard]] T width_tol() const noexcept { return tol_; }
    [[nodiscard]] bool adaptive() const noexcept { return tol_ > T(0); }
    [[nodiscard]] std::size_t max_segments() const noexcept { return max_segments_; }

private:
    std::shared_ptr<partition_type> part_;
    std::optional<T> anchor_;
    T tol_ = T(0);
    std::size_t max_segments_ = 50'000'000;
};

/// The engine for resistance r under options o, after checking both.
template <class T, class R>
[[nodiscard]] engine<T, R> make_engine(const R& r, const options& o, T default_horizon, int refinement = 0, bool riccati = false) {
    validate_options(o);
    sectan::validate_model(r);
    return engine<T, R>(r, o, default_horizon, refinement, riccati);
}

/// Whether solve runs the Riccati order: asked for, forcing constant on pieces, a rigorous R'''
/// bound, and a built-in floating-point scalar (the closed form's rounding bound assumes one).
/// `automatic` takes it for width_tol <= 1e-4 (bench/riccati.cpp: there it is faster on
/// the ship run, above it the 3600 outputs' tanh cost more than the segments it saves).
template <class T, class R, class F>
[[nodiscard]] bool riccati_order(const options& o) {
    if constexpr (PiecewiseConstantForcing<F, T> && HasThirdDerivativeBound<R, T> && std::is_floating_point_v<T>)
        return o.order == bracket_order::riccati ||
               (o.order == bracket_order::automatic && o.edges.empty() && o.width_tol.value_or(1e-6) <= 1e-4);
    else
        return false;
}

} // namespace sectan::detail
