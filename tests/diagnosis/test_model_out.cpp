// --model-out (report/model_out.hpp), the "sectan.surge_model/1" loader (model/surge_file.hpp)
// and its stepper simulation (model/resimulate.hpp): bad files are refused naming file and
// field; the stepper bracket holds the RK4 simulation of the same effects; re-simulated held-out
// runs sit within bracket +- noise with the exported model and not without its effect.
#include "diagnosis_catch.hpp"
#include "resim_check.hpp"

#include <sectan/diagnosis/model/resimulate.hpp>
#include <sectan/diagnosis/model/simulate.hpp>
#include <sectan/diagnosis/report/model_out.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

using namespace sectan::diagnosis;
using namespace sectan::diagnosis::test_support;

namespace {

std::string temp_file(const std::string& name, const std::string& text) {
    const auto dir = std::filesystem::temp_directory_path() / ("sectan_model_out_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto p = (dir / name).string();
    std::ofstream(p) << text;
    return p;
}

std::string load_error(const std::string& text) {
    const auto p = temp_file("m.json", text);
    try {
        (void)load_surge_model(p);
    } catch (const sectan::input_error& e) {
        std::string s = e.what();
        const auto at = s.find(p);
        if (at != std::string::npos) s.replace(at, p.size(), "m.json");
        return s;
    }
    return "<no input_error>";
}

const std::string nominal = R"("nominal": {"mass": 1e7, "d": 15625, "l": 2, "thrust_factor": 1})";
const std::string lag_effect = R"({"id": "engine_lag", "params": {"tau": {"value": 15, "stderr": 0.1}}})";

std::string file_with(const std::string& effects, const std::string& inputs = R"(["thrust"])") {
    return R"({"schema": "sectan.surge_model/1", )" + nominal + R"(, "effects": [)" + effects + R"(], "inputs": )" +
           inputs + "}";
}

} // namespace

TEST_CASE("bad surge model files: one line naming the file and the field") {
    CHECK(load_error(R"({"schema": "sectan.surge_model/1", )" + nominal + R"(, "inputs": ["thrust"]})") ==
          "m.json: missing field 'effects'");
    CHECK(load_error(R"({"schema": "sectan.surge_model/1", "effects": [], "inputs": ["thrust"]})") ==
          "m.json: missing field 'nominal'");
    CHECK(load_error(file_with(R"({"id": "engine_lag", "params": {}})")) ==
          "m.json: missing field 'effects[0].params.tau'");
    CHECK(load_error(file_with(R"({"id": "engine_lag", "params": {"tau": {"stderr": 1}}})")) ==
          "m.json: missing field 'effects[0].params.tau.value'");
    CHECK(load_error(file_with(R"({"id": "engine_lag", "params": {"tau": {"value": "15"}}})")) ==
          "m.json: field 'effects[0].params.tau.value' must be a number, got \"15\"");
    CHECK(load_error(file_with(R"({"id": 3, "params": {}})")) == "m.json: field 'effects[0].id' must be a string, got 3");
    CHECK(load_error(file_with(lag_effect, R"("thrust")")) ==
          "m.json: field 'inputs' must be an array of strings, got \"thrust\"");
    CHECK(load_error(file_with(R"({"id": "warp", "params": {}})")).rfind(
              "m.json: effects[0].id: unknown effect id 'warp' (known: current, sensor_bias, ", 0) == 0);
    CHECK(load_error(file_with(lag_effect + "," + lag_effect)) ==
          "m.json: effects[1].id: effect 'engine_lag' is listed twice");
    CHECK(load_error(file_with(R"({"id": "engine_lag", "params": {"tau": {"value": 15}, "k": {"value": 1}}})")) ==
          "m.json: effects[0].params: 'k' is not a parameter of engine_lag (parameters: tau)");
    CHECK(load_error(file_with(R"({"id": "engine_lag", "params": {"tau": {"value": -2}}})")) ==
          "m.json: field 'effects[0].params.tau.value' = -2 is outside the bounds of engine_lag (0, inf)");
    CHECK(load_error(file_with(R"({"id": "force:v*r", "params": {"k": {"value": 6872}}})")) ==
          "m.json: field 'inputs' does not list 'v', which an effect reads");
    CHECK(load_error(file_with(lag_effect, "[]")) == "m.json: field 'inputs' does not list 'thrust', which the surge model reads");
    CHECK(load_error(R"({"schema": "sectan.diagnosis/1"})") == "m.json: schema 'sectan.diagnosis/1' is not sectan.surge_model/1");
    CHECK(load_error(R"({"schema": "sectan.surge_model/1", "nominal": {"mass": 1e7, "mass": 2e7}})") ==
          "m.json: key 'mass' appears twice in one object; give each field once");
    CHECK(load_error(R"({"schema": "sectan.surge_model/1", "nominal": {"mass": 1e7, "d": 1, "l": 2}, "effects": [],
                        "inputs": ["thrust"]})") == "m.json: nominal: missing field 'thrust_factor'");
    CHECK(load_error("{\"schema\": ") .rfind("m.json: invalid JSON", 0) == 0);
    CHECK(load_error("[1]") == "m.json: a surge model file must be a JSON object");
}

TEST_CASE("a written model reads back as written") {
    const auto text = file_with(lag_effect + R"(, {"id": "force:heading*speed^2", "params": {"k": {"value": -0.5, "stderr": null}}})",
                                R"(["thrust", "heading"])");
    const auto m = load_surge_model(temp_file("rt.json", text));
    REQUIRE(m.effects.size() == 2);
    CHECK(m.effects[0].effect->id() == "engine_lag");
    CHECK(m.effects[0].value == std::vector<double>{15});
    CHECK(m.effects[0].stderr_value == std::vector<double>{0.1});
    CHECK(std::isnan(m.effects[1].stderr_value[0]));
    const auto again = parse_surge_model(to_json(m), "again");
    CHECK(to_json(again) == to_json(m));
    CHECK(to_json(m)["effects"][1]["params"]["k"]["stderr"].is_null());

    // The columns a model was fitted on are rebuilt from its `derived` and `speed`.
    auto derived = m;
    derived.derived = {"kn=speed*3600/1852", "u=kn*1852/3600*2"};
    derived.speed = "u";
    synth_config cfg;
    cfg.samples = 50;
    cfg.runs = 1;
    const auto data = synthesize(cfg).data;
    const auto as_fitted = with_model_columns(data, parse_surge_model(to_json(derived), "derived"));
    CHECK(as_fitted.runs[0].speed[7] == Approx(2 * data.runs[0].speed[7]).epsilon(1e-14));
    CHECK(as_fitted.channel_names.back() == "kn");
}

TEST_CASE("the stepper bracket of an exported model holds the diagnosis' own RK4 simulation") {
    synth_config cfg;
    cfg.samples = 900;
    cfg.runs = 2;
    cfg.seed = 3;
    const auto data = synthesize(cfg).data;
    const nominal_model& m = cfg.ship;
    const auto reg = catalogue_with_channels();
    struct set {
        std::vector<std::pair<std::string, std::vector<double>>> effects;
    };
    const std::vector<set> sets{
        {{{"added_mass", {0.2}}, {"resistance_scale", {0.1}}, {"engine_lag", {15}}, {"sensor_bias", {0.05}}}},
        {{{"time_delay", {8}}, {"linear_damping", {5000}}, {"constant_resistance", {2e4}}, {"current", {0.2}}}},
        {{{"wind_drag", {300}}, {"force:heading*speed^2", {-0.5}}, {"force:wind", {1000}}, {"exponent_shift", {0.05}},
          {"thrust_scale", {0.9}}}},
        {{{"engine_lag", {6}}, {"time_delay", {4}}}},
        {{{"engine_lag", {1}}}},     // past 600 lag times (t > 600 s): the cut, bounding forcing
        {{{"wind_drag", {-100}}}},   // k < 0: the bounding forms swap where speed + wind changes sign
    };
    for (const auto& s : sets) {
        surge_model_file file;
        file.nominal = m;
        std::vector<effect_ptr> effs;
        std::vector<double> theta;
        for (const auto& [id, p] : s.effects) {
            effs.push_back(reg.resolve(id));
            file.effects.push_back({effs.back(), p, std::vector<double>(p.size(), 0.0)});
            theta.insert(theta.end(), p.begin(), p.end());
        }
        file.inputs = needed_inputs(effs);
        file.noise_sigma = 0.05;
        const surge_simulation sim(file);
        for (const auto& run : data.runs) {
            const double u0 = run.speed[0];
            const auto rk4 = simulate_run(m, effs, theta, run, u0, 16);
            const auto env = sim.bracket(run, u0);
            double worst = 0, width = 0;
            for (std::size_t i = 0; i < run.size(); ++i) {
                worst = std::max({worst, env.lower[i] - rk4[i], rk4[i] - env.upper[i]});
                width = std::max(width, env.upper[i] - env.lower[i]);
            }
            INFO(s.effects.front().first << " run " << run.label << ": RK4 outside the bracket by " << worst
                                         << ", max width " << width);
            CHECK(worst <= 2e-4);
            CHECK(width <= 2e-3);
            CHECK(width > 0);
        }
    }
}

TEST_CASE("held-out runs re-simulated from the exported file sit within bracket +- noise; without the effect they do not") {
    synth_config train;
    train.effects = {{"engine_lag", {{"tau", 15}}}, {"resistance_scale", {{"s", 0.1}}}};
    train.samples = 1200;
    train.seed = 11;
    synth_config held = train;
    held.seed = 12;
    held.runs = 2;
    const auto data = synthesize(train).data;
    const auto holdout = synthesize(held).data;
    diagnosis_options o;
    o.effects = {"engine_lag", "resistance_scale", "added_mass", "thrust_scale"};
    o.holdout = holdout;
    o.jobs = 2;
    const auto result = run_diagnosis(train.ship, data, o);
    REQUIRE(result.verdict().status == verdict_status::explained);
    auto effects = result.verdict().effects;
    std::sort(effects.begin(), effects.end());
    REQUIRE(effects == std::vector<std::string>{"engine_lag", "resistance_scale"});

    const auto path = temp_file("recalibrated.json", surge_model_text(recalibrated_model(result)));
    const auto file = load_surge_model(path);
    REQUIRE(file.effects.size() == 2);
    CHECK(file.verdict.at("status") == "explained");
    CHECK(file.verdict.at("heldout_method") == "holdout file");
    CHECK(file.inputs == std::vector<std::string>{"thrust"});
    const double sigma = file.noise_sigma;
    REQUIRE(sigma == Approx(0.05).epsilon(0.1));

    auto control = to_json(file); // the same file with the lag left out
    for (std::size_t i = 0; i < control["effects"].size(); ++i)
        if (control["effects"][i]["id"] == "engine_lag") control["effects"].erase(i);
    const surge_simulation with(file), without(parse_surge_model(control, "control"));
    for (const auto& run : holdout.runs) {
        const auto good = check_run(with.bracket(run, start_state(with, run)), run.speed, sigma);
        const auto bad = check_run(without.bracket(run, start_state(without, run)), run.speed, sigma);
        INFO("run " << run.label << ": with the lag rms outside " << good.rms_outside << ", beyond 4 sigma "
                    << good.beyond_4sigma << "; without " << bad.rms_outside << ", " << bad.beyond_4sigma);
        CHECK(good.explained(sigma));
        CHECK_FALSE(bad.explained(sigma));
    }
}

TEST_CASE("a verdict that is not explained exports the nominal model alone and says so") {
    synth_config cfg; // no effect: the nominal model is the truth
    cfg.samples = 600;
    cfg.seed = 21;
    diagnosis_options o;
    o.effects = {"added_mass", "engine_lag"};
    const auto result = run_diagnosis(cfg.ship, synthesize(cfg).data, o);
    REQUIRE(result.verdict().status == verdict_status::none);
    const auto m = parse_surge_model(to_json(recalibrated_model(result, {{"kn=speed*3600/1852"}, "speed"})), "none");
    CHECK(m.effects.empty());
    CHECK(m.inputs == std::vector<std::string>{"thrust"});
    CHECK(m.derived == std::vector<std::string>{"kn=speed*3600/1852"});
    CHECK(m.verdict.at("status") == "none");
    CHECK(m.nominal.mass == cfg.ship.mass);
}
