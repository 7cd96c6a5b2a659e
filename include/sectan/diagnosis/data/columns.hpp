// sectan::diagnosis: named columns of the trial data (a channel, `heading`, `wind`, `thrust`),
// looked up the same way by the channel terms, the --channels check and the examples.
#pragma once

#include <sectan/diagnosis/data/csv.hpp>

#include <string>
#include <vector>

namespace sectan::diagnosis {

/// The measured column `name` of a run (a channel, heading, wind or thrust), or nullptr.
[[nodiscard]] inline const std::vector<double>* find_column(const run_data& run, const std::string& name) {
    if (auto it = run.channels.find(name); it != run.channels.end()) return &it->second;
    if (name == "heading" && !run.heading.empty()) return &run.heading;
    if (name == "wind" && !run.wind.empty()) return &run.wind;
    if (name == "thrust") return &run.thrust;
    return nullptr;
}

/// True when the column takes one value on every sample of every run (e.g. a fixed rpm).
[[nodiscard]] inline bool constant_column(const trial_data& data, const std::string& name) {
    bool first = true;
    double v0 = 0;
    for (const auto& r : data.runs)
        if (const auto* c = find_column(r, name))
            for (double x : *c) {
                if (first) {
                    v0 = x;
                    first = false;
                } else if (x != v0) return false;
            }
    return true;
}

} // namespace sectan::diagnosis
