// sectan::diagnosis: centred-window means and the local linear slope of the measured speed.
//
// The implied force m*du/dt needs a derivative of noisy data; a least-squares line over a
// centred window of 2*half+1 samples gives it (and the window means of speed and thrust to go
// with it). Used by the HTML resistance figure and the KVLCC2 example's phase statistics.
#pragma once

#include <sectan/diagnosis/data/csv.hpp>

#include <cstddef>
#include <optional>

namespace sectan::diagnosis {

struct speed_window {
    double speed = 0;  ///< mean measured speed over the window
    double slope = 0;  ///< least-squares du/dt over the window
    double thrust = 0; ///< mean thrust over the window (sample mean: also fits a noisy measured thrust)
};

/// The window of 2*half+1 samples centred on sample i of `run`; nothing when it does not fit in
/// the run or its times do not spread.
[[nodiscard]] inline std::optional<speed_window> centred_window(const run_data& run, std::size_t i, std::size_t half) {
    if (i < half || i + half >= run.size()) return std::nullopt;
    double st = 0, su = 0, sT = 0;
    for (std::size_t j = i - half; j <= i + half; ++j) {
        st += run.t[j];
        su += run.speed[j];
        sT += run.thrust[j];
    }
    const double n = double(2 * half + 1), tm = st / n, um = su / n;
    double sxy = 0, sxx = 0;
    for (std::size_t j = i - half; j <= i + half; ++j) {
        sxy += (run.t[j] - tm) * (run.speed[j] - um);
        sxx += (run.t[j] - tm) * (run.t[j] - tm);
    }
    if (!(sxx > 0)) return std::nullopt;
    return speed_window{um, sxy / sxx, sT / n};
}

} // namespace sectan::diagnosis
