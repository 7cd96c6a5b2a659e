// The coarse copy of long runs (fit/decimate.hpp) and the coarse-to-fine fit: same results as
// fitting the full data directly.
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/fit/decimate.hpp>
#include <sectan/diagnosis/fit/evaluate.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <cmath>
#include <limits>

using namespace sectan::diagnosis;

namespace {

/// Integral of a column held from each sample to the next, over [t.front(), t.back()].
double held_integral(const std::vector<double>& t, const std::vector<double>& x) {
    double s = 0;
    for (std::size_t i = 0; i + 1 < t.size(); ++i) s += x[i] * (t[i + 1] - t[i]);
    return s;
}

synth_result long_run(const std::vector<truth_effect>& effects, std::size_t samples) {
    synth_config c;
    c.runs = 1;
    c.samples = samples;
    c.seed = 11;
    c.effects = effects;
    return synthesize(c);
}

} // namespace

TEST_CASE("short runs get no coarse copy") {
    synth_config c;
    c.samples = coarse_min_samples - 1;
    const auto s = synthesize(c);
    CHECK_FALSE(coarse_data(c.ship, s.data).has_value());
}

TEST_CASE("the coarse copy keeps the first sample, the thrust impulse and the engine-order switches") {
    const auto s = long_run({}, 30000);
    const auto& run = s.data.runs[0];
    const auto coarse = coarse_data(synth_config{}.ship, s.data);
    REQUIRE(coarse.has_value());
    const auto& c = coarse->runs[0];
    CHECK(c.size() * 2 <= run.size());
    CHECK(c.t.front() == run.t.front());
    CHECK(c.speed.size() == c.size());
    CHECK(c.heading.size() == c.size());
    CHECK(c.wind.size() == c.size());
    // Same impulse up to the last coarse sample (the last block holds its value to the end).
    std::size_t last = 0;
    while (run.t[last] < c.t.back()) ++last;
    const std::vector<double> t_full(run.t.begin(), run.t.begin() + std::ptrdiff_t(last + 1));
    const std::vector<double> f_full(run.thrust.begin(), run.thrust.begin() + std::ptrdiff_t(last + 1));
    CHECK(held_integral(c.t, c.thrust) == Approx(held_integral(t_full, f_full)).epsilon(1e-12));
    // Every engine-order switch of the data is a sample time of the copy.
    for (std::size_t i = 1; i <= last; ++i)
        if (run.thrust[i] != run.thrust[i - 1]) {
            bool found = false;
            for (double t : c.t) found = found || t == run.t[i];
            CHECK(found);
        }
    // Speed means: the noise (0.05 white) is averaged down, the ship's speed is kept.
    double worst = 0, sum2 = 0;
    for (std::size_t j = 1, i = 0; j + 1 < c.size(); ++j) {
        while (run.t[i] < c.t[j]) ++i;
        const double e = c.speed[j] - s.truth[0][i];
        worst = std::max(worst, std::abs(e));
        sum2 += e * e;
    }
    CHECK(std::sqrt(sum2 / double(c.size() - 2)) < 0.035); // below the raw noise
    CHECK(worst < 0.25);                                   // a window across a kink
}

TEST_CASE("coarse-to-fine gives the full-resolution fit: parameters, RSS, standard errors") {
    const auto reg = catalogue();
    for (const auto& [truth, id] : {std::pair{truth_effect{"added_mass", {{"k", 0.3}}}, "added_mass"},
                                    std::pair{truth_effect{"engine_lag", {{"tau", 12.0}}}, "engine_lag"}}) {
        const auto s = long_run({truth}, 24000);
        REQUIRE(coarse_data(synth_config{}.ship, s.data).has_value());
        const candidate_spec spec{{reg.resolve(id)}};
        const std::vector<double> u0{s.data.runs[0].speed[0]};
        noise_estimate ne;
        ne.sigma = ne.sigma_white = 0.05;
        const auto r = evaluate_candidate(synth_config{}.ship, s.data, spec, u0, ne);
        REQUIRE(r.usable);
        // The direct way: every starting point fitted on the full data, the best kept.
        fit_settings full;
        full.covariance = true;
        fit_result best;
        best.rss = std::numeric_limits<double>::infinity();
        for (const auto& start : starting_points(spec, synth_config{}.ship, s.data)) {
            auto f = fit_candidate(synth_config{}.ship, s.data, {0}, spec, start, u0, full);
            if (f.usable && f.rss < best.rss) best = f;
        }
        REQUIRE(best.usable);
        INFO(id);
        CHECK(r.rss == Approx(best.rss).epsilon(1e-6));
        CHECK(r.params[0] == Approx(best.theta[0]).margin(1e-3 * r.stderr_params[0]));
        CHECK(r.u0[0] == Approx(best.u0[0]).margin(1e-5));
        CHECK(r.stderr_params[0] == Approx(std::sqrt(best.cov_diag[0] * best.rss / double(best.n - 2))).epsilon(1e-3));
    }
}
