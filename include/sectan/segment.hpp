// sectan: the pieces a solved bound is made of, and the events between them.
#pragma once

#include <sectan/lines.hpp>

namespace sectan {

/// How a bound evolves on a segment.
enum class motion {
    moving, ///< y' = F(t) -/+ band - (slope*y + intercept): the closed form of the active line
    holding ///< y' = 0: held on an edge (sliding mode) or at the end of the domain
};

/// One piece of a bound: on [t_start, t_end] it follows one line (or holds still).
template <class T = double>
struct segment {
    T t_start;
    T t_end;
    T y_start;   ///< the bound's value at t_start (entry value)
    T y_end;     ///< the bound's value at t_end (exit value, the next segment's entry value)
    T slope;     ///< a of the active line
    T intercept; ///< b (lower bound: the line above R) or B (upper bound: the line below R)
    T lo;        ///< the sub-interval of y whose line is active
    T hi;
    T rounding;  ///< outward allowance for rounding in evaluating the closed form on this segment
    motion kind;
    int cell;    ///< index of the sub-interval in the partition
    T quad = T(0); ///< Riccati order: the y^2 coefficient of the active quadratic (0: a line)
};

/// What happened at a switching time.
enum class event_kind {
    crossing,    ///< the bound crossed an edge and switched to the neighbouring line
    slide_start, ///< the bound reached an edge whose neighbouring line pushes it back: it holds there
    slide_end,   ///< the forcing released a held bound
    domain_hold  ///< the bound reached the end of the resistance's domain and holds there
};

/// A switching event of one bound.
template <class T = double>
struct switch_event {
    T t;
    bound which;
    event_kind kind;
    T y;         ///< the bound's value at t
    T edge;      ///< the edge involved
    int from_cell;
    int to_cell;
};

} // namespace sectan
