// sectan::diagnosis: a candidate refitted on each run alone.
//
// The pooled fit's standard errors are formal (they assume the residual is noise); when the
// residual is model error, the spread of the per-run refits is the honest uncertainty, and a
// coefficient that changes sign between runs is not a finding. The reports show them beside the
// pooled fit.
#pragma once

#include <sectan/diagnosis/fit/evaluate.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct run_refit {
    std::string run;
    bool usable = false;
    std::vector<double> params; ///< in candidate_spec::keys() order
    double rms = NAN;           ///< fit RMS on that run (m/s)
};

/// `c` refitted on every run of `data` alone, from its pooled parameters, starts in `band`.
[[nodiscard]] inline std::vector<run_refit> refit_per_run(const nominal_model& m, const trial_data& data,
                                                          const candidate_result& c, const start_band* band = nullptr) {
    std::vector<run_refit> out;
    if (!c.usable || c.spec.size() == 0) return out;
    fit_settings s;
    s.band = band;
    for (std::size_t k = 0; k < data.runs.size() && k < c.u0.size(); ++k) {
        const auto f = fit_candidate(m, data, {k}, c.spec, c.params, {c.u0[k]}, s);
        run_refit r;
        r.run = data.runs[k].label;
        r.usable = f.usable;
        if (f.usable) {
            r.params = f.theta;
            r.rms = std::sqrt(f.rss / double(f.n));
        }
        out.push_back(std::move(r));
    }
    return out;
}

} // namespace sectan::diagnosis
