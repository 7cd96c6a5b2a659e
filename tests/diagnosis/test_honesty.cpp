// Honest fits: plausibility flags (a parameter at its bound, a degenerate covariance) that keep
// a fit from being the verdict, the data's scale against the model (speed in knots), each run's
// start held to the measured start, and a failed leave-one-run-out fold that makes the
// candidate unusable instead of scoring it with parameters that saw the held-out run.
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/diagnosis.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <random>
#include <string>

using namespace sectan::diagnosis;

namespace {

synth_result small(std::vector<truth_effect> effs, unsigned long long seed) {
    synth_config c;
    c.runs = 4;
    c.samples = 1500;
    c.seed = seed;
    c.effects = std::move(effs);
    return synthesize(c);
}

diagnose_options only(std::vector<std::string> ids) {
    diagnose_options o;
    o.effects = std::move(ids);
    o.pairs = false;
    return o;
}

candidate_result ranked_candidate(const std::string& id, double shrink, double rss) {
    candidate_result c;
    c.spec.effects = {catalogue().resolve(id)};
    c.usable = true;
    c.shrink = shrink;
    c.heldout_rss = rss;
    c.params = {1.0};
    c.stderr_params = {0.1};
    return c;
}

} // namespace

TEST_CASE("plausibility: a truth beyond the catalogue's bound is flagged at_bound and is not the verdict") {
    const nominal_model ship = synth_config{}.ship;
    for (const auto& [id, name, value] : {std::tuple{"added_mass", "k", 30.0}, std::tuple{"resistance_scale", "s", -0.95}}) {
        INFO(id);
        const auto s = small({{id, {{name, value}}}}, 41);
        const auto d = diagnose(ship, s.data, catalogue(), only({id}));
        REQUIRE(d.candidates.size() == 1);
        const std::string key = std::string(id) + "." + name;
        CHECK(d.candidates[0].flags.at(key) == "at_bound");
        CHECK(d.verdict.status == verdict_status::unexplained);
        CHECK(d.verdict.reason.find(key + " at_bound") != std::string::npos);
        CHECK(to_json(d)["candidates"][0]["flags"][key] == "at_bound");
        CHECK(d.verdict.effects.empty());
    }
}

TEST_CASE("plausibility: an effect the data cannot see has a degenerate covariance") {
    // Constant thrust per run: an engine lag changes nothing, its parameter has no information.
    const nominal_model ship = synth_config{}.ship;
    auto s = small({}, 42);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0, 0.05);
    const auto rs = catalogue().resolve("resistance_scale");
    for (auto& run : s.data.runs) {
        for (auto& th : run.thrust) th = 1.0e6;
        const auto y = simulate_run(ship, {rs}, {0.2}, run, run.speed.front());
        for (std::size_t i = 0; i < run.size(); ++i) run.speed[i] = y[i] + noise(rng);
    }
    const auto d = diagnose(ship, s.data, catalogue(), only({"engine_lag", "resistance_scale"}));
    const candidate_result* lag = nullptr;
    for (const auto& c : d.candidates)
        if (c.spec.ids() == std::vector<std::string>{"engine_lag"}) lag = &c;
    REQUIRE(lag);
    CHECK(lag->flags.at("engine_lag.tau") == "degenerate_covariance");
    CHECK(d.verdict.effects == std::vector<std::string>{"resistance_scale"});
}

TEST_CASE("verdict: a flagged best candidate is named in the reason and the next one decides") {
    std::vector<gap_span> spans{gap_span{}};
    noise_estimate noise;
    noise.sigma = noise.sigma_white = 0.05;
    auto a = ranked_candidate("added_mass", 0.9, 1.0);
    a.flags["added_mass.k"] = "at_bound";
    const auto b = ranked_candidate("thrust_scale", 0.8, 2.0);
    const auto v = decide_verdict(spans, {a, b}, noise);
    CHECK(v.status == verdict_status::explained);
    CHECK(v.effects == std::vector<std::string>{"thrust_scale"});
    CHECK(v.candidate == 1);
    CHECK(v.shrink == 0.8);
    CHECK(v.reason == "the best candidate removes at least half of the held-out gap; not used (a parameter at its "
                      "bound or with a degenerate covariance): added_mass (added_mass.k at_bound)");
    const auto w = decide_verdict(spans, {a}, noise);
    CHECK(w.status == verdict_status::unexplained);
    CHECK(w.reason == "every fitted candidate has a parameter at its bound or with a degenerate covariance; not used "
                      "(a parameter at its bound or with a degenerate covariance): added_mass (added_mass.k at_bound)");
}

TEST_CASE("scale: speed in knots is warned about, m/s is not") {
    const nominal_model ship = synth_config{}.ship;
    auto s = small({}, 43);
    const auto ok = check_scale(ship, s.data);
    CHECK(ok.warnings.empty());
    CHECK(ok.speed_ratio > 0.8);
    CHECK(ok.speed_ratio < 1.2);
    for (auto& run : s.data.runs)
        for (auto& u : run.speed) u *= 1.9438; // knots
    const auto knots = check_scale(ship, s.data);
    REQUIRE(knots.warnings.size() >= 1);
    CHECK(knots.speed_ratio == Approx(1.9438 * ok.speed_ratio).epsilon(0.02));
    CHECK(knots.warnings[0].find("times the nominal model's terminal speed") != std::string::npos);
    CHECK(knots.warnings[0].find("warned beyond a factor 1.5") != std::string::npos);
    diagnose_options o = only({"resistance_scale"});
    const auto d = diagnose(ship, s.data, catalogue(), o);
    CHECK(to_json(d, o)["scale"]["warnings"].size() == knots.warnings.size());
    o.scale_factor = 2.5; // the factor is the option's
    CHECK(diagnose(ship, s.data, catalogue(), o).scale.warnings.empty());
}

TEST_CASE("start: every run starts within the band around its measured start, the nominal model too") {
    const nominal_model ship = synth_config{}.ship;
    const auto s = small({{"sensor_bias", {{"b", 0.25}}}}, 44);
    const auto d = diagnose(ship, s.data, catalogue(), only({"sensor_bias"}));
    REQUIRE(d.band.measured.size() == s.data.runs.size());
    const double half = 3 * d.noise_filter.sigma;
    for (std::size_t k = 0; k < s.data.runs.size(); ++k) {
        INFO("run " << k);
        CHECK(d.band.hi[k] - d.band.lo[k] == Approx(2 * half));
        // The measured start is near the true one (seen through the bias)...
        CHECK(std::abs(d.band.measured[k] - (s.u0[k] + 0.25)) < half);
        // ...the nominal model starts inside the band...
        CHECK(d.nominal.u0[k] >= d.band.lo[k] - 1e-12);
        CHECK(d.nominal.u0[k] <= d.band.hi[k] + 1e-12);
        // ...and a candidate's predicted first measurement (state + bias) does, its state need not.
        const auto& c = d.candidates.front();
        CHECK(c.u0[k] + c.params[0] >= d.band.lo[k] - 1e-9);
        CHECK(c.u0[k] + c.params[0] <= d.band.hi[k] + 1e-9);
    }
    CHECK(d.candidates.front().params[0] == Approx(0.25).margin(0.02));
    const auto j = to_json(d);
    CHECK(j["initial_speed"]["runs"].size() == s.data.runs.size());
    CHECK(j["initial_speed"]["runs"][0]["run"] == s.data.runs[0].label);
    CHECK(j["initial_speed"]["runs"][0]["band_lo"] == d.band.lo[0]);
    CHECK(j["initial_speed"]["n_sigma"] == 3.0);
}

TEST_CASE("start: a start whose free optimum lies outside its band ends on the band's edge, the rest refitted there") {
    // A band above the true start: the constrained optimum is its lower edge, exactly (an active
    // set; a smooth map such as mid + half*sin(z) stalls short of a stationary edge).
    const nominal_model ship = synth_config{}.ship;
    const auto s = small({{"resistance_scale", {{"s", 0.2}}}}, 45);
    const candidate_spec spec{{catalogue().resolve("resistance_scale")}};
    start_band band;
    for (std::size_t k = 0; k < s.data.runs.size(); ++k) {
        band.runs.push_back(s.data.runs[k].label);
        band.measured.push_back(s.u0[k] + 0.15);
        band.lo.push_back(s.u0[k] + 0.1);
        band.hi.push_back(s.u0[k] + 0.2);
    }
    fit_settings banded;
    banded.band = &band;
    const std::vector<std::size_t> runs{0, 1};
    const auto f = fit_candidate(ship, s.data, runs, spec, {0.0}, {band.measured[0], band.measured[1]}, banded);
    REQUIRE(f.usable);
    for (std::size_t r = 0; r < runs.size(); ++r) CHECK(f.u0[r] == band.lo[runs[r]]);
    // The effect is refitted with the starts held there: no other s does better from those starts.
    for (double ds : {-0.02, 0.02}) {
        fit_settings none;
        start_band point = band;
        point.hi = point.lo;
        none.band = &point;
        none.fix_theta = true;
        const auto g = fit_candidate(ship, s.data, runs, spec, {f.theta[0] + ds}, f.u0, none);
        CHECK(g.rss > f.rss);
    }
    // With the band around the truth the start is free inside it and the truth is found.
    const auto free_fit = fit_candidate(ship, s.data, runs, spec, {0.0}, {s.u0[0], s.u0[1]});
    CHECK(free_fit.theta[0] == Approx(0.2).margin(0.02));
}

TEST_CASE("plausibility: a standard error a thousand times the value is a degenerate covariance") {
    const candidate_spec spec{{catalogue().resolve("engine_lag")}};
    CHECK(plausibility_flags(spec, {1.5e9}, {1.9e15}, {0}).at("engine_lag.tau") == "degenerate_covariance");
    CHECK(plausibility_flags(spec, {2.0}, {0.5}, {0}).empty());
    CHECK(plausibility_flags(spec, {2.0}, {0.0}, {0}).at("engine_lag.tau") == "degenerate_covariance");
}

TEST_CASE("leave-one-run-out: a failed fold makes the candidate unusable, never scored with leaked parameters") {
    const nominal_model ship = synth_config{}.ship;
    const auto s = small({{"thrust_scale", {{"eta", 0.9}}}}, 45);
    const candidate_spec spec{{catalogue().resolve("thrust_scale")}};
    std::vector<double> u0;
    for (const auto& r : s.data.runs) u0.push_back(r.speed.front());
    noise_estimate noise;
    noise.sigma = noise.sigma_white = 0.05;
    const auto band = make_start_band(s.data, noise.sigma);
    // The fold that holds out run 3 (index 2) fails; every other fit is the real one.
    auto failing = [&](const nominal_model& m, const trial_data& d, const std::vector<std::size_t>& runs,
                       const candidate_spec& sp, std::vector<double> th, std::vector<double> u, const fit_settings& fs) {
        if (!fs.fix_theta && runs.size() == 3 && std::find(runs.begin(), runs.end(), 2) == runs.end()) return fit_result{};
        return fit_candidate(m, d, runs, sp, std::move(th), std::move(u), fs);
    };
    const auto c = evaluate_candidate(ship, s.data, spec, u0, noise, {}, &band, failing);
    CHECK_FALSE(c.usable);
    CHECK(c.unusable_reason == "leave-one-run-out fold without run '3': the fit failed (no held-out score without "
                               "leaked parameters)");
    CHECK(c.heldout_run_rms.empty());
    CHECK_FALSE(std::isfinite(c.heldout_rms));
    const auto real = evaluate_candidate(ship, s.data, spec, u0, noise, {}, &band);
    CHECK(real.usable);
    CHECK(real.heldout_run_rms.size() == 4);
    // Ranked behind any usable candidate, it cannot be the verdict.
    std::vector<gap_span> spans{gap_span{}};
    const auto v = decide_verdict(spans, {c}, noise);
    CHECK(v.status == verdict_status::unexplained);
    CHECK(v.reason == "no candidate effect could be fitted (best-ranked thrust_scale: " + c.unusable_reason + ")");
}
