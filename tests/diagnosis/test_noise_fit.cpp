// Noise estimate (white and AR(1)), the Ceres fit, and its standard errors.
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/fit/evaluate.hpp>
#include <sectan/diagnosis/fit/fit.hpp>
#include <sectan/diagnosis/data/noise.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <cmath>
#include <random>

using namespace sectan::diagnosis;

namespace {

/// A smooth "model error" plus noise on irregular times.
void series(double white, double ar, double phi, std::vector<std::vector<double>>& t,
            std::vector<std::vector<double>>& y, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0, 1);
    std::uniform_real_distribution<double> u(0.8, 1.2);
    for (int r = 0; r < 4; ++r) {
        std::vector<double> tt, yy;
        double x = ar * n(rng), time = 0;
        for (int i = 0; i < 5000; ++i) {
            x = phi * x + ar * std::sqrt(1 - phi * phi) * n(rng);
            tt.push_back(time);
            yy.push_back(0.3 * std::sin(time / 200.0) + white * n(rng) + x);
            time += u(rng);
        }
        t.push_back(tt);
        y.push_back(yy);
    }
}

} // namespace

TEST_CASE("white noise: sigma recovered, no AR(1) part") {
    std::vector<std::vector<double>> t, y;
    series(0.05, 0.0, 0.0, t, y, 3);
    const auto e = estimate_noise(t, y);
    CHECK(e.sigma == Approx(0.05).epsilon(0.03));
    CHECK(e.inflation() == Approx(1.0).epsilon(0.2));
}

TEST_CASE("white plus AR(1) noise: marginal sigma and the variance of window means") {
    std::vector<std::vector<double>> t, y;
    series(0.03, 0.04, 0.8, t, y, 5);
    const auto e = estimate_noise(t, y);
    CHECK(e.sigma == Approx(0.05).epsilon(0.06));
    CHECK(e.phi == Approx(0.8).margin(0.08));
    // The mean of 31 samples: white 0.03^2/31 + AR part; compare with the exact formula.
    double s = 0;
    for (int j = 0; j < 31; ++j)
        for (int k = 0; k < 31; ++k) s += std::pow(0.8, std::abs(j - k));
    const double exact = std::sqrt(0.03 * 0.03 / 31 + 0.04 * 0.04 * s / (31.0 * 31.0));
    CHECK(e.sigma_of_mean(31) == Approx(exact).epsilon(0.15));
}

TEST_CASE("the fit recovers an effect exactly on noise-free data, with bounds respected") {
    synth_config c;
    c.runs = 2;
    c.samples = 1500;
    c.noise_white = 0;
    c.effects = {{"added_mass", {{"k", 0.3}}}};
    const auto s = synthesize(c);
    const auto reg = catalogue();
    const candidate_spec spec{{reg.resolve("added_mass")}};
    std::vector<double> u0;
    for (const auto& r : s.data.runs) u0.push_back(r.speed[0] + 0.1); // a wrong start
    fit_settings fs;
    fs.covariance = true;
    const auto f = fit_candidate(c.ship, s.data, {0, 1}, spec, {0.0}, u0, fs);
    REQUIRE(f.usable);
    CHECK(f.theta[0] == Approx(0.3).margin(1e-4));
    CHECK(f.u0[0] == Approx(s.u0[0]).margin(1e-4));
    CHECK(std::sqrt(f.rss / double(f.n)) < 1e-4);
    REQUIRE(f.cov_diag.size() == 1);
    CHECK(f.cov_diag[0] > 0);
    // engine_lag on data without lag: tau stays >= 0 (its bound).
    const auto g = fit_candidate(c.ship, s.data, {0, 1}, {{reg.resolve("engine_lag")}}, {5.0}, u0, {});
    CHECK(g.theta[0] >= 0.0);
}

TEST_CASE("standard errors match the scatter of estimates over noise seeds") {
    const auto reg = catalogue();
    const candidate_spec spec{{reg.resolve("resistance_scale")}};
    std::vector<double> est, se;
    for (unsigned seed = 1; seed <= 8; ++seed) {
        synth_config c;
        c.runs = 2;
        c.samples = 900;
        c.seed = seed;
        c.noise_white = 0.05;
        c.effects = {{"resistance_scale", {{"s", 0.1}}}};
        const auto s = synthesize(c);
        noise_estimate ne;
        ne.sigma = ne.sigma_white = 0.05;
        std::vector<double> u0{s.data.runs[0].speed[0], s.data.runs[1].speed[0]};
        const auto r = evaluate_candidate(c.ship, s.data, spec, u0, ne);
        REQUIRE(r.usable);
        est.push_back(r.params[0]);
        se.push_back(r.stderr_params[0]);
    }
    double mean = 0, var = 0, se_mean = 0;
    for (double x : est) mean += x / double(est.size());
    for (double x : est) var += (x - mean) * (x - mean) / double(est.size() - 1);
    for (double x : se) se_mean += x / double(se.size());
    CHECK(mean == Approx(0.1).margin(3 * se_mean));
    // Scatter and reported error agree within the spread expected from 8 samples.
    CHECK(std::sqrt(var) > 0.4 * se_mean);
    CHECK(std::sqrt(var) < 2.0 * se_mean);
}
