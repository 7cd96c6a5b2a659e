// sectan::diagnosis: is the data on the model's scale at all?
//
// A speed logged in knots instead of m/s (x 1.944), or the model of another ship, is "explained"
// by some effect (resistance_scale) with a confident shrink. Two bounds of the nominal model say
// when that is the likelier reading, checked before any effect is fitted:
//   speed: the largest measured |speed| against the terminal speed at the largest thrust,
//          u_t = (thrust_factor*T_max/d)^(1/l); warned when above factor*u_t or below u_t/factor;
//   accel: the largest measured |du/dt| (slope of a line over 2*half+1 samples) against the
//          largest the model can reach, thrust_factor*T_max/mass (accelerating from rest, or
//          decelerating from u_t with the thrust off); warned when above factor times that.
// The factor is diagnose_options::scale_factor, quoted in the warning.
#pragma once

#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/diagnosis/model/model.hpp>
#include <sectan/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct scale_check {
    double factor = 1.5;
    double max_thrust = NAN, terminal_speed = NAN, max_speed = NAN, speed_ratio = NAN;
    double max_accel = NAN, accel_capacity = NAN, accel_ratio = NAN;
    std::string max_speed_run, max_accel_run;
    std::vector<std::string> warnings;
};

namespace detail {
inline std::string g3(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", x);
    return b;
}
} // namespace detail

[[nodiscard]] inline scale_check check_scale(const nominal_model& m, const trial_data& data, double factor = 1.5,
                                             std::size_t half = 15) {
    scale_check s;
    s.factor = factor;
    double tmax = 0, umax = 0, amax = 0;
    for (const auto& run : data.runs) {
        for (std::size_t i = 0; i < run.size(); ++i) {
            tmax = std::max(tmax, std::abs(run.thrust[i]));
            if (std::abs(run.speed[i]) > umax) umax = std::abs(run.speed[i]), s.max_speed_run = run.label;
        }
        for (std::size_t i = half; i + half < run.size(); ++i) {
            double st = 0, su = 0;
            for (std::size_t j = i - half; j <= i + half; ++j) st += run.t[j], su += run.speed[j];
            const double n = double(2 * half + 1), tm = st / n, um = su / n;
            double sxy = 0, sxx = 0;
            for (std::size_t j = i - half; j <= i + half; ++j) {
                sxy += (run.t[j] - tm) * (run.speed[j] - um);
                sxx += (run.t[j] - tm) * (run.t[j] - tm);
            }
            if (sxx > 0 && std::abs(sxy / sxx) > amax) amax = std::abs(sxy / sxx), s.max_accel_run = run.label;
        }
    }
    s.max_speed = umax;
    if (!(tmax > 0)) return s; // no thrust: nothing to compare with
    s.max_thrust = tmax;
    s.terminal_speed = std::pow(m.thrust_factor * tmax / m.d, 1.0 / m.l);
    s.speed_ratio = umax / s.terminal_speed;
    s.accel_capacity = m.thrust_factor * tmax / m.mass;
    if (!s.max_accel_run.empty()) {
        s.max_accel = amax;
        s.accel_ratio = amax / s.accel_capacity;
    }
    using detail::g3;
    const std::string why = sectan::message(" (warned beyond a factor ", g3(factor),
                                            "): the speed's unit (knots?) or the model may not fit this data");
    if (s.speed_ratio > factor || s.speed_ratio < 1 / factor)
        s.warnings.push_back(sectan::message("measured speed up to ", g3(umax), " m/s (run '", s.max_speed_run, "') is ",
                                             g3(s.speed_ratio), " times the nominal model's terminal speed ",
                                             g3(s.terminal_speed), " m/s at the largest thrust ", g3(tmax),
                                             " N, (thrust_factor*T/d)^(1/l)", why));
    if (s.accel_ratio > factor)
        s.warnings.push_back(sectan::message("measured |du/dt| up to ", g3(amax), " m/s^2 (run '", s.max_accel_run, "') is ",
                                             g3(s.accel_ratio), " times the largest the nominal model reaches, ",
                                             "thrust_factor*T_max/mass = ", g3(s.accel_capacity), " m/s^2 (warned beyond a factor ",
                                             g3(factor), "): a force the model lacks, or the speed's unit or the "
                                             "model's mass does not fit this data"));
    return s;
}

} // namespace sectan::diagnosis
