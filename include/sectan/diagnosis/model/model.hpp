// sectan::diagnosis: the nominal model `mass*u' + d*u^l = thrust_factor*thrust(t)` and its JSON file.
#pragma once

#include <sectan/error.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace sectan::diagnosis {

struct nominal_model {
    double mass = 0;          ///< kg, including added mass
    double d = 0;             ///< resistance coefficient
    double l = 0;             ///< resistance exponent
    double thrust_factor = 1; ///< thrust multiplier
    // Optional ship dimensions, for the nondimensional MMG form (model/maneuvering.hpp); NaN: not given.
    double lpp = std::numeric_limits<double>::quiet_NaN();   ///< m, length between perpendiculars
    double draft = std::numeric_limits<double>::quiet_NaN(); ///< m
    double rho = std::numeric_limits<double>::quiet_NaN();   ///< kg/m^3, water density
};

/// Validates and converts a parsed model document; `source` names the file in messages.
[[nodiscard]] inline nominal_model parse_model(const nlohmann::json& j, const std::string& source) {
    if (!j.is_object()) throw sectan::input_error(source + ": model must be a JSON object");
    auto field = [&](const char* name) {
        if (!j.contains(name))
            throw sectan::input_error(source + ": missing field '" + name + "'");
        const auto& v = j.at(name);
        if (!v.is_number())
            throw sectan::input_error(source + ": field '" + name + "' must be a number, got " + v.dump());
        const double x = v.get<double>();
        if (!std::isfinite(x))
            throw sectan::input_error(source + ": field '" + name + "' must be finite");
        return x;
    };
    nominal_model m;
    m.mass = field("mass");
    m.d = field("d");
    m.l = field("l");
    m.thrust_factor = field("thrust_factor");
    if (m.mass <= 0)
        throw sectan::input_error(sectan::message(source, ": mass = ", m.mass, " must be positive"));
    if (m.d <= 0)
        throw sectan::input_error(sectan::message(source, ": d = ", m.d, " must be positive"));
    if (m.l <= 0)
        throw sectan::input_error(sectan::message(source, ": l = ", m.l, " must be positive"));
    if (m.thrust_factor <= 0)
        throw sectan::input_error(
            sectan::message(source, ": thrust_factor = ", m.thrust_factor, " must be positive"));
    const std::pair<const char*, double*> dims[] = {{"lpp", &m.lpp}, {"draft", &m.draft}, {"rho", &m.rho}};
    for (auto [name, x] : dims) {
        if (!j.contains(name)) continue;
        *x = field(name);
        if (*x <= 0) throw sectan::input_error(sectan::message(source, ": ", name, " = ", *x, " must be positive"));
    }
    return m;
}

namespace detail {

/// Parses a JSON file. A key given twice in one object is an error (nlohmann would keep the
/// last one silently): a parser callback tracks the keys of each open object.
[[nodiscard]] inline nlohmann::json read_json_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw sectan::input_error(path + ": cannot open file");
    std::vector<std::set<std::string>> open_objects;
    std::string duplicate;
    auto track = [&](int, nlohmann::json::parse_event_t ev, nlohmann::json& parsed) {
        using ev_t = nlohmann::json::parse_event_t;
        if (ev == ev_t::object_start) open_objects.emplace_back();
        else if (ev == ev_t::object_end && !open_objects.empty()) open_objects.pop_back();
        else if (ev == ev_t::key && !open_objects.empty()) {
            const auto key = parsed.get<std::string>();
            if (!open_objects.back().insert(key).second && duplicate.empty()) duplicate = key;
        }
        return true;
    };
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(in, track);
    } catch (const nlohmann::json::parse_error& e) {
        throw sectan::input_error(path + ": invalid JSON (" + e.what() + ")");
    }
    if (!duplicate.empty())
        throw sectan::input_error(path + ": key '" + duplicate + "' appears twice in one object; give each field once");
    return j;
}

} // namespace detail

/// Reads and validates a model file (a key given twice in one object is an error).
[[nodiscard]] inline nominal_model read_model(const std::string& path) { return parse_model(detail::read_json_file(path), path); }

[[nodiscard]] inline nlohmann::json to_json(const nominal_model& m) {
    nlohmann::json j = {{"mass", m.mass}, {"d", m.d}, {"l", m.l}, {"thrust_factor", m.thrust_factor}};
    const std::pair<const char*, double> dims[] = {{"lpp", m.lpp}, {"draft", m.draft}, {"rho", m.rho}};
    for (auto [name, x] : dims)
        if (std::isfinite(x)) j[name] = x;
    return j;
}

} // namespace sectan::diagnosis
