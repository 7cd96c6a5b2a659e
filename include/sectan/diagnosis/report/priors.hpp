// sectan::diagnosis: the priors in the reports: each prior, and per ranked candidate each
// parameter with a prior, "fixed", "at_lower"/"at_upper" (the fit ended on the prior's bound,
// also flagged "at_bound" in the candidate) or "inside"; the JSON key "priors", an HTML section
// and summary lines for the bound hits.
#pragma once

#include <sectan/diagnosis/model/priors.hpp>
#include <sectan/diagnosis/pipeline/run.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct prior_hit {
    std::vector<std::string> ids;
    std::string key, status; ///< fixed, at_lower, at_upper, inside
    double value = NAN;
};

/// Same tolerance as plausibility_flags' "at_bound".
[[nodiscard]] inline std::vector<prior_hit> prior_hits(const diagnosis_result& r) {
    std::vector<prior_hit> out;
    if (!r.priors) return out;
    auto at = [](double x, double b) { return !std::isnan(b) && std::abs(x - b) <= 1e-6 * std::max(1.0, std::abs(b)); };
    for (const auto& c : r.findings.candidates) {
        if (!c.usable) continue;
        const auto keys = c.spec.keys();
        for (std::size_t q = 0; q < keys.size() && q < c.params.size(); ++q) {
            const auto* p = r.priors->find(keys[q]);
            if (!p) continue;
            const std::string s = p->fixed                  ? "fixed"
                                  : at(c.params[q], p->lower) ? "at_lower"
                                  : at(c.params[q], p->upper) ? "at_upper"
                                                              : "inside";
            out.push_back({c.spec.ids(), keys[q], s, c.params[q]});
        }
    }
    return out;
}

/// The report's "priors" key (null without priors).
[[nodiscard]] inline nlohmann::json priors_json(const diagnosis_result& r) {
    if (!r.priors) return nullptr;
    auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
    nlohmann::json e = nlohmann::json::object();
    for (const auto& p : r.priors->entries)
        e[p.key] = {{"lower", num(p.lower)}, {"upper", num(p.upper)}, {"sign", p.sign.empty() ? nlohmann::json() : nlohmann::json(p.sign)},
                    {"fixed", p.fixed ? nlohmann::json(*p.fixed) : nlohmann::json()}};
    nlohmann::json ps = nlohmann::json::array();
    for (const auto& h : prior_hits(r))
        ps.push_back({{"effects", h.ids}, {"key", h.key}, {"value", num(h.value)}, {"status", h.status}});
    return {{"source", r.priors->source}, {"entries", e}, {"parameters", ps}};
}

/// One line per fit that ended on a prior bound.
inline void print_prior_hits(const diagnosis_result& r, std::ostream& out) {
    for (const auto& h : prior_hits(r)) {
        if (h.status != "at_lower" && h.status != "at_upper") continue;
        std::string ids;
        for (const auto& e : h.ids) ids += (ids.empty() ? "" : "+") + e;
        out << "prior bound: " << ids << ": " << h.key << " = " << h.value << " sits on its prior "
            << (h.status == "at_lower" ? "lower" : "upper") << " bound (" << r.priors->source << ")\n";
    }
}

/// The HTML section (empty without priors).
[[nodiscard]] inline std::string priors_html(const diagnosis_result& r, std::string (*escape)(const std::string&)) {
    if (!r.priors) return {};
    std::ostringstream h;
    h << "<h2>Priors</h2>\n<p class='small'>From <code>" << escape(r.priors->source)
      << "</code>; a fit on a prior bound is flagged and not used by the verdict.</p>\n"
         "<table><tr><th class='l'>candidate</th><th class='l'>parameter</th><th>value</th><th class='l'>prior</th></tr>\n";
    for (const auto& x : prior_hits(r)) {
        std::string ids;
        for (const auto& e : x.ids) ids += (ids.empty() ? "" : "+") + e;
        std::ostringstream v;
        v << x.value;
        const bool hit = x.status == "at_lower" || x.status == "at_upper";
        h << "<tr><td class='l'><code>" << escape(ids) << "</code></td><td class='l'>" << escape(x.key) << "</td><td>"
          << v.str() << "</td><td class='l'>" << (hit ? "<span class='flag'>" : "") << x.status << (hit ? "</span>" : "")
          << "</td></tr>\n";
    }
    h << "</table>\n";
    return h.str();
}

} // namespace sectan::diagnosis
