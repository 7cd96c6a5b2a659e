// The fitted simulation (fixed grid, RK4, exact lag, split at delayed switches) against the
// independent CVODE truth of the generator, its Jet derivatives, and the nominal envelope.
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/model/envelope.hpp>
#include <sectan/diagnosis/fit/fit.hpp>
#include <sectan/diagnosis/model/simulate.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <cmath>

using namespace sectan::diagnosis;

namespace {

synth_result noise_free(const std::vector<truth_effect>& effs, std::size_t samples = 1500) {
    synth_config c;
    c.effects = effs;
    c.samples = samples;
    c.runs = 2;
    c.noise_white = 0;
    c.seed = 11;
    return synthesize(c);
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}

} // namespace

TEST_CASE("each catalogue effect: fitted simulation matches the CVODE truth") {
    const auto reg = catalogue();
    struct entry {
        std::string id;
        std::string param;
        double value;
    };
    const std::vector<entry> cases = {
        {"current", "c", 0.3},          {"sensor_bias", "b", 0.2},        {"added_mass", "k", 0.4},
        {"resistance_scale", "s", 0.2}, {"exponent_shift", "dl", 0.1},    {"linear_damping", "c1", 1.5e4},
        {"constant_resistance", "r0", 8e4}, {"wind_drag", "k", 400},      {"engine_lag", "tau", 20},
        {"thrust_scale", "eta", 0.85},  {"time_delay", "tau", 12.5},
    };
    const nominal_model m = synth_config{}.ship;
    for (const auto& c : cases) {
        INFO(c.id);
        const auto s = noise_free({{c.id, {{c.param, c.value}}}});
        const auto e = reg.resolve(c.id);
        for (std::size_t r = 0; r < s.data.runs.size(); ++r) {
            const auto y = simulate_run(m, {e}, {c.value}, s.data.runs[r], s.u0[r]);
            const double err = max_abs_diff(y, s.truth[r]);
            CHECK(err < 2e-4); // m/s; the noise is 0.05
            // And the effect matters (the comparison is not vacuous).
            CHECK(max_abs_diff(s.truth[r], s.nominal[r]) > 50 * err);
        }
    }
}

TEST_CASE("a pair of effects composes like the truth") {
    const auto reg = catalogue();
    const auto s = noise_free({{"engine_lag", {{"tau", 15}}}, {"time_delay", {{"tau", 7}}}, {"sensor_bias", {{"b", 0.1}}}});
    const nominal_model m = synth_config{}.ship;
    const auto y = simulate_run(m, {reg.resolve("engine_lag"), reg.resolve("time_delay"), reg.resolve("sensor_bias")},
                                {15, 7, 0.1}, s.data.runs[0], s.u0[0]);
    CHECK(max_abs_diff(y, s.truth[0]) < 2e-4);
}

TEST_CASE("Jet derivatives agree with central differences") {
    const auto reg = catalogue();
    const auto s = noise_free({}, 600);
    const nominal_model m = synth_config{}.ship;
    const run_data& run = s.data.runs[0];
    for (const auto& [id, p0] : std::vector<std::pair<std::string, double>>{
             {"time_delay", 6.3}, {"engine_lag", 9.0}, {"added_mass", 0.2}, {"wind_drag", 100.0}, {"exponent_shift", 0.05}}) {
        INFO(id);
        const auto e = reg.resolve(id);
        const int steps = choose_substeps(m, run);
        std::vector<jet> out(run.size());
        jet p(p0, 0);
        jet u0(s.u0[0], 1);
        simulate_run<jet>(m, {{e.get(), &p}}, run, u0, steps, out.data());
        const double h = 1e-6 * std::max(1.0, std::abs(p0));
        const auto yp = simulate_run(m, {e}, {p0 + h}, run, s.u0[0], steps);
        const auto ym = simulate_run(m, {e}, {p0 - h}, run, s.u0[0], steps);
        double worst = 0, scale = 0;
        for (std::size_t i = 0; i < run.size(); ++i) {
            const double fd = (yp[i] - ym[i]) / (2 * h);
            worst = std::max(worst, std::abs(fd - out[i].v[0]));
            scale = std::max(scale, std::abs(fd));
        }
        CHECK(scale > 0);
        CHECK(worst <= 1e-5 * scale + 1e-9);
    }
}

TEST_CASE("the nominal envelope brackets the CVODE nominal within its width") {
    const auto s = noise_free({}, 1200);
    const nominal_model m = synth_config{}.ship;
    for (std::size_t r = 0; r < s.data.runs.size(); ++r) {
        const auto env = nominal_envelope(m, s.data.runs[r], s.u0[r], 1e-4);
        double widest = 0;
        for (std::size_t i = 0; i < env.lower.size(); ++i) {
            CHECK(env.lower[i] <= s.nominal[r][i] + 1e-7);
            CHECK(env.upper[i] >= s.nominal[r][i] - 1e-7);
            widest = std::max(widest, env.upper[i] - env.lower[i]);
        }
        CHECK(widest <= 1e-4 * (1 + 1e-9));
    }
}
