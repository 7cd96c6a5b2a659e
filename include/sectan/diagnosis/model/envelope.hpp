// sectan::diagnosis: the nominal model's guaranteed envelope on one run (the "where" step).
//
// mass*u' + d*u^l = thrust_factor*thrust(t) is y' + (d/mass)*y^l = thrust_factor*thrust/mass,
// bracketed by sectan::solve with a width tolerance far below the noise.
#pragma once

#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/diagnosis/model/model.hpp>

#include <sectan/forcing.hpp>
#include <sectan/resistance.hpp>
#include <sectan/solve.hpp>

#include <Eigen/Core>

#include <vector>

namespace sectan::diagnosis {

struct envelope {
    std::vector<double> lower, upper;
    [[nodiscard]] double mid(std::size_t i) const { return 0.5 * (lower[i] + upper[i]); }
};

/// Lower/upper bracket of the nominal speed at the run's sample times, from u0 at t[0].
[[nodiscard]] inline envelope nominal_envelope(const nominal_model& m, const run_data& run, double u0,
                                               double width_tol) {
    envelope env;
    std::vector<double> scaled(run.size());
    for (std::size_t i = 0; i < run.size(); ++i) scaled[i] = m.thrust_factor * run.thrust[i] / m.mass;
    sectan::options o;
    o.width_tol = width_tol;
    const auto sol = sectan::solve(sectan::power_law<double>{m.d / m.mass, m.l},
                                   sectan::forcing::piecewise_constant<double>{run.t, scaled}, run.t.front(), u0,
                                   run.t.back(), o);
    const Eigen::Map<const Eigen::ArrayXd> ts(run.t.data(), Eigen::Index(run.t.size()));
    const Eigen::ArrayXd lo = sol.lower(ts), hi = sol.upper(ts);
    env.lower.assign(lo.data(), lo.data() + lo.size());
    env.upper.assign(hi.data(), hi.data() + hi.size());
    return env;
}

} // namespace sectan::diagnosis
