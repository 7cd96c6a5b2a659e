// sectan._diagnosis: the sim-to-real diagnosis (sectan::diagnosis::run_diagnosis) and the blind-test
// generator in Python. Data cross as CSV text (the C++ reader's strict checks apply unchanged,
// and shortest round-trip numbers lose nothing), the model and the report as JSON text; the
// package's sectan.diagnosis turns them into DataFrames and dicts. Runs with the GIL released.
#include <sectan/diagnosis/diagnosis.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <nanobind/nanobind.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;
namespace dg = sectan::diagnosis;

namespace {

dg::nominal_model model_of(const std::string& json_text, const std::string& source) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(json_text);
    } catch (const nlohmann::json::parse_error& e) {
        throw sectan::input_error(source + ": invalid JSON (" + e.what() + ")");
    }
    return dg::parse_model(j, source);
}

/// run_diagnosis on CSV text and a model JSON; returns (report JSON, the printed summary).
std::pair<std::string, std::string> run(const std::string& csv, const std::string& source, const std::string& model_json,
                                        const std::string& model_source, const std::vector<std::string>& effects,
                                        const std::vector<std::string>& channels, unsigned jobs,
                                        const std::optional<std::string>& holdout_csv, nb::object progress,
                                        const std::optional<std::string>& html) {
    dg::channel_term_options terms;
    terms.channels = channels;
    dg::diagnosis_options opt;
    opt.registry = dg::catalogue_with_channels(terms);
    opt.effects = effects;
    for (const auto& id : opt.effects) (void)opt.registry.resolve(id); // unknown ids fail before any work
    opt.jobs = jobs;
    const auto model = model_of(model_json, model_source);
    if (!progress.is_none())
        opt.progress = [&progress](std::size_t done, std::size_t total) {
            nb::gil_scoped_acquire gil;
            progress(done, total);
        };
    nb::gil_scoped_release release;
    const auto data = dg::parse_trial_csv(csv, source);
    (void)dg::term_channels(data, terms); // unknown channels fail before any work
    if (holdout_csv) opt.holdout = dg::parse_trial_csv(*holdout_csv, source + " (holdout)");
    const auto result = dg::run_diagnosis(model, data, opt);
    if (html) dg::write_html_report(*html, result, {.title = "sectan.diagnosis: " + source});
    std::ostringstream summary;
    dg::print_summary(result, summary);
    return {dg::to_json(result).dump(), summary.str()};
}

/// sectan-synth: writes the trial CSV (exactly as the tool does) to `path`; returns the model JSON.
std::string synth(const std::string& path, const std::vector<std::pair<std::string, std::map<std::string, double>>>& effects,
                  const std::optional<std::string>& model_json, unsigned long long seed, int runs, std::size_t samples,
                  std::optional<double> dt, std::optional<double> jitter, std::optional<double> noise_white,
                  std::optional<double> noise_ar1, std::optional<double> ar1_time, std::optional<double> wind) {
    dg::synth_config cfg;
    if (model_json) cfg.ship = model_of(*model_json, "model");
    for (const auto& [id, params] : effects) cfg.effects.push_back({id, params});
    cfg.seed = seed;
    cfg.runs = runs;
    cfg.samples = samples;
    if (dt) cfg.dt = *dt;
    if (jitter) cfg.dt_jitter = *jitter;
    if (noise_white) cfg.noise_white = *noise_white;
    if (noise_ar1) cfg.noise_ar1 = *noise_ar1;
    if (ar1_time) cfg.ar1_time = *ar1_time;
    if (wind) cfg.wind_speed = *wind;
    if (runs < 1) throw sectan::invalid_argument("synth: runs must be >= 1");
    if (samples < dg::min_run_samples) throw sectan::invalid_argument("synth: samples must be >= 10");
    nb::gil_scoped_release release;
    const auto result = dg::synthesize(cfg);
    dg::write_trial_csv(result.data, path);
    return dg::to_json(cfg.ship).dump();
}

} // namespace

NB_MODULE(_diagnosis, m) {
    m.doc() = "sectan diagnosis (C++): run_diagnosis and the blind-test generator; use sectan.diagnosis";
    // The core's exception types (sectan._core registers them): the same classes here.
    nb::module_::import_("sectan._core");
    m.def("run", &run, "csv"_a, "source"_a, "model_json"_a, "model_source"_a, "effects"_a, "channels"_a, "jobs"_a,
          "holdout_csv"_a = nb::none(), "progress"_a = nb::none(), "html"_a = nb::none());
    m.def("synth", &synth, "path"_a, "effects"_a, "model_json"_a = nb::none(), "seed"_a = 1ull, "runs"_a = 4,
          "samples"_a = std::size_t(3600), "dt"_a = nb::none(), "jitter"_a = nb::none(), "noise_white"_a = nb::none(),
          "noise_ar1"_a = nb::none(), "ar1_time"_a = nb::none(), "wind"_a = nb::none());
    m.def("catalogue", [] {
        std::vector<std::string> ids;
        const auto registry = dg::catalogue(); // a local: fixed() refers into it
        for (const auto& e : registry.fixed()) ids.push_back(e->id());
        return ids;
    }, "the ids of the catalogue's effects");
}
