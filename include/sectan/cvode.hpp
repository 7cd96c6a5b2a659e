// sectan::cvode: reference solutions from SUNDIALS CVODE (not part of the umbrella header).
//
// Link the CMake target sectan::cvode (find_package(sectan CONFIG REQUIRED COMPONENTS cvode)).
//
//   std::vector<double> y = sectan::cvode::solve(sectan::power_law{1.0, 2.0},
//                                                [](double t) { return t * t + 1; },
//                                                /*t0*/ 0.0, /*y0*/ 4.0, times);
//
// solves y' = F(t) - R(y), the problem of sectan::solve, and returns y at `times`. `reference`
// returns more (statistics, level crossings, an error estimate); `integrate` solves any scalar
// ODE y' = f(t, y); `solver` keeps the CVODE memory between problems (CVodeReInit), for
// benchmarks and for many small solves. Forcing with jumps (engine orders, sampled thrust) is
// integrated piece by piece between its break times, with CVodeSetStopTime at each break and
// CVodeReInit after it, so no step straddles a jump; the right-hand side is evaluated only
// strictly inside each piece, so no step sees the value after the jump either.
//
// Every CVODE failure is thrown as sectan::solver_error naming the CVODE function, the flag
// (e.g. CV_TOO_MUCH_WORK) and the time reached; CVODE itself prints nothing.
#pragma once

#include <sectan/cvode/detail/callbacks.hpp>
#include <sectan/cvode/detail/driver.hpp>
#include <sectan/cvode/detail/handles.hpp>
#include <sectan/error.hpp>
#include <sectan/forcing.hpp>
#include <sectan/resistance.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace sectan::cvode {

/// CVODE's linear multistep family: BDF (stiff, the default) or Adams-Moulton (non-stiff).
enum class lmm { bdf, adams };

/// Solver settings. The defaults meet 1e-9 on the paper's Example 1 and 1e-8 (m/s) on a ship run.
struct options {
    double rtol = 1e-12;           ///< relative tolerance (CVodeSStolerances)
    double atol = 1e-14;           ///< absolute tolerance, in units of y
    lmm method = lmm::bdf;         ///< BDF or Adams
    long max_steps = 100000;       ///< most internal steps CVODE may take per output (CVodeSetMaxNumSteps)
    /// Error test failures allowed in one step (CVodeSetMaxErrTestFails; CVODE's default is 7).
    /// More lets CVODE shrink the step through a point where y is not smooth, e.g. where a
    /// signed_power_law with l < 1 (infinite R'(0)) crosses 0.
    int max_error_test_failures = 30;
    /// Newton convergence failures allowed in one step (CVodeSetMaxConvFails; CVODE's default is
    /// 10), for the same reason: R' is unbounded there, so the Newton iteration struggles.
    int max_convergence_failures = 50;
    double max_step = 0;           ///< largest step; 0 means unlimited (CVodeSetMaxStep)
    double initial_step = 0;       ///< first step; 0 lets CVODE estimate it (CVodeSetInitStep)
    bool analytic_jacobian = true; ///< use the given Jacobian (-R'(y)); false: difference quotients
    bool use_breaks = true;        ///< reference()/solve(): restart at the forcing's break times
    std::vector<double> levels;    ///< report every crossing of y = levels[i] (CVodeRootInit)
    bool estimate_error = false;   ///< also solve at tolerances / error_ratio to fill error_bound
    double error_ratio = 100;      ///< tolerance ratio of the checking solve (> 1)
};

/// One crossing of a level by the solution, located by CVODE's root finder.
struct crossing {
    double t = 0;           ///< time of the crossing
    std::size_t level = 0;  ///< index into options::levels
    double value = 0;       ///< the level, options::levels[level]
    int direction = 0;      ///< +1: y rises through the level, -1: y falls through it
};

/// CVODE's counters, summed over all pieces of the primary solve (not the checking solve).
struct statistics {
    long steps = 0;                 ///< internal steps (CVodeGetNumSteps)
    long rhs_evals = 0;             ///< right-hand side evaluations, incl. difference quotients
    long jacobian_evals = 0;        ///< Jacobian evaluations (CVodeGetNumJacEvals)
    long linear_setups = 0;         ///< linear solver setups (CVodeGetNumLinSolvSetups)
    long error_test_failures = 0;   ///< local error test failures (CVodeGetNumErrTestFails)
    long nonlinear_iterations = 0;  ///< Newton iterations (CVodeGetNumNonlinSolvIters)
    long nonlinear_failures = 0;    ///< Newton convergence failures
    long root_evals = 0;            ///< root function evaluations (CVodeGetNumGEvals)
    long pieces = 0;                ///< pieces between break times (CVodeReInit calls + 1)
};

/// What reference() and integrate() return.
struct result {
    std::vector<double> values;  ///< y at the requested times
    /// Estimated bound on |values[i] - y(times[i])| when options::estimate_error is set, else empty:
    ///   2 |y_a - y_b|_i + max_j |y_a - y_b|_j / 10 + rtol |y_a| + atol + 4 ulp(y_a),
    /// y_a from the solve at (rtol, atol), y_b from one at (rtol, atol) / error_ratio. The
    /// difference estimates the error of y_a (CVODE's global error shrinks roughly in proportion
    /// to the tolerance, by 30-100x for a 100x tighter one); the factor 2 covers the part of the
    /// error y_b shares. Where the error of y_a changes sign the two solves agree by chance
    /// while y_b still carries its own error: the tenth of the largest difference covers that,
    /// and the local tolerance covers a problem with no error to speak of. An estimate, not a
    /// proof; docs/containment.md says how it is checked against exact solutions.
    std::vector<double> error_bound;
    std::vector<crossing> crossings;  ///< crossings of options::levels, in time order
    statistics stats;                 ///< counters of the primary solve
};

namespace detail {
/// What the backend needs of a resistance: value and derivative (curvature_on, which the
/// bracket needs, is not required here, so any drag law can get a reference solution).
template <class R>
concept ScalarResistance = requires(const R& r, double y) {
    { r.value(y) } -> std::convertible_to<double>;
    { r.derivative(y) } -> std::convertible_to<double>;
};
} // namespace detail

/// Tag: no analytic Jacobian (CVODE uses difference quotients).
struct no_jacobian_t {
    explicit no_jacobian_t() = default;
};
/// Pass as the Jacobian argument of integrate() when there is none.
inline constexpr no_jacobian_t no_jacobian{};

/// A CVODE instance for scalar problems whose memory is kept between solves: the first solve
/// calls CVodeInit, later ones CVodeReInit (a change of lmm recreates the memory). Not
/// thread-safe; use one solver per thread. Movable, not copyable.
class solver {
public:
    /// Creates the SUNContext, the 1-vector, the 1x1 dense matrix and the dense linear solver.
    solver() : s_(std::make_unique<state>()) {
        s_->ctx = detail::make_context(s_->sink);
        s_->y.reset(N_VNew_Serial(1, s_->ctx.get()));
        if (!s_->y) throw solver_error("N_VNew_Serial failed (out of memory?)");
        s_->a.reset(SUNDenseMatrix(1, 1, s_->ctx.get()));
        if (!s_->a) throw solver_error("SUNDenseMatrix failed (out of memory?)");
        s_->ls.reset(SUNLinSol_Dense(s_->y.get(), s_->a.get(), s_->ctx.get()));
        if (!s_->ls) throw solver_error("SUNLinSol_Dense failed (out of memory?)");
    }

    /// Solves y' = rhs(t, y), y(t0) = y0, and returns y at `times` (>= t0, non-decreasing).
    /// `jac(t, y)` is d rhs / dy, or `no_jacobian`. `breaks` are times where rhs jumps: CVODE
    /// stops exactly there and restarts. rhs and jac are called only at times strictly inside a
    /// piece (CVODE's t at a piece's end, or its start, is moved one ulp inside), so the value an
    /// rhs takes at a break never enters the piece on either side of it.
    template <class Rhs, class Jac = no_jacobian_t>
        requires std::invocable<const Rhs&, double, double>
    result integrate(const Rhs& rhs, const Jac& jac, double t0, double y0,
                     std::span<const double> times, const options& o = {},
                     std::span<const double> breaks = {}) {
        detail::callbacks cb;
        cb.rhs_object = &rhs;
        cb.rhs = &call_rhs<Rhs>;
        if constexpr (!std::is_same_v<Jac, no_jacobian_t>) {
            static_assert(std::invocable<const Jac&, double, double>,
                          "the Jacobian must be callable as jac(t, y), or be sectan::cvode::no_jacobian");
            if (o.analytic_jacobian) {
                cb.jac_object = &jac;
                cb.jac = &call_rhs<Jac>;
            }
        }
        return run(cb, t0, y0, times, o, breaks);
    }

    /// Solves y' = forcing(t) - resistance.value(y), y(t0) = y0 (the problem of sectan::solve),
    /// with Jacobian -resistance.derivative(y) and restarts at sectan::break_times(forcing, ...).
    /// A non-finite forcing value is thrown as sectan::forcing_error naming t.
    template <class R, class F>
        requires detail::ScalarResistance<R> && std::invocable<const F&, double>
    result reference(const R& resistance, const F& forcing, double t0, double y0,
                     std::span<const double> times, const options& o = {}) {
        sectan::validate_model(resistance);
        sectan::validate_model(forcing);
        const double y_min = sectan::detail::domain_min_of<R, double>(resistance);
        if (y0 < y_min)
            throw domain_error(sectan::detail::message("y0 = ", y0, " is outside the resistance's domain (y >= ",
                                                       y_min, ")"));
        auto rhs = [&](double t, double y) {
            const double f = static_cast<double>(forcing(t));
            if (!std::isfinite(f))
                throw forcing_error(sectan::detail::message("forcing returned ", f, " at t = ", t));
            return f - static_cast<double>(resistance.value(y));
        };
        auto jac = [&](double, double y) { return -static_cast<double>(resistance.derivative(y)); };
        std::vector<double> breaks;
        if (o.use_breaks && !times.empty() && std::isfinite(t0) && std::isfinite(times.back()) &&
            times.back() > t0) {
            for (const auto b : sectan::break_times(forcing, t0, times.back()))
                breaks.push_back(static_cast<double>(b));
        }
        return integrate(rhs, jac, t0, y0, times, o, breaks);
    }

private:
    struct state {
        detail::message_sink sink;  // first: the context's handler points here (SUNDIALS 7)
        detail::context_ptr ctx;
        detail::vector_ptr y;
        detail::matrix_ptr a;
        detail::linear_solver_ptr ls;
        detail::memory_ptr mem;  // last: freed before the objects it uses
        lmm method = lmm::bdf;
        int roots = 0;  // number of root functions currently registered

        ~state() { mem.reset(); }
    };

    template <class Fn>
    static double call_rhs(const void* object, double t, double y) {
        return static_cast<double>((*static_cast<const Fn*>(object))(t, y));
    }

    static void check_options(const options& o) {
        using sectan::detail::message;
        if (!(std::isfinite(o.rtol) && o.rtol >= 0))
            throw invalid_argument(message("options.rtol = ", o.rtol, " must be finite and >= 0"));
        if (!(std::isfinite(o.atol) && o.atol >= 0))
            throw invalid_argument(message("options.atol = ", o.atol, " must be finite and >= 0"));
        if (o.rtol == 0 && o.atol == 0)
            throw invalid_argument("options.rtol and options.atol must not both be 0");
        if (o.max_error_test_failures <= 0)
            throw invalid_argument(message("options.max_error_test_failures = ", o.max_error_test_failures, " must be > 0"));
        if (o.max_convergence_failures <= 0)
            throw invalid_argument(message("options.max_convergence_failures = ", o.max_convergence_failures, " must be > 0"));
        if (o.max_steps <= 0)
            throw invalid_argument(message("options.max_steps = ", o.max_steps, " must be > 0"));
        if (!(std::isfinite(o.max_step) && o.max_step >= 0))
            throw invalid_argument(message("options.max_step = ", o.max_step, " must be finite and >= 0"));
        if (!(std::isfinite(o.initial_step) && o.initial_step >= 0))
            throw invalid_argument(
                message("options.initial_step = ", o.initial_step, " must be finite and >= 0"));
        if (o.estimate_error && !(std::isfinite(o.error_ratio) && o.error_ratio > 1))
            throw invalid_argument(message("options.error_ratio = ", o.error_ratio, " must be > 1"));
        for (std::size_t i = 0; i < o.levels.size(); ++i)
            if (!std::isfinite(o.levels[i]))
                throw invalid_argument(message("options.levels[", i, "] = ", o.levels[i], " must be finite"));
    }

    result run(detail::callbacks& cb, double t0, double y0, std::span<const double> times,
               const options& o, std::span<const double> breaks) {
        check_options(o);
        detail::check_problem(t0, y0, times);
        result out;
        if (times.empty()) return out;
        const std::vector<double> ends = detail::piece_ends(t0, times.back(), breaks);

        cb.levels = o.levels;
        integrate_once(cb, t0, y0, times, o, ends, o.rtol, o.atol, out, true);
        if (o.estimate_error) {
            result check;
            cb.levels = {};
            integrate_once(cb, t0, y0, times, o, ends, o.rtol / o.error_ratio, o.atol / o.error_ratio,
                           check, false);
            double largest = 0;
            for (std::size_t i = 0; i < times.size(); ++i)
                largest = std::max(largest, std::abs(out.values[i] - check.values[i]));
            out.error_bound.resize(times.size());
            constexpr double ulp = std::numeric_limits<double>::epsilon();
            for (std::size_t i = 0; i < times.size(); ++i) {
                const double ya = out.values[i];
                out.error_bound[i] = 2 * std::abs(ya - check.values[i]) + largest / 10 + o.rtol * std::abs(ya) +
                                     o.atol + 4 * ulp * std::abs(ya);
            }
        }
        return out;
    }

    void check_flag(const char* function, int flag) const {
        if (flag < 0)
            throw solver_error(sectan::detail::message("CVODE: ", function, " failed with ",
                                                       detail::flag_name(flag), " (", s_->sink.last, ")"));
    }

    // (Re)starts CVODE at (t, y): CVodeInit on fresh memory, else CVodeReInit.
    void restart(double t, double y, lmm method, bool fresh_memory) {
        NV_Ith_S(s_->y.get(), 0) = y;
        if (fresh_memory) {
            s_->mem.reset();
            s_->roots = 0;
            void* mem = CVodeCreate(method == lmm::bdf ? CV_BDF : CV_ADAMS, s_->ctx.get());
            if (mem == nullptr) throw solver_error("CVODE: CVodeCreate failed (out of memory?)");
            s_->mem.reset(mem);
            s_->method = method;
            detail::silence(mem, s_->sink);
            check_flag("CVodeInit", CVodeInit(mem, detail::rhs_thunk, t, s_->y.get()));
            const int ls_flag = CVodeSetLinearSolver(mem, s_->ls.get(), s_->a.get());
            if (ls_flag < 0)
                throw solver_error(sectan::detail::message("CVODE: CVodeSetLinearSolver failed with ",
                                                           detail::linear_flag_name(ls_flag)));
        } else {
            check_flag("CVodeReInit", CVodeReInit(s_->mem.get(), t, s_->y.get()));
        }
    }

    void configure(detail::callbacks& cb, const options& o, double rtol, double atol) {
        void* mem = s_->mem.get();
        check_flag("CVodeSetUserData", CVodeSetUserData(mem, &cb));
        check_flag("CVodeSStolerances", CVodeSStolerances(mem, rtol, atol));
        check_flag("CVodeSetMaxNumSteps", CVodeSetMaxNumSteps(mem, o.max_steps));
        check_flag("CVodeSetMaxStep", CVodeSetMaxStep(mem, o.max_step));
        check_flag("CVodeSetMaxErrTestFails", CVodeSetMaxErrTestFails(mem, o.max_error_test_failures));
        check_flag("CVodeSetMaxConvFails", CVodeSetMaxConvFails(mem, o.max_convergence_failures));
        check_flag("CVodeSetInitStep", CVodeSetInitStep(mem, o.initial_step));
        const int jac_flag = CVodeSetJacFn(mem, cb.jac != nullptr ? detail::jac_thunk : nullptr);
        if (jac_flag < 0)
            throw solver_error(sectan::detail::message("CVODE: CVodeSetJacFn failed with ",
                                                       detail::linear_flag_name(jac_flag)));
        const int roots = static_cast<int>(cb.levels.size());
        if (roots > 0 || s_->roots > 0) {
            check_flag("CVodeRootInit", CVodeRootInit(mem, roots, roots > 0 ? detail::root_thunk : nullptr));
            s_->roots = roots;
        }
    }

    void add_statistics(statistics& st) const {
        void* mem = s_->mem.get();
        long v = 0;
        if (CVodeGetNumSteps(mem, &v) == CV_SUCCESS) st.steps += v;
        if (CVodeGetNumRhsEvals(mem, &v) == CV_SUCCESS) st.rhs_evals += v;
        if (CVodeGetNumLinRhsEvals(mem, &v) == CV_SUCCESS) st.rhs_evals += v;
        if (CVodeGetNumJacEvals(mem, &v) == CV_SUCCESS) st.jacobian_evals += v;
        if (CVodeGetNumLinSolvSetups(mem, &v) == CV_SUCCESS) st.linear_setups += v;
        if (CVodeGetNumErrTestFails(mem, &v) == CV_SUCCESS) st.error_test_failures += v;
        if (CVodeGetNumNonlinSolvIters(mem, &v) == CV_SUCCESS) st.nonlinear_iterations += v;
        if (CVodeGetNumNonlinSolvConvFails(mem, &v) == CV_SUCCESS) st.nonlinear_failures += v;
        if (s_->roots > 0 && CVodeGetNumGEvals(mem, &v) == CV_SUCCESS) st.root_evals += v;
        ++st.pieces;
    }

    // Turns a failed CVode call into the most specific exception available.
    [[noreturn]] void fail(const detail::callbacks& cb, int flag, double target) const {
        using sectan::detail::message;
        if (cb.fatal) std::rethrow_exception(cb.fatal);
        const bool rhs_failed = flag == CV_RHSFUNC_FAIL || flag == CV_FIRST_RHSFUNC_ERR ||
                                flag == CV_REPTD_RHSFUNC_ERR || flag == CV_UNREC_RHSFUNC_ERR;
        if (rhs_failed && cb.recoverable) std::rethrow_exception(cb.recoverable);
        detail::real t_reached = 0;
        CVodeGetCurrentTime(s_->mem.get(), &t_reached);
        std::string text = message("CVODE: CVode failed with ", detail::flag_name(flag), " at t = ",
                                   t_reached, " on the way to t = ", target);
        if (!s_->sink.last.empty()) text += " (" + s_->sink.last + ")";
        if (rhs_failed && cb.saw_non_finite)
            text += message("; the right-hand side returned ", cb.bad_value, " at t = ", cb.bad_t,
                            ", y = ", cb.bad_y);
        throw solver_error(text);
    }

    void integrate_once(detail::callbacks& cb, double t0, double y0, std::span<const double> times,
                        const options& o, const std::vector<double>& ends, double rtol, double atol,
                        result& out, bool record_crossings) {
        cb.fatal = nullptr;
        cb.recoverable = nullptr;
        cb.saw_non_finite = false;
        s_->sink.last.clear();
        out.values.assign(times.size(), 0.0);

        double t = t0;
        double y = y0;
        std::size_t i = 0;
        std::vector<int> found(cb.levels.size());
        for (std::size_t k = 0; k < ends.size(); ++k) {
            const double end = ends[k];
            const detail::piece_times inside = detail::inside_piece(t, end);
            cb.t_lo = inside.lo;
            cb.t_hi = inside.hi;
            if (k > 0) add_statistics(out.stats);
            restart(t, y, o.method, k == 0 && (!s_->mem || s_->method != o.method));
            configure(cb, o, rtol, atol);
            check_flag("CVodeSetStopTime", CVodeSetStopTime(s_->mem.get(), end));
            for (;;) {
                const bool output = i < times.size() && times[i] <= end;
                const double target = output ? times[i] : end;
                if (!detail::indistinguishable(t, target)) {
                    detail::real t_returned = t;
                    const int flag = CVode(s_->mem.get(), target, s_->y.get(), &t_returned, CV_NORMAL);
                    if (flag < 0) fail(cb, flag, target);
                    t = t_returned;
                    y = NV_Ith_S(s_->y.get(), 0);
                    if (flag == CV_ROOT_RETURN) {
                        if (record_crossings) {
                            CVodeGetRootInfo(s_->mem.get(), found.data());
                            for (std::size_t j = 0; j < found.size(); ++j)
                                if (found[j] != 0)
                                    out.crossings.push_back({t, j, cb.levels[j], found[j] > 0 ? 1 : -1});
                        }
                        continue;  // the target is still ahead
                    }
                }
                if (!output) break;
                out.values[i++] = y;
            }
            t = end;
        }
        add_statistics(out.stats);
    }

    std::unique_ptr<state> s_;
};

/// integrate() on a fresh solver: y' = rhs(t, y), y(t0) = y0, values at `times`.
template <class Rhs, class Jac = no_jacobian_t>
    requires std::invocable<const Rhs&, double, double>
[[nodiscard]] result integrate(const Rhs& rhs, const Jac& jac, double t0, double y0,
                               std::span<const double> times, const options& o = {},
                               std::span<const double> breaks = {}) {
    solver s;
    return s.integrate(rhs, jac, t0, y0, times, o, breaks);
}

/// reference() on a fresh solver: y' = F(t) - R(y) with statistics, crossings, error estimate.
template <class R, class F>
    requires detail::ScalarResistance<R> && std::invocable<const F&, double>
[[nodiscard]] result reference(const R& resistance, const F& forcing, double t0, double y0,
                               std::span<const double> times, const options& o = {}) {
    solver s;
    return s.reference(resistance, forcing, t0, y0, times, o);
}

/// The pinned interface: y at `times` for y' + R(y) = F(t), y(t0) = y0.
template <class R, class F>
    requires detail::ScalarResistance<R> && std::invocable<const F&, double>
[[nodiscard]] std::vector<double> solve(const R& resistance, const F& forcing, double t0, double y0,
                                        std::span<const double> times, const options& o = {}) {
    return reference(resistance, forcing, t0, y0, times, o).values;
}

} // namespace sectan::cvode
