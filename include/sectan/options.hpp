// sectan::options: how the engine partitions y, and its safety limits (solve, stepper, fleet).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace sectan {

/// The bracket solve(), stepper, fleet and mixed_fleet build (docs/method.md "Riccati brackets",
/// "Corrected brackets"; steppers and fleets, whose forcing is constant on each step, decide as
/// solve does for constant forcing: riccati or linear).
enum class bracket_order {
    linear,   ///< secant/tangent lines: strip width ~ h^2 in the cell width h
    riccati,  ///< quadratics where tighter (strip ~ h^3), solved in closed form: for
              ///< piecewise-constant forcing and a resistance with third_derivative_bound();
              ///< otherwise the linear order
    automatic, ///< riccati where it applies and width_tol <= 1e-4 (adaptive mode); for other
              ///< forcing corrected where it applies and width_tol <= 1e-3; else linear
    corrected ///< a defect-corrected bracket around a smooth approximation (width ~ h^3 in the
              ///< step h), intersected with a coarse linear one: for forcing whose pieces have
              ///< a known F'' (polynomial, sinusoid, resampled callables, ...) and a resistance
              ///< with second_derivative() and third_derivative_bound(); otherwise linear
};

/// How to partition y. Set width_tol (adaptive) or edges (explicit), not both; neither means
/// width_tol = 1e-6.
struct options {
    /// Adaptive mode: upper(t) - lower(t) <= width_tol for every t in [t0, t_end]. A cell's strip
    /// cannot drop below the rounding margins of its lines (float: 4.6e-5 at y = 1, so float
    /// needs width_tol > 5.1e-5 there); a width_tol whose cells would need less is refused with
    /// invalid_argument naming it and that bound (docs/method.md "Switching, adaptivity, guarantees").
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
    /// The bracket order.
    bracket_order order = bracket_order::linear;
};

} // namespace sectan
