// sectan-synth: writes blind-test trial data from a true ship with withheld effects.
#include <sectan/diagnosis/model/model.hpp>
#include <sectan/diagnosis/report/output.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <CLI/CLI.hpp>

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

/// "id:name=value,name=value" -> truth_effect.
sectan::diagnosis::truth_effect parse_effect(const std::string& s) {
    sectan::diagnosis::truth_effect e;
    const auto colon = s.find(':');
    e.id = s.substr(0, colon);
    if (colon == std::string::npos) return e;
    std::stringstream in(s.substr(colon + 1));
    for (std::string kv; std::getline(in, kv, ',');) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos)
            throw sectan::invalid_argument("--effect '" + s + "': expected name=value, got '" + kv + "'");
        std::size_t used = 0;
        double v = 0;
        try {
            v = std::stod(kv.substr(eq + 1), &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != kv.size() - eq - 1)
            throw sectan::invalid_argument("--effect '" + s + "': '" + kv.substr(eq + 1) + "' is not a number");
        e.params[kv.substr(0, eq)] = v;
    }
    return e;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"sectan-synth: trial data of a ship with effects the diagnosis is not told"};
    sectan::diagnosis::synth_config cfg;
    std::string out_path, model_out, model_in;
    std::vector<std::string> effects;
    app.add_option("--out", out_path, "trial data CSV to write")->required();
    app.add_option("--model-out", model_out, "also write the nominal model JSON here");
    app.add_option("--model", model_in, "nominal ship (JSON); default mass 1e7, d 15625, l 2");
    app.add_option("--effect", effects,
                   "withheld effect 'id:param=value,...' (catalogue ids, or hump:amplitude=,speed=,width=, "
                   "periodic_force:amplitude=,period=, run_resistance:spread=); repeatable");
    app.add_option("--seed", cfg.seed, "random seed");
    app.add_option("--runs", cfg.runs, "number of runs (reciprocal headings alternate)")->check(CLI::Range(1, 1000));
    app.add_option("--samples", cfg.samples, "samples per run")->check(CLI::Range(10, 10000000));
    app.add_option("--dt", cfg.dt, "mean sample interval (s)")->check(CLI::PositiveNumber);
    app.add_option("--jitter", cfg.dt_jitter, "sampling jitter fraction")->check(CLI::Range(0.0, 0.9));
    app.add_option("--noise-white", cfg.noise_white, "white noise sigma (m/s)")->check(CLI::NonNegativeNumber);
    app.add_option("--noise-ar1", cfg.noise_ar1, "AR(1)/OU noise sigma (m/s)")->check(CLI::NonNegativeNumber);
    app.add_option("--ar1-time", cfg.ar1_time, "AR(1)/OU correlation time (s)")->check(CLI::PositiveNumber);
    app.add_option("--wind", cfg.wind_speed, "true wind speed (m/s)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        namespace dg = sectan::diagnosis;
        dg::check_outputs({{"--out", out_path}, {"--model-out", model_out}}, {{"--model", model_in}});
        if (!model_in.empty()) cfg.ship = dg::read_model(model_in);
        for (const auto& s : effects) cfg.effects.push_back(parse_effect(s));
        const auto result = dg::synthesize(cfg);
        std::vector<dg::output_file> files{{out_path, [&](std::ostream& f) { dg::write_trial_csv(result.data, f); }}};
        if (!model_out.empty()) files.emplace_back(model_out, dg::to_json(cfg.ship).dump(2) + '\n');
        dg::write_files(files); // both files, or neither
    } catch (const std::exception& e) {
        std::cerr << "sectan-synth: error: " << e.what() << '\n';
        return 1;
    }
    return 0;
}
