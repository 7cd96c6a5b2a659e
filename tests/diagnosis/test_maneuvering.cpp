// The `maneuvering` MMG family (model/maneuvering.hpp) and parameter priors (model/priors.hpp):
// a known MMG truth recovered within its standard errors, the nondimensional form against a hand
// computation, a fixed prior that stays fixed, a binding prior bound that is flagged, bad priors.
#include "diagnosis_catch.hpp"
#include "resim_check.hpp"

#include <sectan/diagnosis/model/maneuvering.hpp>
#include <sectan/diagnosis/model/priors.hpp>
#include <sectan/diagnosis/pipeline/run.hpp>
#include <sectan/diagnosis/report/json.hpp>
#include <sectan/diagnosis/report/maneuvering.hpp>
#include <sectan/diagnosis/report/model_out.hpp>
#include <sectan/diagnosis/report/priors.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

using namespace sectan::diagnosis;
using namespace sectan::diagnosis::test_support;

namespace {

const nominal_model ship{1000.0, 50.0, 2.0, 1.0};
// The truth, N per unit of v^2, v r, r^2, delta^2.
constexpr double X_vv = -2000, X_vr = 3000, X_rr = 4000, X_dd = -100;

/// mass u' + d u^2 = T + X_vv v^2 + X_vr v r + X_rr r^2 + X_dd delta^2 with v, r, delta
/// sinusoids of different periods per run (so the four monomials are not collinear), integrated
/// here by small RK4 steps (independently of simulate.hpp), plus white measurement noise.
trial_data mmg_data(unsigned seed, double noise = 0.002) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    trial_data data;
    data.source = "synthetic-mmg";
    data.channel_names = {"v", "r", "delta"};
    const double T = 200.0, dt = 0.5, pi = std::numbers::pi;
    for (int k = 0; k < 3; ++k) {
        run_data run;
        run.label = "run" + std::to_string(k + 1);
        auto v = [&](double t) { return 0.12 * std::sin(2 * pi * t / (90.0 + 20 * k)); };
        auto r = [&](double t) { return 0.06 * std::sin(2 * pi * t / (61.0 + 7 * k) + 0.7 * k); };
        auto d = [&](double t) { return 0.35 * std::sin(2 * pi * t / (43.0 + 5 * k) + 1.3); };
        double u = 2.0, t = 0.0;
        for (std::size_t i = 0; i < 1200; ++i) {
            t = double(i) * dt;
            run.t.push_back(t);
            run.thrust.push_back(T);
            run.speed.push_back(u + noise * n01(rng));
            // The channels are held over the sample interval, as simulate.hpp reads them.
            run.channels["v"].push_back(v(t));
            run.channels["r"].push_back(r(t));
            run.channels["delta"].push_back(d(t));
            const double v0 = v(t), r0 = r(t), d0 = d(t);
            auto a = [&](double uu) {
                return (T + X_vv * v0 * v0 + X_vr * v0 * r0 + X_rr * r0 * r0 + X_dd * d0 * d0 - ship.d * uu * std::abs(uu)) /
                       ship.mass;
            };
            const int sub = 20;
            const double h = dt / sub;
            for (int s = 0; s < sub; ++s) {
                const double k1 = a(u), k2 = a(u + h / 2 * k1), k3 = a(u + h / 2 * k2), k4 = a(u + h * k3);
                u += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
            }
        }
        data.runs.push_back(std::move(run));
    }
    return data;
}

diagnosis_options mmg_options() {
    diagnosis_options o;
    o.registry = catalogue();
    add_maneuvering(o.registry);
    o.effects = {"maneuvering"};
    o.jobs = 2;
    return o;
}

std::string as_is(const std::string& s) { return s; }

const candidate_result& find_candidate(const diagnosis_result& r, const std::string& id) {
    for (const auto& c : r.findings.candidates)
        if (c.spec.ids() == std::vector<std::string>{id}) return c;
    FAIL("no candidate " << id);
    return r.findings.candidates.front();
}

} // namespace

TEST_CASE("maneuvering: a known MMG truth is recovered within its standard errors") {
    const auto data = mmg_data(11);
    const auto r = run_diagnosis(ship, data, mmg_options());
    REQUIRE(r.verdict().status == verdict_status::explained);
    CHECK(r.verdict().effects == std::vector<std::string>{"maneuvering"});
    const auto& c = find_candidate(r, "maneuvering");
    REQUIRE(c.params.size() == 4);
    const double truth[] = {X_vv, X_vr, X_rr, X_dd};
    for (std::size_t q = 0; q < 4; ++q) {
        INFO(c.spec.keys()[q] << " = " << c.params[q] << " +- " << c.stderr_params[q] << ", truth " << truth[q]);
        CHECK(std::abs(c.params[q] - truth[q]) < 3 * c.stderr_params[q]);
        CHECK(c.stderr_params[q] < 0.1 * std::abs(truth[q])); // the data determines each term
    }
    CHECK(c.flags.empty());
    // Without lpp, draft, rho: N per unit only.
    const auto j = to_json(r);
    REQUIRE(j.contains("maneuvering"));
    CHECK(j["maneuvering"]["candidates"][0]["coefficients"]["X_vr"]["nondim"].is_null());
    CHECK(j["maneuvering"]["candidates"][0]["coefficients"]["X_vr"]["value"].get<double>() == c.params[1]);
    CHECK(!j.contains("priors"));
}

TEST_CASE("maneuvering: --model-out exports the family as its channel terms; re-simulated runs sit in the bracket") {
    const auto r = run_diagnosis(ship, mmg_data(11), mmg_options());
    REQUIRE(r.verdict().effects == std::vector<std::string>{"maneuvering"});
    const auto& c = find_candidate(r, "maneuvering");
    const auto file = parse_surge_model(to_json(recalibrated_model(r)), "exported");
    REQUIRE(file.effects.size() == 4);
    const std::vector<std::string> ids{"force:v^2", "force:v*r", "force:r^2", "force:delta^2"};
    for (std::size_t q = 0; q < 4; ++q) {
        CHECK(file.effects[q].effect->id() == ids[q]);
        CHECK(file.effects[q].value == std::vector<double>{c.params[q]});
        CHECK(file.effects[q].stderr_value == std::vector<double>{c.stderr_params[q]});
    }
    auto inputs = file.inputs;
    std::sort(inputs.begin(), inputs.end());
    CHECK(inputs == std::vector<std::string>{"delta", "r", "thrust", "v"});
    // Runs of another seed, re-simulated by the stepper from the file: within bracket +- noise;
    // the nominal model alone (the control) is not.
    auto control = to_json(file);
    control["effects"] = nlohmann::json::array();
    const surge_simulation with(file), without(parse_surge_model(control, "control"));
    const double sigma = 0.002;
    for (const auto& run : mmg_data(12, sigma).runs) {
        const auto good = check_run(with.bracket(run, start_state(with, run)), run.speed, sigma);
        const auto bad = check_run(without.bracket(run, start_state(without, run)), run.speed, sigma);
        INFO("run " << run.label << ": rms outside " << good.rms_outside << " with the family, " << bad.rms_outside
                    << " without");
        CHECK(good.explained(sigma));
        CHECK_FALSE(bad.explained(sigma));
    }
}

TEST_CASE("maneuvering: nondimensional form against a hand computation") {
    // q1 = 1/2 * 1000 * 7 * 0.455 = 1592.5; U_ref = 1.2 m/s.
    const auto n = nondimensional({-2000, 3000, 4000, -100, 5e4}, {20, 30, 40, 1, 500}, {7.0, 0.455, 1000.0}, 1.2);
    REQUIRE(n.size() == 5);
    CHECK(n[0].nondim == Approx(-1.2558869701726845).epsilon(1e-12)); // -2000 / 1592.5
    CHECK(n[0].nondim_stderr == Approx(0.012558869701726845).epsilon(1e-12));
    CHECK(n[1].nondim == Approx(0.26911863646557527).epsilon(1e-12)); // 3000 / (1592.5 * 7)
    CHECK(n[2].nondim == Approx(0.05126069266010957).epsilon(1e-12)); // 4000 / (1592.5 * 49)
    CHECK(n[3].nondim == Approx(-0.043607186464329324).epsilon(1e-12)); // -100 / (1592.5 * 1.44)
    CHECK(n[4].nondim == Approx(45.21193092621664).epsilon(1e-12));   // 5e4 * 1.44 / 1592.5
    CHECK(n[1].unit == "kg");
    CHECK(!n[1].uses_reference_speed);
    CHECK(n[3].uses_reference_speed);
    // Missing dimensions: no X'.
    CHECK(std::isnan(nondimensional({1, 1, 1, 1}, {}, {}, 1.0)[0].nondim));
    // U_ref = mean sqrt(speed^2 + v^2): (sqrt(9 + 16) + sqrt(0 + 1)) / 2 = 3.
    trial_data d;
    run_data run;
    run.t = {0, 1};
    run.speed = {3, 0};
    run.thrust = {0, 0};
    run.channels["v_b"] = {4, 1};
    d.runs.push_back(run);
    CHECK(reference_speed(d, {"v_b", "r", "delta"}) == Approx(3.0).epsilon(1e-15));
}

TEST_CASE("maneuvering: model file dimensions, column names and skip reasons") {
    const auto m = parse_model({{"mass", 1.0}, {"d", 1.0}, {"l", 2.0}, {"thrust_factor", 1.0}, {"lpp", 7.0},
                                {"draft", 0.455}, {"rho", 1000.0}},
                               "m.json");
    CHECK(m.lpp == 7.0);
    CHECK(m.draft == 0.455);
    CHECK(m.rho == 1000.0);
    CHECK(to_json(m)["rho"] == 1000.0);
    CHECK(!to_json(ship).contains("lpp"));
    CHECK(input_error_of([] {
              (void)parse_model({{"mass", 1.0}, {"d", 1.0}, {"l", 2.0}, {"thrust_factor", 1.0}, {"rho", "sea"}}, "m.json");
          }) == "m.json: field 'rho' must be a number, got \"sea\"");
    CHECK(input_error_of([] {
              (void)parse_model({{"mass", 1.0}, {"d", 1.0}, {"l", 2.0}, {"thrust_factor", 1.0}, {"lpp", 0.0}}, "m.json");
          }) == "m.json: lpp = 0 must be positive");

    effect_registry reg;
    add_maneuvering(reg, parse_maneuvering_columns({"v_b", "r", "delta"}));
    const auto e = reg.resolve("maneuvering4");
    CHECK(e->param_names() == std::vector<std::string>{"X_vv", "X_vr", "X_rr", "X_dd", "X_vvvv"});
    const auto data = mmg_data(3);
    CHECK(e->skip_reason(data) == std::optional<std::string>("maneuvering4: no column 'v_b' in run 'run1'"));
    effect_registry plain;
    add_maneuvering(plain);
    CHECK(!plain.resolve("maneuvering")->skip_reason(data));
    CHECK(input_error_of([] { (void)parse_maneuvering_columns({"v", "r"}); }) ==
          "--maneuvering-columns: expected 3 column names (v,r,delta), got 2");
}

TEST_CASE("priors: a fixed parameter stays fixed, the others are fitted") {
    const auto data = mmg_data(11);
    auto o = mmg_options();
    o.priors = parse_priors({{"maneuvering.X_dd", {{"fixed", X_dd}}}}, "p.json");
    const auto r = run_diagnosis(ship, data, o);
    const auto& c = find_candidate(r, "maneuvering");
    CHECK(c.params[3] == X_dd); // exactly: the coordinate is held constant
    CHECK(c.stderr_params[3] == 0);
    CHECK(c.flags.empty()); // a fixed parameter is not a finding
    for (std::size_t q = 0; q < 3; ++q) {
        const double truth[] = {X_vv, X_vr, X_rr};
        INFO(c.spec.keys()[q] << " = " << c.params[q] << " +- " << c.stderr_params[q]);
        CHECK(std::abs(c.params[q] - truth[q]) < 3 * c.stderr_params[q]);
    }
    const auto j = to_json(r);
    CHECK(j["priors"]["parameters"][0]["status"] == "fixed");
    CHECK(j["priors"]["entries"]["maneuvering.X_dd"]["fixed"] == X_dd);
    // The HTML sections and the summary line carry the same numbers.
    const auto mh = maneuvering_html(r, as_is), ph = priors_html(r, as_is);
    CHECK(mh.find("<td class='l'>X_dd</td><td>-100</td>") != std::string::npos);
    CHECK(ph.find("maneuvering.X_dd</td><td>-100</td><td class='l'>fixed") != std::string::npos);
    std::ostringstream s;
    print_maneuvering(r, s);
    CHECK(s.str().find("maneuvering in maneuvering (U_ref ") == 0);
    CHECK(s.str().find(" X_dd=-100+-0 N/rad^2 (X'=-+--)\n") != std::string::npos); // no dimensions: no X'
}

TEST_CASE("priors: a bound that binds is flagged and keeps the candidate out of the verdict") {
    const auto data = mmg_data(11);
    auto o = mmg_options();
    o.priors = parse_priors({{"maneuvering.X_vr", {{"upper", 1000.0}}}}, "p.json"); // truth 3000
    const auto r = run_diagnosis(ship, data, o);
    const auto& c = find_candidate(r, "maneuvering");
    CHECK(c.params[1] == Approx(1000.0).epsilon(1e-9));
    CHECK(c.flags.at("maneuvering.X_vr") == "at_bound");
    CHECK(r.verdict().status != verdict_status::explained);
    const auto hits = prior_hits(r);
    REQUIRE(hits.size() == 1);
    CHECK(hits[0].status == "at_upper");
    std::ostringstream s;
    print_prior_hits(r, s);
    CHECK(s.str() == "prior bound: maneuvering: maneuvering.X_vr = 1000 sits on its prior upper bound (p.json)\n");
    CHECK(to_json(r)["priors"]["parameters"][0]["status"] == "at_upper");
}

TEST_CASE("priors: a sign is a bound at zero; bad priors name the file and the key") {
    const auto p = parse_priors({{"a.x", {{"sign", "positive"}}}, {"b.y", {{"sign", "negative"}, {"lower", -3.0}}}}, "p.json");
    CHECK(p.find("a.x")->lower == 0);
    CHECK(std::isnan(p.find("a.x")->upper));
    CHECK(p.find("b.y")->upper == 0);
    CHECK(p.find("b.y")->lower == -3);
    auto err = [](const nlohmann::json& j) { return input_error_of([&] { (void)parse_priors(j, "p.json"); }); };
    CHECK(err(nlohmann::json::array()) == "p.json: priors must be a JSON object of parameter keys, got []");
    CHECK(err({{"a.x", 3}}) == "p.json: key 'a.x': expected an object {lower, upper, sign, fixed}, got 3");
    CHECK(err({{"a.x", {{"lower", 2}, {"upper", 1}}}}) == "p.json: key 'a.x': lower = 2 > upper = 1");
    CHECK(err({{"a.x", {{"sign", "positive"}, {"upper", -1}}}}) ==
          "p.json: key 'a.x': lower = 0 > upper = -1 (with sign positive)");
    CHECK(err({{"a.x", {{"fixed", 5}, {"upper", 1}}}}) == "p.json: key 'a.x': fixed = 5 is outside [-inf, 1]");
    CHECK(err({{"a.x", {{"lower", "0"}}}}) == "p.json: key 'a.x': 'lower' must be a finite number, got \"0\"");
    CHECK(err({{"a.x", {{"sign", "up"}}}}) == "p.json: key 'a.x': 'sign' must be \"positive\" or \"negative\", got \"up\"");
    CHECK(err({{"a.x", {{"min", 1}}}}) == "p.json: key 'a.x': unknown field 'min' (fields: lower, upper, sign, fixed)");
    CHECK(err({{"a.x", nlohmann::json::object()}}) == "p.json: key 'a.x': empty prior (give lower, upper, sign or fixed)");
    // Against the candidates: an unknown key lists the known ones; a prior outside the effect's bounds.
    const auto data = mmg_data(3);
    auto o = mmg_options();
    o.effects = {"added_mass"};
    o.priors = parse_priors({{"added_mass.q", {{"lower", 0}}}}, "p.json");
    CHECK(input_error_of([&] { (void)run_diagnosis(ship, data, o); }) ==
          "p.json: key 'added_mass.q' is not a parameter of any candidate effect (known keys: added_mass.k)");
    o.priors = parse_priors({{"added_mass.k", {{"lower", 30}}}}, "p.json");
    CHECK(input_error_of([&] { (void)run_diagnosis(ship, data, o); }) ==
          "p.json: key 'added_mass.k': the prior [30, inf] does not meet the effect's bounds (together [30, 20])");
}
