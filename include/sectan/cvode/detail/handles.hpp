// sectan CVODE backend: RAII owners for the SUNDIALS objects, and the SUNDIALS 6/7 differences.
//
// Everything that changed in the SUNDIALS C API between 6.x (Debian 12 ships 6.4) and 7.x is
// confined to this file: the communicator argument of SUNContext_Create, the removal of
// `realtype`, and the error-handler mechanism (per-solver CVodeSetErrHandlerFn in 6, a handler
// stack on the SUNContext in 7).
#pragma once

#include <sectan/error.hpp>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_types.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

#ifndef SUNDIALS_VERSION_MAJOR
#error "sectan/cvode.hpp needs SUNDIALS 6 or newer (SUNDIALS_VERSION_MAJOR is not defined)"
#endif
#if SUNDIALS_VERSION_MAJOR < 6
#error "sectan/cvode.hpp needs SUNDIALS 6 or newer (it uses SUNContext)"
#endif

namespace sectan::cvode::detail {

// `sunrealtype` exists in 6.x (beside `realtype`) and is the only name in 7.x.
using real = sunrealtype;
static_assert(std::is_same_v<real, double>,
              "sectan's CVODE backend needs SUNDIALS built with double precision");

struct context_deleter {
    void operator()(SUNContext ctx) const noexcept { SUNContext_Free(&ctx); }
};
struct vector_deleter {
    void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct matrix_deleter {
    void operator()(SUNMatrix m) const noexcept { SUNMatDestroy(m); }
};
struct linear_solver_deleter {
    void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};
struct memory_deleter {
    void operator()(void* mem) const noexcept { CVodeFree(&mem); }
};

/// Owners of the SUNDIALS objects (each handle type is a pointer, so unique_ptr fits directly).
using context_ptr = std::unique_ptr<std::remove_pointer_t<SUNContext>, context_deleter>;
using vector_ptr = std::unique_ptr<std::remove_pointer_t<N_Vector>, vector_deleter>;
using matrix_ptr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, matrix_deleter>;
using linear_solver_ptr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, linear_solver_deleter>;
using memory_ptr = std::unique_ptr<void, memory_deleter>;

/// CVODE's name for a return flag ("CV_TOO_MUCH_WORK"); the C function returns malloc'd memory.
[[nodiscard]] inline std::string flag_name(int flag) {
    char* name = CVodeGetReturnFlagName(flag);
    if (name == nullptr) return "flag " + std::to_string(flag);
    std::string out(name);
    std::free(name);
    return out;
}

/// The same for the linear-solver interface's flags (CVodeSetLinearSolver, CVodeSetJacFn).
[[nodiscard]] inline std::string linear_flag_name(int flag) {
    char* name = CVodeGetLinReturnFlagName(flag);
    if (name == nullptr) return "flag " + std::to_string(flag);
    std::string out(name);
    std::free(name);
    return out;
}

/// Keeps the last message SUNDIALS wanted to print, instead of letting it reach stderr.
struct message_sink {
    std::string last;
};

#if SUNDIALS_VERSION_MAJOR >= 7
inline void record_message(int /*line*/, const char* func, const char* /*file*/, const char* msg,
                           SUNErrCode /*code*/, void* data, SUNContext /*ctx*/) {
    auto* sink = static_cast<message_sink*>(data);
    sink->last = std::string(func != nullptr ? func : "") + ": " + (msg != nullptr ? msg : "");
}
#else
inline void record_message(int code, const char* /*module*/, const char* function, char* msg,
                           void* data) {
    if (code == CV_WARNING) return;  // warnings are neither printed nor reported
    auto* sink = static_cast<message_sink*>(data);
    sink->last = std::string(function != nullptr ? function : "") + ": " + (msg != nullptr ? msg : "");
}
#endif

[[nodiscard]] inline context_ptr make_context(message_sink& sink) {
    SUNContext ctx = nullptr;
#if SUNDIALS_VERSION_MAJOR >= 7
    const int flag = SUNContext_Create(SUN_COMM_NULL, &ctx);
#else
    const int flag = SUNContext_Create(nullptr, &ctx);
#endif
    if (flag != 0 || ctx == nullptr)
        throw solver_error(sectan::detail::message("SUNContext_Create failed with flag ", flag));
    context_ptr owner(ctx);
#if SUNDIALS_VERSION_MAJOR >= 7
    // The default handler logs errors to stderr; replace it so messages end up in our
    // exceptions. Warnings bypass the handlers (CVODE queues them on the context's logger, which
    // prints them to stdout; SUNLogger_SetWarningFilename(logger, "") does not turn that off in
    // 7.1), so silence() switches them off at their source.
    if (SUNContext_ClearErrHandlers(ctx) != 0 || SUNContext_PushErrHandler(ctx, record_message, &sink) != 0)
        throw solver_error("SUNContext_PushErrHandler failed (out of memory?)");
#else
    (void)sink;  // SUNDIALS 6 attaches the handler to each CVODE memory (see silence()).
#endif
    return owner;
}

/// Routes CVODE's error messages for `mem` into `sink` (SUNDIALS 6: per memory; 7: the handler
/// on the context, see make_context) and turns off its two warnings, "t + h = t on the next
/// step" (CVodeSetMaxHnilWarns < 0) and "some root functions are inactive at t0"
/// (CVodeSetNoInactiveRootWarn). Both settings survive CVodeReInit.
inline void silence(void* mem, message_sink& sink) {
#if SUNDIALS_VERSION_MAJOR >= 7
    (void)sink;
#else
    CVodeSetErrHandlerFn(mem, record_message, &sink);
#endif
    CVodeSetMaxHnilWarns(mem, -1);
    CVodeSetNoInactiveRootWarn(mem);
}

} // namespace sectan::cvode::detail
