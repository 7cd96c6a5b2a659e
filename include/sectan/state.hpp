// sectan: a stepper's or a fleet's state as plain values (stepper::state(), fleet::state()), to
// keep it elsewhere (a file, a pickle, another process) and rebuild an object that steps on
// exactly as the original would have. A state is only as good as its source: restore what
// state() returned, with the resistance and options it was taken with (the rebuild checks the
// partition it grows against the state's, and the bounds' cells against it).
#pragma once

#include <sectan/options.hpp>

#include <cstddef>
#include <vector>

namespace sectan {

/// The partition of y as values. Its cells are a pure function of the resistance, the options
/// and where it was seated (engine/partition.hpp: path-independent), so seat and direction
/// regrow the same cells, first .. first + count - 1; lo and hi, the span they cover, check that.
template <class T = double>
struct partition_extent {
    T seat = T(0);      ///< the y the partition was started at (options.anchor, else the first y0)
    T direction = T(0); ///< the sign of y' the start was given (0 for steppers and fleets)
    int first = 0;      ///< index of the lowest cell (the seat's cell is 0)
    std::size_t count = 0;
    T lo = T(0), hi = T(0);
    /// The order the cells were built for (linear or riccati: what options.order resolved to).
    bracket_order order = bracket_order::linear;
};

/// One bound: time, value and the line that drives it.
template <class T = double>
struct bound_state {
    T t = T(0), y = T(0);
    int cell = 0;                 ///< the cell whose line is active
    int hold_lo = 0, hold_hi = 0; ///< holding on an edge: the cells below and above it
    bool holding = false;         ///< held still (on an edge, or at the end of the domain)
    bool domain_hold = false;     ///< held at the end of the resistance's domain
};

/// What stepper::state() returns.
template <class T = double>
struct stepper_state {
    partition_extent<T> partition;
    bound_state<T> lower, upper;
};

/// What fleet::state() returns: ship i's bounds are lower[i], upper[i] (all at time t).
template <class T = double>
struct fleet_state {
    partition_extent<T> partition;
    T t = T(0);
    std::vector<bound_state<T>> lower, upper;
    bool per_cell = false; ///< the layout the fleet chose (fleet_layout::per_cell, else per_ship)
};

} // namespace sectan
