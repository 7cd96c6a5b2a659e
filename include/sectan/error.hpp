// sectan: the error hierarchy.
//
// Every error the library throws can be caught as `sectan::error` (a mixin with `what()`), and
// also as the standard exception it naturally is: bad parameters derive from
// std::invalid_argument, failures found while solving from std::runtime_error. Each class has
// exactly one std::exception base, so `catch (const std::exception&)` is never ambiguous.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace sectan {

/// Common base of every sectan exception.
class error {
public:
    virtual ~error() = default;
    [[nodiscard]] virtual const char* what() const noexcept = 0;
};

namespace detail {
template <class Std>
class error_of : public Std, public sectan::error {
public:
    explicit error_of(const std::string& message) : Std(message) {}
    [[nodiscard]] const char* what() const noexcept override { return Std::what(); }
};
} // namespace detail

/// A parameter has an invalid value (the message names the parameter and the value).
class invalid_argument : public detail::error_of<std::invalid_argument> {
    using error_of::error_of;
};

/// A user resistance whose curvature on an interval cannot be bracketed (mixed curvature without
/// split points, or a tangent point that cannot be found).
class curvature_error : public detail::error_of<std::invalid_argument> {
    using error_of::error_of;
};

/// The forcing returned a non-finite value (the message names `t`).
class forcing_error : public detail::error_of<std::runtime_error> {
    using error_of::error_of;
};

/// The solution leaves the resistance's domain (e.g. negative speed for a non-integer exponent).
class domain_error : public detail::error_of<std::runtime_error> {
    using error_of::error_of;
};

/// A bound grows without limit in finite time (e.g. a negative resistance coefficient).
class blow_up_error : public detail::error_of<std::runtime_error> {
    using error_of::error_of;
};

/// An external solver (e.g. CVODE) failed (the message names the solver flag and the time).
class solver_error : public detail::error_of<std::runtime_error> {
    using error_of::error_of;
};

/// Malformed input data (the message names file, line and column).
class input_error : public detail::error_of<std::runtime_error> {
    using error_of::error_of;
};

/// Builds an error message from streamable parts, numbers with 17 digits:
/// `message("l = ", l, " must not be 1")`. What sectan's own models use; user models that throw
/// sectan errors may use it too.
template <class... Parts>
[[nodiscard]] std::string message(const Parts&... parts) {
    std::ostringstream out;
    out.precision(17);
    (out << ... << parts);
    return out.str();
}
/// "a, b, c": a list of names for a message (`(known: ", join_names(ids), ")"`).
template <class Names>
[[nodiscard]] std::string join_names(const Names& names, const std::string& separator = ", ") {
    std::string out;
    for (const auto& n : names) {
        if (!out.empty()) out += separator;
        out += n;
    }
    return out;
}
namespace detail {
using sectan::message;
} // namespace detail

} // namespace sectan
