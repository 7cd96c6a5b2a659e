// sectan::diagnosis: the nominal model `mass*u' + d*u^l = thrust_factor*thrust(t)` and its JSON file.
#pragma once

#include <sectan/error.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <string>

namespace sectan::diagnosis {

struct nominal_model {
    double mass = 0;          ///< kg, including added mass
    double d = 0;             ///< resistance coefficient
    double l = 0;             ///< resistance exponent
    double thrust_factor = 1; ///< thrust multiplier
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
        throw sectan::input_error(sectan::detail::message(source, ": mass = ", m.mass, " must be positive"));
    if (m.d <= 0)
        throw sectan::input_error(sectan::detail::message(source, ": d = ", m.d, " must be positive"));
    if (m.l <= 0)
        throw sectan::input_error(sectan::detail::message(source, ": l = ", m.l, " must be positive"));
    if (m.thrust_factor <= 0)
        throw sectan::input_error(
            sectan::detail::message(source, ": thrust_factor = ", m.thrust_factor, " must be positive"));
    return m;
}

[[nodiscard]] inline nominal_model read_model(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw sectan::input_error(path + ": cannot open file");
    nlohmann::json j;
    try {
        in >> j;
    } catch (const nlohmann::json::parse_error& e) {
        throw sectan::input_error(path + ": invalid JSON (" + e.what() + ")");
    }
    return parse_model(j, path);
}

[[nodiscard]] inline nlohmann::json to_json(const nominal_model& m) {
    return {{"mass", m.mass}, {"d", m.d}, {"l", m.l}, {"thrust_factor", m.thrust_factor}};
}

} // namespace sectan::diagnosis
