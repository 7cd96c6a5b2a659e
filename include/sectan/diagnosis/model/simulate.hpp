// sectan::diagnosis: the fitted simulation of a (possibly augmented) model on one run.
//
// A fixed grid: the data's own sample times, each interval split further at the switch times
// of a delayed thrust (so the result is smooth in the delay) and cut into `substeps` classical
// RK4 steps. Thrust is held between samples; the engine-lag state is advanced exactly (it is
// linear and independent of u), which keeps the scheme stable for any lag. Templated on the
// scalar so ceres::Jet differentiates it. Accuracy against CVODE is checked in the tests.
#pragma once

#include <sectan/diagnosis/model/effects.hpp>
#include <sectan/resistance.hpp> // sectan::detail::scalar_part

#include <algorithm>
#include <cmath>
#include <vector>

namespace sectan::diagnosis {

namespace detail {

/// d*|u|^l*sign(u): resistance always opposes motion and stays finite near u = 0.
template <class T>
T signed_power(const T& u, const T& l) {
    using std::exp;
    using std::log;
    const double v = sectan::detail::scalar_part(u);
    if (v > 0) return exp(l * log(u));
    if (v < 0) return -exp(l * log(-u));
    return T(0);
}

/// The same with a fixed exponent (no derivative through l): squares need no exp/log.
template <class T>
T signed_power_fixed(const T& u, double l) {
    using std::exp;
    using std::log;
    if (l == 2.0) return u * (sectan::detail::scalar_part(u) < 0 ? -u : u);
    if (l == 1.0) return u;
    const double v = sectan::detail::scalar_part(u);
    if (v > 0) return exp(l * log(u));
    if (v < 0) return -exp(l * log(-u));
    return T(0);
}
} // namespace detail

/// One effect with its parameter slice.
template <class T>
struct active_effect {
    const effect* e;
    const T* p;
};

/// Substeps per sample interval: RK4 step at most a quarter of the shortest time constant
/// mass/(d*l*u^(l-1)) seen at the run's top speed (the augmented models stay near it).
[[nodiscard]] inline int choose_substeps(const nominal_model& m, const run_data& run) {
    double umax = 0, hmax = 0;
    for (std::size_t i = 0; i < run.size(); ++i) umax = std::max(umax, std::abs(run.speed[i]));
    for (std::size_t i = 1; i < run.size(); ++i) hmax = std::max(hmax, run.t[i] - run.t[i - 1]);
    umax = std::max(umax, 1e-3) * 1.5;
    const double slope = m.d * m.l * std::pow(umax, m.l - 1) / m.mass; // 1/time constant
    const double tau = 1.0 / std::max(slope, 1e-12);
    return std::clamp(int(std::ceil(hmax / (0.25 * tau))), 1, 64);
}

/// Simulates the model on run's sample times from speed u0 at t[0]; writes the predicted
/// measured speed (u plus output offsets) to out[0..n).
template <class T>
void simulate_run(const nominal_model& m, const std::vector<active_effect<T>>& active, const run_data& run,
                  const T& u0, int substeps, T* out) {
    using std::exp;
    coefficients<T> c(m);
    std::vector<active_effect<T>> forces, outputs;
    for (const auto& a : active) {
        a.e->adjust(a.p, c);
        if (a.e->has_force()) forces.push_back(a);
        if (a.e->has_output()) outputs.push_back(a);
    }
    const std::size_t n = run.size();
    const T inv_mass = T(1.0) / c.mass;
    const double l_fixed = sectan::detail::scalar_part(c.l);
    auto accel = [&](const T& u, const T& thrust, std::size_t i) {
        T f = c.thrust_gain * thrust - c.d * (c.l_varies ? detail::signed_power(u, c.l) : detail::signed_power_fixed(u, l_fixed));
        for (const auto& a : forces) f += a.e->force(a.p, u, run, i);
        return f * inv_mass;
    };
    const bool lag = c.has_lag && sectan::detail::scalar_part(c.lag) > 1e-9;
    T u = u0;
    T z = T(run.thrust[0]); // effective thrust (engine lag state)
    // Delayed thrust: index of the sample whose (shifted) value is active at the current time.
    std::size_t jd = 0;
    const double delay_v = c.has_delay ? sectan::detail::scalar_part(c.delay) : 0.0;
    auto emit = [&](std::size_t i) {
        T y = u;
        for (const auto& a : outputs) y += a.e->output(a.p, run, i);
        out[i] = y;
    };
    emit(0);
    for (std::size_t i = 0; i + 1 < n; ++i) {
        // Pieces of [t_i, t_{i+1}] on which the raw (possibly delayed) thrust is constant.
        T a = T(run.t[i]);
        const T b = T(run.t[i + 1]);
        while (true) {
            double value;
            T piece_end = b;
            if (c.has_delay) {
                while (jd + 1 < n && run.t[jd + 1] + delay_v <= sectan::detail::scalar_part(a) + 1e-12) ++jd;
                value = run.thrust[jd];
                if (jd + 1 < n && run.t[jd + 1] + delay_v < run.t[i + 1] - 1e-12) piece_end = run.t[jd + 1] + c.delay;
            } else {
                value = run.thrust[i];
            }
            const T h = (piece_end - a) / double(substeps);
            const T tc(value);
            for (int s = 0; s < substeps; ++s) {
                if (lag) {
                    // z(t) = tc + (z0 - tc)*exp(-(t - t0)/lag), exact on the piece.
                    const T e_half = exp(-0.5 * h / c.lag);
                    const T z_mid = tc + (z - tc) * e_half;
                    const T z_end = tc + (z - tc) * e_half * e_half;
                    const T k1 = accel(u, z, i);
                    const T k2 = accel(u + 0.5 * h * k1, z_mid, i);
                    const T k3 = accel(u + 0.5 * h * k2, z_mid, i);
                    const T k4 = accel(u + h * k3, z_end, i);
                    u += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                    z = z_end;
                } else {
                    const T k1 = accel(u, tc, i);
                    const T k2 = accel(u + 0.5 * h * k1, tc, i);
                    const T k3 = accel(u + 0.5 * h * k2, tc, i);
                    const T k4 = accel(u + h * k3, tc, i);
                    u += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                    z = tc;
                }
            }
            if (!c.has_delay || sectan::detail::scalar_part(piece_end) >= run.t[i + 1] - 1e-12) break;
            a = piece_end;
            ++jd;
        }
        emit(i + 1);
    }
}

/// Convenience: double simulation of a parameter vector laid out effect after effect.
[[nodiscard]] inline std::vector<double> simulate_run(const nominal_model& m, const std::vector<effect_ptr>& effs,
                                                      const std::vector<double>& theta, const run_data& run,
                                                      double u0, int substeps = 0) {
    std::vector<active_effect<double>> active;
    std::size_t off = 0;
    for (const auto& e : effs) {
        active.push_back({e.get(), theta.data() + off});
        off += e->size();
    }
    std::vector<double> out(run.size());
    simulate_run<double>(m, active, run, u0, substeps > 0 ? substeps : choose_substeps(m, run), out.data());
    return out;
}

} // namespace sectan::diagnosis
