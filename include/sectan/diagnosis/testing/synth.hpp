// sectan::diagnosis: the truth generator for blind tests.
//
// Writes trial data from a "true" ship that differs from the nominal model by effects the
// diagnosis is not told: catalogue effects (written here independently of model/effects.hpp, so a bug
// there cannot cancel out) and out-of-catalogue ones (a resistance hump around one speed, a
// periodic force, a resistance that differs from run to run). Engine-order schedules,
// reciprocal headings, a wind with gusts, white and AR(1) (Ornstein-Uhlenbeck) noise, irregular
// sampling. The truth is integrated with CVODE, piece by piece between the thrust switches.
#pragma once

#include <sectan/cvode.hpp>
#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/diagnosis/model/model.hpp>
#include <sectan/diagnosis/report/output.hpp>
#include <sectan/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace sectan::diagnosis {

/// One withheld effect: a catalogue id with its parameters (same names as the catalogue), or one
/// of the out-of-catalogue ids `hump` {amplitude N, speed m/s, width m/s},
/// `periodic_force` {amplitude N, period s}, `run_resistance` {spread: d*(1 +- spread), runs 1-2 +,
/// 3-4 -, 5-6 +, ...; optional aligned = 1: odd runs +, even runs -}.
struct truth_effect {
    std::string id;
    std::map<std::string, double> params;
};

struct synth_config {
    nominal_model ship{1.0e7, 15625.0, 2.0, 1.0};
    std::vector<truth_effect> effects;
    unsigned long long seed = 1;
    int runs = 4;
    std::size_t samples = 3600;      ///< per run
    double dt = 1.0;                 ///< mean sample interval (s)
    double dt_jitter = 0.4;          ///< interval = dt*(1 + jitter*U(-1, 1))
    double max_thrust = 1.6e6;       ///< N (full order)
    double order_min = 300, order_max = 700; ///< engine-order durations (s)
    double heading = 30;             ///< deg of the odd runs; even runs are reciprocal (+180)
    double wind_speed = 8, wind_from = 10; ///< true wind (m/s, deg)
    double gust_sigma = 1.5, gust_time = 60;
    double noise_white = 0.05;       ///< m/s
    double noise_ar1 = 0;            ///< m/s, marginal sigma of the OU part
    double ar1_time = 5;             ///< s, OU correlation time
};

/// The generated data and, for scoring, the noise-free truth and nominal speeds.
struct synth_result {
    trial_data data;
    std::vector<std::vector<double>> truth;   ///< noise-free measured speed of the true ship
    std::vector<std::vector<double>> nominal; ///< nominal model from the same initial speed
    std::vector<double> u0;                   ///< true initial speed of each run
};

namespace detail {

inline double param(const truth_effect& e, const char* name) {
    auto it = e.params.find(name);
    if (it == e.params.end())
        throw sectan::invalid_argument("truth effect '" + e.id + "' needs parameter '" + name + "'");
    return it->second;
}

/// The true ship on one run: every effect written out explicitly.
struct truth_ship {
    double mass, d, l, gain, delay = 0, lag = 0, c1 = 0, r0 = 0, kw = 0, bias = 0, current = 0;
    double hump_a = 0, hump_u = 0, hump_w = 1, per_a = 0, per_p = 1;

    truth_ship(const nominal_model& m, const std::vector<truth_effect>& effs, int run_index) {
        mass = m.mass;
        d = m.d;
        l = m.l;
        gain = m.thrust_factor;
        for (const auto& e : effs) {
            if (e.id == "current") current = param(e, "c");
            else if (e.id == "sensor_bias") bias = param(e, "b");
            else if (e.id == "added_mass") mass *= 1 + param(e, "k");
            else if (e.id == "resistance_scale") d *= 1 + param(e, "s");
            else if (e.id == "exponent_shift") l += param(e, "dl");
            else if (e.id == "linear_damping") c1 = param(e, "c1");
            else if (e.id == "constant_resistance") r0 = param(e, "r0");
            else if (e.id == "wind_drag") kw = param(e, "k");
            else if (e.id == "engine_lag") lag = param(e, "tau");
            else if (e.id == "thrust_scale") gain *= param(e, "eta");
            else if (e.id == "time_delay") delay = param(e, "tau");
            else if (e.id == "hump") {
                hump_a = param(e, "amplitude");
                hump_u = param(e, "speed");
                hump_w = param(e, "width");
            } else if (e.id == "periodic_force") {
                per_a = param(e, "amplitude");
                per_p = param(e, "period");
            } else if (e.id == "run_resistance") {
                // Runs 1-2 heavier, 3-4 lighter...: not aligned with the alternating headings,
                // unless `aligned` = 1 (odd/even runs: confounded with a current).
                const bool aligned = e.params.count("aligned") && e.params.at("aligned") != 0;
                const int group = aligned ? run_index % 2 : (run_index / 2) % 2;
                d *= 1 + (group == 0 ? 1 : -1) * param(e, "spread");
            } else
                throw sectan::invalid_argument("unknown truth effect '" + e.id + "'");
        }
    }
};

} // namespace detail

/// Generates the data of `config` (deterministic for a seed on one standard library).
[[nodiscard]] inline synth_result synthesize(const synth_config& config) {
    std::mt19937_64 rng(config.seed);
    std::uniform_real_distribution<double> unif(-1.0, 1.0);
    std::normal_distribution<double> normal(0.0, 1.0);
    const nominal_model& m = config.ship;
    const double levels[] = {0.3, 0.45, 0.6, 0.8, 1.0};
    synth_result out;
    out.data.source = "synth";
    out.data.has_heading = out.data.has_wind = true;
    for (int r = 0; r < config.runs; ++r) {
        run_data run;
        run.label = std::to_string(r + 1);
        const std::size_t n = config.samples;
        // Irregular sampling.
        run.t.resize(n);
        run.t[0] = 0;
        for (std::size_t i = 1; i < n; ++i) run.t[i] = run.t[i - 1] + config.dt * (1 + config.dt_jitter * unif(rng));
        // Engine orders: a level held for a random duration, then a different level.
        std::size_t level = std::size_t((unif(rng) + 1) * 2.5) % 5;
        double next_change = config.order_min + (config.order_max - config.order_min) * 0.5 * (unif(rng) + 1);
        run.thrust.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            if (run.t[i] >= next_change) {
                std::size_t nl = level;
                while (nl == level) nl = std::size_t((unif(rng) + 1) * 2.5) % 5;
                level = nl;
                next_change += config.order_min + (config.order_max - config.order_min) * 0.5 * (unif(rng) + 1);
            }
            run.thrust[i] = levels[level] * config.max_thrust;
        }
        // Reciprocal headings with a slow wander; wind head component with OU gusts.
        const double base = config.heading + (r % 2 ? 180.0 : 0.0) + 2.0 * unif(rng);
        run.heading.resize(n);
        run.wind.resize(n);
        double gust = config.gust_sigma * normal(rng);
        for (std::size_t i = 0; i < n; ++i) {
            run.heading[i] = base + 1.5 * std::sin(2 * std::numbers::pi * run.t[i] / 900.0 + r);
            if (i > 0) {
                const double a = std::exp(-(run.t[i] - run.t[i - 1]) / config.gust_time);
                gust = a * gust + config.gust_sigma * std::sqrt(1 - a * a) * normal(rng);
            }
            const double rel = (config.wind_from - run.heading[i]) * std::numbers::pi / 180;
            run.wind[i] = config.wind_speed * std::cos(rel) + gust;
        }
        const detail::truth_ship ship(m, config.effects, r);
        // Effective thrust: raw sampled thrust, delayed, then through the engine lag (closed form
        // between switches). Switch list: (time, raw value, effective value at the switch).
        struct sw {
            double t, v, e;
        };
        std::vector<sw> switches{{run.t[0] - 1e9, run.thrust[0], run.thrust[0]}};
        for (std::size_t i = 1; i < n; ++i)
            if (run.thrust[i] != run.thrust[i - 1]) {
                const double ts = run.t[i] + ship.delay;
                const sw& p = switches.back();
                const double e = ship.lag > 0 && p.t > -1e8 ? p.v + (p.e - p.v) * std::exp(-(ts - p.t) / ship.lag) : p.v;
                switches.push_back({ts, run.thrust[i], e});
            }
        auto thrust_eff = [&](double t) {
            std::size_t k = std::size_t(std::upper_bound(switches.begin(), switches.end(), t,
                                                         [](double x, const sw& s) { return x < s.t; }) -
                                        switches.begin()) - 1;
            const sw& s = switches[k];
            if (ship.lag <= 0 || s.t < -1e8) return s.v;
            return s.v + (s.e - s.v) * std::exp(-(t - s.t) / ship.lag);
        };
        auto wind_at = [&](double t) {
            std::size_t i = std::size_t(std::upper_bound(run.t.begin(), run.t.end(), t) - run.t.begin());
            return run.wind[i == 0 ? 0 : i - 1];
        };
        auto rhs_truth = [&](double t, double u) {
            const double sgn = u >= 0 ? 1.0 : -1.0;
            double f = ship.gain * thrust_eff(t) - ship.d * std::pow(std::abs(u), ship.l) * sgn - ship.c1 * u - ship.r0;
            if (ship.kw != 0) {
                const double a = u + wind_at(t);
                f -= ship.kw * a * std::abs(a);
            }
            if (ship.hump_a != 0) {
                const double z = (u - ship.hump_u) / ship.hump_w;
                f -= ship.hump_a * std::exp(-z * z);
            }
            if (ship.per_a != 0) f += ship.per_a * std::sin(2 * std::numbers::pi * t / ship.per_p);
            return f / ship.mass;
        };
        std::vector<double> breaks;
        for (std::size_t k = 1; k < switches.size(); ++k)
            if (switches[k].t > run.t[0] && switches[k].t < run.t.back()) breaks.push_back(switches[k].t);
        if (ship.kw != 0)
            for (std::size_t i = 1; i + 1 < n; ++i) breaks.push_back(run.t[i]);
        std::sort(breaks.begin(), breaks.end());
        breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
        // Start near (not at) the nominal steady speed of the first order.
        const double u0 = std::pow(run.thrust[0] * m.thrust_factor / m.d, 1.0 / m.l) * (1 + 0.03 * unif(rng));
        cvode::options co;
        co.rtol = 1e-10;
        co.atol = 1e-10;
        const auto truth_u = cvode::integrate(rhs_truth, cvode::no_jacobian, run.t[0], u0, run.t, co, breaks).values;
        // Nominal model from the same start (the reference for "gap > 5 sigma somewhere").
        std::vector<double> nominal_breaks;
        for (std::size_t i = 1; i < n; ++i)
            if (run.thrust[i] != run.thrust[i - 1]) nominal_breaks.push_back(run.t[i]);
        auto rhs_nominal = [&](double t, double u) {
            std::size_t i = std::size_t(std::upper_bound(run.t.begin(), run.t.end(), t) - run.t.begin());
            const double th = run.thrust[i == 0 ? 0 : i - 1];
            return (m.thrust_factor * th - m.d * std::pow(std::abs(u), m.l) * (u >= 0 ? 1.0 : -1.0)) / m.mass;
        };
        const auto nominal_u =
            cvode::integrate(rhs_nominal, cvode::no_jacobian, run.t[0], u0, run.t, co, nominal_breaks).values;
        // Measurement: truth + sensor effects + white + OU noise.
        run.speed.resize(n);
        std::vector<double> clean(n);
        double ou = config.noise_ar1 * normal(rng);
        for (std::size_t i = 0; i < n; ++i) {
            if (i > 0) {
                const double a = std::exp(-(run.t[i] - run.t[i - 1]) / config.ar1_time);
                ou = a * ou + config.noise_ar1 * std::sqrt(1 - a * a) * normal(rng);
            }
            clean[i] = truth_u[i] + ship.bias + ship.current * std::cos(run.heading[i] * std::numbers::pi / 180);
            run.speed[i] = clean[i] + config.noise_white * normal(rng) + ou;
        }
        out.truth.push_back(std::move(clean));
        out.nominal.push_back(nominal_u);
        out.u0.push_back(u0);
        out.data.runs.push_back(std::move(run));
    }
    return out;
}

/// Writes trial data as CSV (columns run,t,thrust,speed[,heading][,wind][,channels...]), times in
/// the file's time base (t + t_offset).
inline void write_trial_csv(const trial_data& data, std::ostream& f) {
    f << "run,t,thrust,speed";
    if (data.has_heading) f << ",heading";
    if (data.has_wind) f << ",wind";
    for (const auto& c : data.channel_names) f << ',' << c;
    f << '\n';
    char buf[64];
    for (const auto& r : data.runs)
        for (std::size_t i = 0; i < r.size(); ++i) {
            f << r.label;
            std::snprintf(buf, sizeof buf, ",%.6f,%.3f,%.6f", r.t[i] + r.t_offset, r.thrust[i], r.speed[i]);
            f << buf;
            if (data.has_heading) {
                std::snprintf(buf, sizeof buf, ",%.4f", r.heading[i]);
                f << buf;
            }
            if (data.has_wind) {
                std::snprintf(buf, sizeof buf, ",%.4f", r.wind[i]);
                f << buf;
            }
            for (const auto& c : data.channel_names) {
                std::snprintf(buf, sizeof buf, ",%.9g", r.channels.at(c)[i]);
                f << buf;
            }
            f << '\n';
        }
}

/// The same to `path` through write_file (report/output.hpp: a temporary renamed into place).
inline void write_trial_csv(const trial_data& data, const std::string& path) {
    write_files({output_file(path, [&](std::ostream& f) { write_trial_csv(data, f); })});
}

} // namespace sectan::diagnosis
