// sectan benchmarks: the problems every benchmark (and the bench smoke test) solves, with their
// reference solutions. Nothing here is timed; it only defines what "the same problem" means for
// sectan and for CVODE.
#pragma once

#include <sectan/forcing.hpp>
#include <sectan/resistance.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace sectan_bench {

/// Output times t0 + k (t_end - t0) / n for k = 1..n.
[[nodiscard]] inline std::vector<double> uniform_outputs(double t0, double t_end, std::size_t n) {
    std::vector<double> ts(n);
    for (std::size_t k = 0; k < n; ++k) ts[k] = t0 + (t_end - t0) * double(k + 1) / double(n);
    ts.back() = t_end;
    return ts;
}

/// The paper's Example 1: y' + y^2 = t^2 + 1, y(0) = 4 on [0, 4], 40 outputs.
struct example1 {
    static constexpr double t0 = 0.0;
    static constexpr double y0 = 4.0;
    static constexpr double t_end = 4.0;
    static constexpr std::size_t outputs = 40;

    [[nodiscard]] static sectan::power_law<double> resistance() { return {1.0, 2.0}; }
    /// t^2 + 1 as a closed form (certified bracket, no resampling).
    [[nodiscard]] static sectan::forcing::polynomial<double> forcing() { return {{1.0, 0.0, 1.0}}; }
    /// The same forcing as a plain callable (sectan resamples it with an error band).
    [[nodiscard]] static auto forcing_lambda() {
        return [](double t) { return t * t + 1.0; };
    }
    [[nodiscard]] static double exact(double t) {
        return t + 4.0 * std::exp(-t * t) / (1.0 + 2.0 * std::sqrt(std::numbers::pi) * std::erf(t));
    }
    [[nodiscard]] static std::vector<double> times() { return uniform_outputs(t0, t_end, outputs); }
};

/// A telegraph order: thrust (N) from `start` (s) on.
struct engine_order {
    double start;
    double thrust;
};

/// A tanker-size surge run: m u' + d u^2 = T(t), u(0) = 0, six engine orders over an hour,
/// outputs at 1 Hz. `cycles` repeats the hour (for the horizon scaling).
struct ship_run {
    static constexpr double mass = 6e7;   // kg, including added mass
    static constexpr double drag = 2.6e4; // N s^2 / m^2
    static constexpr double hour = 3600.0;
    int cycles = 1;

    /// Slow, half, full, half, stop (coasting), dead slow: terminal speeds 3.9, 5.9, 7.8, 5.9,
    /// 0 and 2.4 m/s. All thrusts are >= 0, so u stays >= 0 and d u^2 is the resistance.
    [[nodiscard]] static std::vector<engine_order> hour_orders() {
        return {{0.0, 4.0e5}, {600.0, 9.0e5}, {1200.0, 1.6e6}, {2100.0, 9.0e5}, {2700.0, 0.0}, {3200.0, 1.5e5}};
    }
    [[nodiscard]] std::vector<engine_order> orders() const {
        std::vector<engine_order> out;
        for (int c = 0; c < cycles; ++c)
            for (const auto& o : hour_orders()) out.push_back({o.start + hour * c, o.thrust});
        return out;
    }
    [[nodiscard]] double t_end() const { return hour * cycles; }
    [[nodiscard]] static double y0() { return 0.0; }
    /// Unit mass form: u' + (d/m) u^2 = T(t)/m.
    [[nodiscard]] static sectan::power_law<double> resistance() { return {drag / mass, 2.0}; }
    [[nodiscard]] sectan::forcing::piecewise_constant<double> forcing() const {
        sectan::forcing::piecewise_constant<double> f;
        for (const auto& o : orders()) {
            f.times.push_back(o.start);
            f.values.push_back(o.thrust / mass);
        }
        return f;
    }
    /// Outputs at `hz` per second over the whole horizon.
    [[nodiscard]] std::vector<double> times(double hz = 1.0) const {
        return uniform_outputs(0.0, t_end(), static_cast<std::size_t>(std::llround(t_end() * hz)));
    }

    /// u(t0 + s) for m u' = T - d u^2 from u(t0) = u0 with T >= 0 constant (the Riccati closed
    /// forms: tanh below the terminal speed, coth above it, 1/(1 + k s) when coasting).
    [[nodiscard]] static double exact_piece(double u0, double thrust, double s) {
        if (thrust == 0.0) return u0 / (1.0 + drag * u0 * s / mass);
        const double uinf = std::sqrt(thrust / drag);
        const double k = drag * uinf / mass;
        if (u0 == uinf) return uinf;
        if (u0 < uinf) return uinf * std::tanh(k * s + std::atanh(u0 / uinf));
        return uinf / std::tanh(k * s + std::atanh(uinf / u0));
    }
    /// The exact speed at sorted times (piece by piece through the orders).
    [[nodiscard]] std::vector<double> exact(const std::vector<double>& ts) const {
        const auto ord = orders();
        std::vector<double> out;
        out.reserve(ts.size());
        std::size_t k = 0;
        double t_k = 0.0, u_k = y0();
        for (const double t : ts) {
            while (k + 1 < ord.size() && ord[k + 1].start <= t) {
                u_k = exact_piece(u_k, ord[k].thrust, ord[k + 1].start - t_k);
                t_k = ord[k + 1].start;
                ++k;
            }
            out.push_back(exact_piece(u_k, ord[k].thrust, t - t_k));
        }
        return out;
    }
};

/// The tanker hour of ship_run with resistance d u^l (issue 15: l = 2.2; ship_run is l = 2):
/// u' + (d/m) u^l = T(t)/m, the same six orders and 1 Hz outputs. No closed form: the reference
/// is CVODE at rtol 1e-13, restarted at every order (bench/tanker.cpp).
struct tanker_run {
    double exponent = 2.2;
    [[nodiscard]] sectan::power_law<double> resistance() const { return {ship_run::drag / ship_run::mass, exponent}; }
    [[nodiscard]] static sectan::forcing::piecewise_constant<double> forcing() { return ship_run{}.forcing(); }
    [[nodiscard]] static double y0() { return 0.0; }
    [[nodiscard]] static double t_end() { return ship_run::hour; }
    [[nodiscard]] static std::vector<double> times() { return ship_run{}.times(); }
};

/// The tanker hour at l = 2.2 with each engine order reached by a linear thrust ramp over
/// `ramp` seconds (a forcing::piecewise_linear of 12 knots): the piecewise-linear output
/// recurrence's workload (bench/profile_solve.cpp, tanker22_ramps[_evenly]).
struct tanker_ramp_run {
    static constexpr double ramp = 60.0;
    [[nodiscard]] static sectan::power_law<double> resistance() { return tanker_run{}.resistance(); }
    [[nodiscard]] static sectan::forcing::piecewise_linear<double> forcing() {
        sectan::forcing::piecewise_linear<double> f;
        double before = 0.0;
        for (const auto& o : ship_run::hour_orders()) {
            f.times.push_back(o.start);
            f.values.push_back(before / ship_run::mass);
            f.times.push_back(o.start + ramp);
            f.values.push_back(o.thrust / ship_run::mass);
            before = o.thrust;
        }
        return f;
    }
    [[nodiscard]] static double y0() { return 0.0; }
    [[nodiscard]] static double t_end() { return ship_run::hour; }
};

/// Thrust measured at 1 Hz (3600 samples over the hour of ship_run), as a piecewise linear
/// forcing: the engine orders through a first-order engine response (30 s) with +-2 %
/// measurement noise from a fixed seed (std::mt19937 is specified bit for bit, so every platform
/// sees the same samples).
struct sampled_run {
    static constexpr std::size_t samples = 3600;
    static constexpr double t_end = 3600.0;
    static constexpr double engine_lag = 30.0;

    [[nodiscard]] static sectan::power_law<double> resistance() { return ship_run::resistance(); }
    [[nodiscard]] static double y0() { return 0.0; }
    [[nodiscard]] static sectan::forcing::piecewise_linear<double> forcing() {
        const auto orders = ship_run::hour_orders();
        std::mt19937 rng(20260511u);
        sectan::forcing::piecewise_linear<double> f;
        double thrust = 0.0;
        std::size_t k = 0;
        for (std::size_t i = 0; i < samples; ++i) {
            const double t = double(i);
            while (k + 1 < orders.size() && orders[k + 1].start <= t) ++k;
            thrust += (orders[k].thrust - thrust) * (1.0 - std::exp(-1.0 / engine_lag));
            const double noise = (double(rng()) / 4294967295.0 - 0.5) * 0.04; // uniform in +-2 %
            f.times.push_back(t);
            f.values.push_back(std::max(0.0, thrust * (1.0 + noise)) / ship_run::mass);
        }
        return f;
    }
    [[nodiscard]] static std::vector<double> times() { return uniform_outputs(0.0, t_end, samples); }
};

} // namespace sectan_bench
