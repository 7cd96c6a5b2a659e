// Checks one campaign problem: the engine's bracket against the CVODE reference at every output.
#pragma once

#include "containment_problems.hpp"

#include <sectan/cvode.hpp>
#include <sectan/sectan.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace containment {

enum class status { ok, violation, engine_error, reference_error, reference_inexact };

inline const char* name(status s) {
    switch (s) {
    case status::ok: return "ok";
    case status::violation: return "VIOLATION";
    case status::engine_error: return "ENGINE ERROR";
    case status::reference_error: return "REFERENCE ERROR";
    case status::reference_inexact: return "REFERENCE INEXACT";
    }
    return "?";
}

struct verdict {
    status result = status::ok;
    std::string detail;
    std::size_t checks = 0;
    double max_width = 0;  // widest bracket seen (to show what the check was against)
    std::size_t quadratic_segments = 0;  // segments on Riccati quadratics (bracket_order::riccati)
    std::size_t evenly_checks = 0;  // evaluate_evenly's outputs checked (forcing constant or linear on pieces)
};

/// An exact solution and a bound on the rounding error of evaluating it.
struct exact_value {
    double y = 0, error = 0;
};

/// y' = -R(y) from y0 (coasting), in closed form: y^(1-l) falls linearly for a power law (and
/// reaches 0 in finite time when l < 1); c1 y + c2 y^2 is a Bernoulli equation.
inline exact_value coasting(const problem& p, double t) {
    constexpr double u = std::numeric_limits<double>::epsilon();
    const double s = t - p.t0, y0 = p.y0;
    if (p.r.kind == resistance_kind::power_sum) {
        const double c1 = p.r.terms[0].first, c2 = p.r.terms[1].first;
        const double decay = std::exp(-c1 * s);
        const double y = c1 * y0 * decay / (c1 - c2 * y0 * std::expm1(-c1 * s));
        return {y, 32 * u * std::abs(y)};
    }
    const double d = p.r.d, l = p.r.l, q = 1 - l;
    const auto at = [&](double base) { return std::copysign(std::pow(std::max(base, 0.0), 1 / q), y0); };
    const double base = std::pow(std::abs(y0), q) - d * q * s;
    const double delta = 16 * u * (std::pow(std::abs(y0), q) + std::abs(d * q * s));
    const double y = at(base);
    return {y, std::max(std::abs(at(base + delta) - y), std::abs(at(base - delta) - y)) + 16 * u * std::abs(y)};
}

/// The exact solution where the problem was built with one.
inline std::optional<exact_value> exact_solution(const problem& p, double t) {
    constexpr double u = std::numeric_limits<double>::epsilon();
    if (!p.exact_known) return std::nullopt;
    if (p.f.kind == forcing_kind::manufactured) {
        const auto& m = p.f.m;
        return exact_value{m.y(t), 16 * u * (std::abs(m.base) + std::abs(m.amp) + std::abs(m.drift))};
    }
    if (p.f.kind == forcing_kind::constant && p.f.c == 0) return coasting(p, t);
    if (p.f.kind == forcing_kind::constant) return exact_value{p.y0, 0.0};  // equilibrium
    return std::nullopt;
}

/// CVODE settings of the reference: tight, with the error estimate that serves as eps.
inline sectan::cvode::options reference_options() {
    sectan::cvode::options o;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    o.estimate_error = true;
    // The checking solve runs at tolerances / 100; where a concave signed_power_law is driven
    // slowly through 0 (infinite R'(0)) it needs more than CVODE's step budget per output.
    o.max_steps = 1'000'000;
    return o;
}

/// The reference at `times` (values, error bounds): the exact solution where the problem was
/// built with one, else CVODE (which may throw).
template <class R, class F>
std::pair<std::vector<double>, std::vector<double>> reference_at(const problem& p, const R& r, const F& f, sectan::cvode::solver& cv,
                                                                 const std::vector<double>& times) {
    std::vector<double> y(times.size()), eps(times.size());
    if (!p.closed_form_reference) {
        auto ref = cv.reference(r, f, p.t0, p.y0, times, reference_options());
        return {std::move(ref.values), std::move(ref.error_bound)};
    }
    for (std::size_t i = 0; i < times.size(); ++i) {
        const auto ex = exact_solution(p, times[i]);
        y[i] = ex->y;
        eps[i] = ex->error;
    }
    return {y, eps};
}

/// The outputs evaluate_evenly is checked at: 201 evenly spaced times on [t0, t_end], computed
/// as it computes them (the last one, if rounding puts it past t_end, is taken as t_end there too).
inline constexpr Eigen::Index evenly_outputs = 201;
inline double evenly_spacing(const problem& p) { return (p.t_end - p.t0) / double(evenly_outputs - 1); }
inline std::vector<double> evenly_grid(const problem& p) {
    const double dt = evenly_spacing(p);
    std::vector<double> ts(evenly_outputs);
    for (Eigen::Index k = 0; k < evenly_outputs; ++k)
        ts[static_cast<std::size_t>(k)] = std::min(k == 0 ? p.t0 : sectan::numeric::multiply_add(double(k), dt, p.t0), p.t_end);
    return ts;
}

template <class R, class F>
verdict check_with(const problem& p, const R& r, const F& f, sectan::cvode::solver& cv,
                   sectan::bracket_order order = sectan::bracket_order::linear) {
    verdict v;
    // evaluate_evenly runs its output recurrences under forcing constant or linear on pieces:
    // there it is checked too, on its own grid.
    constexpr bool evenly = sectan::PiecewiseConstantForcing<F, double> || std::is_same_v<F, sectan::forcing::piecewise_linear<double>>;
    std::vector<double> reference, eps, grid = evenly ? evenly_grid(p) : std::vector<double>{}, grid_ref, grid_eps;
    try {
        std::tie(reference, eps) = reference_at(p, r, f, cv, p.times);
        if (evenly) std::tie(grid_ref, grid_eps) = reference_at(p, r, f, cv, grid);
    } catch (const std::exception& e) {
        v.result = status::reference_error;
        v.detail = std::string("  sectan::cvode::reference threw: ") + e.what() + "\n";
        return v;
    }
    sectan::options o;
    o.order = order;
    if (p.edges.empty())
        o.width_tol = p.width_tol;
    else
        o.edges = p.edges;
    std::ostringstream out;
    out.precision(17);
    try {
        const auto sol = sectan::solve(r, f, p.t0, p.y0, p.t_end, o);
        for (auto b : {sectan::bound::lower, sectan::bound::upper})
            for (const auto& s : sol.segments(b)) v.quadratic_segments += s.quad != 0.0;
        for (std::size_t i = 0; i < p.times.size(); ++i) {
            const double t = p.times[i];
            const double lo = sol.lower(t), hi = sol.upper(t), y = reference[i];
            ++v.checks;
            v.max_width = std::max(v.max_width, hi - lo);
            if (!(lo - eps[i] <= y && y <= hi + eps[i])) {
                v.result = status::violation;
                out << "  at times[" << i << "] = " << t << ": lower = " << lo << ", reference = " << y
                    << ", upper = " << hi << ", eps = " << eps[i] << ", outside by " << (y < lo ? lo - y : y - hi)
                    << '\n';
            }
            if (const auto ex = exact_solution(p, t)) {
                // The reference's error estimate is checked against the exact solution too.
                if (std::abs(ex->y - y) > eps[i] + ex->error) {
                    if (v.result == status::ok) v.result = status::reference_inexact;
                    out << "  at times[" << i << "] = " << t << ": reference = " << y << " but exact = " << ex->y
                        << " (eps = " << eps[i] << ")\n";
                }
                if (!(lo - ex->error <= ex->y && ex->y <= hi + ex->error)) {
                    v.result = status::violation;
                    out << "  at times[" << i << "] = " << t << ": exact = " << ex->y << " outside [" << lo << ", "
                        << hi << "]\n";
                }
            }
        }
        if (evenly) {
            Eigen::ArrayXd lo, hi;
            sol.evaluate_evenly(p.t0, evenly_spacing(p), evenly_outputs, lo, hi);
            for (Eigen::Index k = 0; k < evenly_outputs; ++k) {
                const auto i = static_cast<std::size_t>(k);
                ++v.evenly_checks;
                if (!(lo(k) - grid_eps[i] <= grid_ref[i] && grid_ref[i] <= hi(k) + grid_eps[i])) {
                    v.result = status::violation;
                    out << "  evaluate_evenly at t = " << grid[i] << " (output " << k << "): lower = " << lo(k)
                        << ", reference = " << grid_ref[i] << ", upper = " << hi(k) << ", eps = " << grid_eps[i] << '\n';
                }
            }
        }
    } catch (const std::exception& e) {
        v.result = status::engine_error;
        out << "  sectan::solve threw: " << e.what() << '\n';
    }
    v.detail = out.str();
    return v;
}

/// An unsigned setting from the environment (SECTAN_CONTAINMENT_*), or `fallback`.
inline std::uint64_t env_or(const char* name, std::uint64_t fallback) {
    const char* v = std::getenv(name);
    if (v == nullptr || *v == '\0') return fallback;
    return std::strtoull(v, nullptr, 10);
}

/// A campaign's settings from the environment (docs/containment.md, "Commands").
struct settings {
    std::uint64_t seed, first, count, max_reports, progress;
};
inline settings settings_from_env() {
    return {env_or("SECTAN_CONTAINMENT_SEED", 20261214), env_or("SECTAN_CONTAINMENT_FIRST", 0),
            env_or("SECTAN_CONTAINMENT_COUNT", 10000), env_or("SECTAN_CONTAINMENT_REPORTS", 10),
            env_or("SECTAN_CONTAINMENT_PROGRESS", 0)};
}

/// Prints a campaign's outcomes and its failures grouped by message.
inline void print_tally(const std::map<status, std::uint64_t>& outcomes, const std::map<std::string, std::uint64_t>& kinds) {
    for (const auto& [s, n] : outcomes) std::cout << "  " << name(s) << ": " << n << '\n';
    for (const auto& [k, n] : kinds) std::cout << "  " << n << " x " << k << '\n';
}

/// The first line of a failure's detail with the numbers taken out, to group failures by cause.
inline std::string gist(const std::string& detail) {
    std::string line = detail.substr(0, detail.find('\n')), out;
    bool in_number = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        const bool starts_negative = c == '-' && i + 1 < line.size() && line[i + 1] >= '0' && line[i + 1] <= '9';
        const bool digit = (c >= '0' && c <= '9') || starts_negative ||
                           (in_number && (c == '.' || c == 'e' || c == '-' || c == '+'));
        if (digit) {
            if (!in_number) out += '#';
            in_number = true;
        } else {
            in_number = false;
            out += c;
        }
    }
    return out;
}

/// Builds the problem's objects and checks it.
inline verdict check(const problem& p, sectan::cvode::solver& cv, sectan::bracket_order order = sectan::bracket_order::linear) {
    return with_resistance(p.r, [&](const auto& r) {
        return with_forcing(p.f, p.r, [&](const auto& f) { return check_with(p, r, f, cv, order); });
    });
}

} // namespace containment
