// sectan CVODE backend: the C callbacks CVODE calls, bridging to type-erased C++ callables.
//
// CVODE takes plain function pointers, so the user's callables are erased behind one struct
// passed as CVODE's user data. Exceptions must not cross the C frames of CVODE: a callback
// catches, stores the exception and returns an error code; the driver rethrows it once CVode
// has returned.
#pragma once

#include <sectan/cvode/detail/handles.hpp>
#include <sectan/error.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <span>

namespace sectan::cvode::detail {

/// The problem as CVODE sees it: y' = rhs(t, y), optional dF/dy, optional root levels.
struct callbacks {
    const void* rhs_object = nullptr;
    double (*rhs)(const void*, double t, double y) = nullptr;
    const void* jac_object = nullptr;
    double (*jac)(const void*, double t, double y) = nullptr;  // null: CVODE's difference quotient
    std::span<const double> levels;                            // roots of y - levels[i]
    // The piece being integrated, as the times rhs and jac are called at: CVODE's t clamped into
    // [t_lo, t_hi], the doubles strictly inside the piece (see inside_piece()).
    double t_lo = -std::numeric_limits<double>::infinity();
    double t_hi = std::numeric_limits<double>::infinity();

    std::exception_ptr fatal;        // thrown by a callback: ends the solve, rethrown as is
    std::exception_ptr recoverable;  // last domain_error: CVODE retried with a smaller step
    bool saw_non_finite = false;     // last rhs value that was NaN/inf, for the error message
    double bad_t = 0, bad_y = 0, bad_value = 0;
};

/// The times CVODE may call the right-hand side at while it integrates the piece [a, b], for
/// callbacks::t_lo and t_hi: the doubles strictly inside it. CVODE (6.4 and 7.x alike) cuts the
/// step that would pass the stop time b to (b - t_n)(1 - 4 eps); t_n plus that rounds to b itself
/// unless the step is longer than about |b| / 8, so the corrector of a piece's last step evaluates
/// the right-hand side at t = b. At a break the forcing then already has the next piece's value
/// (piecewise forcing is right-continuous) and the step integrates a jump: BDF's error test
/// rejects it until the step is tiny, at the cost of dozens of failures per break; Adams' error
/// test at high order accepts it and loses ~1e-5 of accuracy per break. Clamping t one ulp inside
/// keeps each jump out of both pieces it separates, whichever side the right-hand side assigns
/// the break time to; for a right-hand side continuous in t the shift costs |df/dt| ulp(b), far
/// below any tolerance.
struct piece_times {
    double lo, hi;
};
[[nodiscard]] inline piece_times inside_piece(double a, double b) {
    const double lo = std::nextafter(a, std::numeric_limits<double>::infinity());
    const double hi = std::nextafter(b, -std::numeric_limits<double>::infinity());
    if (lo <= hi) return {lo, hi};
    const double mid = a + (b - a) / 2;  // no double strictly inside (piece_ends prevents this)
    return {mid, mid};
}

template <class Fn>
double call_erased(const void* object, double t, double y) {
    return (*static_cast<const Fn*>(object))(t, y);
}

/// CVRhsFn. A non-finite value or a sectan::domain_error (y stepped out of the resistance's
/// domain during a trial step) is recoverable: CVODE cuts the step and tries again.
inline int rhs_thunk(real t, N_Vector y, N_Vector ydot, void* data) {
    auto& cb = *static_cast<callbacks*>(data);
    const double yv = NV_Ith_S(y, 0);
    t = std::clamp<double>(t, cb.t_lo, cb.t_hi);
    try {
        const double v = cb.rhs(cb.rhs_object, t, yv);
        if (!std::isfinite(v)) {
            cb.saw_non_finite = true;
            cb.bad_t = t;
            cb.bad_y = yv;
            cb.bad_value = v;
            return 1;
        }
        NV_Ith_S(ydot, 0) = v;
        return 0;
    } catch (const sectan::domain_error&) {
        cb.recoverable = std::current_exception();
        return 1;
    } catch (...) {
        cb.fatal = std::current_exception();
        return -1;
    }
}

/// CVLsJacFn for the 1x1 dense Jacobian.
inline int jac_thunk(real t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* data, N_Vector,
                     N_Vector, N_Vector) {
    auto& cb = *static_cast<callbacks*>(data);
    try {
        const double v = cb.jac(cb.jac_object, std::clamp<double>(t, cb.t_lo, cb.t_hi), NV_Ith_S(y, 0));
        if (!std::isfinite(v)) return 1;  // recoverable: CVODE retries the step
        SUNDenseMatrix_Data(jac)[0] = v;
        return 0;
    } catch (const sectan::domain_error&) {
        cb.recoverable = std::current_exception();
        return 1;
    } catch (...) {
        cb.fatal = std::current_exception();
        return -1;
    }
}

/// CVRootFn: one root function per level, g_i = y - level_i.
inline int root_thunk(real /*t*/, N_Vector y, real* gout, void* data) {
    const auto& cb = *static_cast<const callbacks*>(data);
    const double yv = NV_Ith_S(y, 0);
    for (std::size_t i = 0; i < cb.levels.size(); ++i) gout[i] = yv - cb.levels[i];
    return 0;
}

} // namespace sectan::cvode::detail
