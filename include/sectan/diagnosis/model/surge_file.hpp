// sectan::diagnosis: the recalibrated surge model as a file, schema "sectan.surge_model/1"
// (`sectan-diagnose --model-out`): the nominal model plus effects with fitted parameters and
// standard errors, the columns a simulation needs as inputs, and what the diagnosis said.
//
//   {"schema": "sectan.surge_model/1",
//    "nominal": {"mass": 2e6, "d": 8e3, "l": 2, "thrust_factor": 0.8},
//    "effects": [{"id": "engine_lag", "params": {"tau": {"value": 14.94, "stderr": 0.06}}}],
//    "inputs": ["thrust"], "speed": "speed", "noise_sigma": 0.05, ...}
//
// Effects are the catalogue's (model/effects.hpp) and `force:...` channel terms, resolved by id,
// so the file means exactly what the diagnosis fitted. model/resimulate.hpp brackets it with
// sectan::ship::surge_model and the stepper. Every defect of a file is an input_error naming
// the file and the field (`m.json: field 'effects[0].params.tau.value' must be a number, got
// "x"`).
#pragma once

#include <sectan/diagnosis/data/derive.hpp>
#include <sectan/diagnosis/model/channels.hpp>
#include <sectan/diagnosis/model/effects.hpp>
#include <sectan/diagnosis/model/model.hpp>
#include <sectan/error.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace sectan::diagnosis {

inline constexpr const char* surge_model_schema = "sectan.surge_model/1";

/// One effect of the file with its parameters (in effect->param_names() order).
struct fitted_effect {
    effect_ptr effect;
    std::vector<double> value;
    std::vector<double> stderr_value; ///< NaN where not known (`null` in the file)
};

/// A loaded "sectan.surge_model/1" file.
struct surge_model_file {
    nominal_model nominal;
    std::vector<fitted_effect> effects;
    std::vector<std::string> inputs;    ///< columns read at each sample: thrust, heading, wind, channels
    std::string speed = "speed";        ///< the measured column the model was fitted to
    std::vector<std::string> derived;   ///< the --derive expressions the inputs came from
    double noise_sigma = std::numeric_limits<double>::quiet_NaN(); ///< m/s, of the fitted data
    nlohmann::json verdict;             ///< what the diagnosis said (status, shrink, ...), as written
    std::string source;                 ///< the data file diagnosed
    std::string path;                   ///< the file this was loaded from (messages); not written
};

/// The measured columns an effect reads (besides the simulated speed).
[[nodiscard]] inline std::vector<std::string> effect_columns(const effect& e) {
    if (const auto* c = dynamic_cast<const effects::channel_force*>(&e)) {
        std::vector<std::string> out;
        for (const auto& f : c->term().factors)
            if (!f.is_speed() && std::find(out.begin(), out.end(), f.name) == out.end()) out.push_back(f.name);
        return out;
    }
    if (e.id() == "current") return {"heading"};
    if (e.id() == "wind_drag") return {"wind"};
    return {};
}

/// The inputs a file must list for these effects: thrust, then each effect's columns.
[[nodiscard]] inline std::vector<std::string> needed_inputs(const std::vector<effect_ptr>& effs) {
    std::vector<std::string> out{"thrust"};
    for (const auto& e : effs)
        for (auto& c : effect_columns(*e))
            if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(std::move(c));
    return out;
}

[[nodiscard]] inline nlohmann::json to_json(const surge_model_file& m) {
    nlohmann::json effs = nlohmann::json::array();
    for (const auto& f : m.effects) {
        nlohmann::json params = nlohmann::json::object();
        const auto names = f.effect->param_names();
        for (std::size_t q = 0; q < names.size(); ++q) {
            const double se = q < f.stderr_value.size() ? f.stderr_value[q] : std::nan("");
            params[names[q]] = {{"value", f.value[q]}, {"stderr", std::isfinite(se) ? nlohmann::json(se) : nlohmann::json()}};
        }
        effs.push_back({{"id", f.effect->id()}, {"params", params}});
    }
    nlohmann::json j = {{"schema", surge_model_schema}, {"nominal", to_json(m.nominal)}, {"effects", effs},
                        {"inputs", m.inputs}, {"speed", m.speed}, {"derived", m.derived},
                        {"noise_sigma", std::isfinite(m.noise_sigma) ? nlohmann::json(m.noise_sigma) : nlohmann::json()},
                        {"source", m.source}};
    if (!m.verdict.is_null()) j["verdict"] = m.verdict;
    return j;
}

namespace detail {

struct file_fields {
    const std::string& source;
    [[noreturn]] void fail(const std::string& what) const { throw sectan::input_error(source + ": " + what); }
    const nlohmann::json& need(const nlohmann::json& obj, const std::string& key, const std::string& path) const {
        if (!obj.contains(key)) fail("missing field '" + path + "'");
        return obj.at(key);
    }
    void type(const nlohmann::json& v, bool ok, const std::string& path, const char* what) const {
        if (!ok) fail("field '" + path + "' must be " + what + ", got " + v.dump());
    }
    double number(const nlohmann::json& v, const std::string& path, bool null_ok = false) const {
        if (null_ok && v.is_null()) return std::numeric_limits<double>::quiet_NaN();
        type(v, v.is_number(), path, null_ok ? "a number or null" : "a number");
        return v.get<double>();
    }
    std::vector<std::string> strings(const nlohmann::json& v, const std::string& path) const {
        type(v, v.is_array(), path, "an array of strings");
        std::vector<std::string> out;
        for (std::size_t i = 0; i < v.size(); ++i) {
            type(v[i], v[i].is_string(), path + "[" + std::to_string(i) + "]", "a string");
            out.push_back(v[i].get<std::string>());
        }
        return out;
    }
};

} // namespace detail

/// Validates and converts a parsed "sectan.surge_model/1" document; `source` names the file.
[[nodiscard]] inline surge_model_file parse_surge_model(const nlohmann::json& j, const std::string& source,
                                                        const effect_registry& registry = catalogue_with_channels()) {
    const detail::file_fields f{source};
    if (!j.is_object()) f.fail("a surge model file must be a JSON object");
    const auto& schema = f.need(j, "schema", "schema");
    f.type(schema, schema.is_string(), "schema", "a string");
    if (schema.get<std::string>() != surge_model_schema)
        f.fail("schema '" + schema.get<std::string>() + "' is not " + surge_model_schema);
    surge_model_file m;
    const auto& nominal = f.need(j, "nominal", "nominal");
    f.type(nominal, nominal.is_object(), "nominal", "an object");
    m.nominal = parse_model(nominal, source + ": nominal");
    const auto& effs = f.need(j, "effects", "effects");
    f.type(effs, effs.is_array(), "effects", "an array");
    for (std::size_t i = 0; i < effs.size(); ++i) {
        const std::string at = "effects[" + std::to_string(i) + "]";
        const auto& e = effs[i];
        f.type(e, e.is_object(), at, "an object");
        const auto& id = f.need(e, "id", at + ".id");
        f.type(id, id.is_string(), at + ".id", "a string");
        fitted_effect fe;
        try {
            fe.effect = registry.resolve(id.get<std::string>());
        } catch (const sectan::input_error& ex) {
            f.fail(at + ".id: " + ex.what());
        }
        for (const auto& other : m.effects)
            if (other.effect->id() == fe.effect->id()) f.fail(at + ".id: effect '" + fe.effect->id() + "' is listed twice");
        const auto& params = f.need(e, "params", at + ".params");
        f.type(params, params.is_object(), at + ".params", "an object");
        const auto names = fe.effect->param_names();
        for (auto it = params.begin(); it != params.end(); ++it)
            if (std::find(names.begin(), names.end(), it.key()) == names.end()) {
                f.fail(at + ".params: '" + it.key() + "' is not a parameter of " + fe.effect->id() + " (parameters: " +
                       sectan::join_names(names) + ")");
            }
        for (const auto& n : names) {
            const std::string pat = at + ".params." + n;
            const auto& p = f.need(params, n, pat);
            f.type(p, p.is_object(), pat, "an object {\"value\": ..., \"stderr\": ...}");
            const double v = f.number(f.need(p, "value", pat + ".value"), pat + ".value");
            if (!std::isfinite(v)) f.fail("field '" + pat + ".value' must be finite");
            const auto lo = fe.effect->lower_bounds()[fe.value.size()], hi = fe.effect->upper_bounds()[fe.value.size()];
            if ((!std::isnan(lo) && v < lo) || (!std::isnan(hi) && v > hi))
                f.fail(sectan::message("field '", pat, ".value' = ", v, " is outside the bounds of ", fe.effect->id(), " (",
                                       std::isnan(lo) ? "-inf" : sectan::message(lo), ", ",
                                       std::isnan(hi) ? "inf" : sectan::message(hi), ")"));
            fe.value.push_back(v);
            fe.stderr_value.push_back(p.contains("stderr") ? f.number(p.at("stderr"), pat + ".stderr", true)
                                                           : std::numeric_limits<double>::quiet_NaN());
        }
        m.effects.push_back(std::move(fe));
    }
    m.inputs = f.strings(f.need(j, "inputs", "inputs"), "inputs");
    std::vector<effect_ptr> used;
    for (const auto& fe : m.effects) used.push_back(fe.effect);
    for (const auto& c : needed_inputs(used))
        if (std::find(m.inputs.begin(), m.inputs.end(), c) == m.inputs.end())
            f.fail("field 'inputs' does not list '" + c + "', which " +
                   (c == "thrust" ? std::string("the surge model") : "an effect") + " reads");
    if (j.contains("speed")) {
        const auto& s = j.at("speed");
        f.type(s, s.is_string(), "speed", "a string");
        m.speed = s.get<std::string>();
    }
    if (j.contains("derived")) m.derived = f.strings(j.at("derived"), "derived");
    if (j.contains("noise_sigma")) m.noise_sigma = f.number(j.at("noise_sigma"), "noise_sigma", true);
    if (j.contains("verdict")) {
        f.type(j.at("verdict"), j.at("verdict").is_object(), "verdict", "an object");
        m.verdict = j.at("verdict");
    }
    if (j.contains("source")) {
        f.type(j.at("source"), j.at("source").is_string(), "source", "a string");
        m.source = j.at("source").get<std::string>();
    }
    return m;
}

/// Trial data as the model saw it: the file's `derived` columns computed and its `speed` column
/// made the speed (data/derive.hpp), so every input the file names is there.
[[nodiscard]] inline trial_data with_model_columns(trial_data data, const surge_model_file& m) {
    std::vector<derived_column> cols;
    for (const auto& d : m.derived) cols.push_back(parse_derive(d));
    derive_columns(data, cols);
    select_speed(data, m.speed);
    return data;
}

/// Reads a "sectan.surge_model/1" file (a key given twice in one object is an error).
[[nodiscard]] inline surge_model_file load_surge_model(const std::string& path,
                                                       const effect_registry& registry = catalogue_with_channels()) {
    auto m = parse_surge_model(detail::read_json_file(path), path, registry);
    m.path = path;
    return m;
}

} // namespace sectan::diagnosis
