// sectan::diagnosis: the unit of a fitted parameter, for the reports.
//
// Catalogue effects have fixed units; a channel term force:<f1>*<f2>... adds k*f1*f2 to the
// force, so k is in N per the product of its factors' units (force:v*delta.k in N/(m/s·rad)).
// Column units: speed and wind m/s, thrust N, heading deg; other channels from `channel_units`
// (name -> unit), else shown as [name].
#pragma once

#include <sectan/diagnosis/model/channels.hpp>

#include <map>
#include <string>

namespace sectan::diagnosis {

/// The unit of a column: the fixed ones, else channel_units, else "[name]".
[[nodiscard]] inline std::string column_unit(const std::string& name,
                                             const std::map<std::string, std::string>& channel_units = {}) {
    if (name == "speed" || name == "wind") return "m/s";
    if (name == "thrust") return "N";
    if (name == "heading") return "deg";
    if (auto it = channel_units.find(name); it != channel_units.end()) return it->second;
    return "[" + name + "]";
}

/// The unit of parameter `key` ("<effect id>.<name>"), "-" when dimensionless, "" when unknown.
[[nodiscard]] inline std::string parameter_unit(const std::string& key,
                                                const std::map<std::string, std::string>& channel_units = {}) {
    static const std::map<std::string, std::string> fixed{
        {"current.c", "m/s"},         {"sensor_bias.b", "m/s"},     {"added_mass.k", "-"},
        {"resistance_scale.s", "-"},  {"exponent_shift.dl", "-"},   {"linear_damping.c1", "N/(m/s)"},
        {"constant_resistance.r0", "N"}, {"wind_drag.k", "N/(m/s)^2"}, {"engine_lag.tau", "s"},
        {"thrust_scale.eta", "-"},    {"time_delay.tau", "s"}};
    if (auto it = fixed.find(key); it != fixed.end()) return it->second;
    const auto dot = key.rfind('.');
    if (dot == std::string::npos || !is_channel_term_id(key.substr(0, dot))) return "";
    const auto term = parse_channel_term(key.substr(0, dot));
    std::string den;
    for (const auto& f : term.factors) {
        std::string u = column_unit(f.name, channel_units);
        if (!f.abs && f.power > 1) u = (u.find('/') != std::string::npos ? "(" + u + ")" : u) + "^" + std::to_string(f.power);
        den += (den.empty() ? "" : "·") + u;
    }
    return term.factors.size() == 1 && den.find('/') == std::string::npos ? "N/" + den : "N/(" + den + ")";
}

} // namespace sectan::diagnosis
