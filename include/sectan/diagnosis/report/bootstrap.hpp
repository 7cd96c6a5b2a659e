// sectan::diagnosis: the bootstrap in the reports: the JSON report's `bootstrap` key, the CLI
// summary's lines and the HTML section (json.hpp, summary.hpp and html.hpp call these once each).
#pragma once

#include <sectan/diagnosis/pipeline/bootstrap.hpp>
#include <sectan/diagnosis/report/units.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>
#include <sstream>
#include <string>

namespace sectan::diagnosis {

/// The report's `bootstrap` object (docs/diagnosis.md, "Bootstrap"); NaN is written as null.
[[nodiscard]] inline nlohmann::json bootstrap_json(const bootstrap_result& b) {
    auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
    nlohmann::json params = nlohmann::json::array();
    for (const auto& p : b.params)
        params.push_back({{"key", p.key}, {"estimate", num(p.estimate)}, {"formal_stderr", num(p.formal_stderr)},
                          {"stderr", num(p.stderr_boot)}, {"lo", num(p.lo)}, {"hi", num(p.hi)},
                          {"formal_trusted", p.formal_trusted}});
    nlohmann::json draws = nlohmann::json::array();
    for (const auto& d : b.draws) {
        nlohmann::json x = nlohmann::json::array();
        for (double v : d) x.push_back(num(v));
        draws.push_back(d.empty() ? nlohmann::json(nullptr) : x);
    }
    return {{"effects", b.effects},
            {"method", b.method},
            {"resamples", b.resamples},
            {"usable", b.usable},
            {"seed", b.seed},
            {"level", b.level},
            {"tail", num(b.tail)},
            {"units", b.units},
            {"block_length", b.method == "blocks" ? nlohmann::json(b.block_length) : nlohmann::json(nullptr)},
            {"params", params},
            {"shrink", {{"estimate", num(b.shrink)}, {"lo", num(b.shrink_lo)}, {"hi", num(b.shrink_hi)}}},
            {"warnings", b.warnings},
            {"draws", draws}};
}

/// The CLI summary's bootstrap lines.
inline void print_bootstrap(const bootstrap_result& b, std::ostream& out) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "bootstrap (%s, %zu of %zu resamples refitted, seed %llu): %.0f%% expanded percentile intervals\n",
                  b.method == "runs" ? "whole runs" : "moving blocks", b.usable, b.resamples,
                  static_cast<unsigned long long>(b.seed), 100 * b.level);
    out << buf;
    for (const auto& p : b.params) {
        std::snprintf(buf, sizeof buf, "  %-28s %.4g  [%.4g, %.4g]  bootstrap stderr %.3g, formal %.3g\n", p.key.c_str(),
                      p.estimate, p.lo, p.hi, p.stderr_boot, p.formal_stderr);
        out << buf;
    }
    if (std::isfinite(b.shrink_lo)) {
        std::snprintf(buf, sizeof buf, "  %-28s %.3f  [%.3f, %.3f]\n", "held-out shrink", b.shrink, b.shrink_lo, b.shrink_hi);
        out << buf;
    }
    for (const auto& w : b.warnings) out << "warning: " << w << '\n';
}

/// The HTML section; `escape` and `fmt` are html.hpp's (text escaping, printf of one number).
template <class Escape, class Fmt>
[[nodiscard]] std::string bootstrap_html(const bootstrap_result& b, const std::map<std::string, std::string>& units,
                                         Escape escape, Fmt fmt) {
    std::ostringstream h;
    std::string ids;
    for (const auto& e : b.effects) ids += (ids.empty() ? "" : " + ") + e;
    h << "<h2>Bootstrap</h2>\n<p class='small'><code>" << escape(ids) << "</code>: "
      << (b.method == "runs" ? "whole runs resampled with replacement"
                             : "the residual resampled in moving blocks of " + std::to_string(b.block_length) + " samples")
      << ", refitted from the full fit; " << b.usable << " of " << b.resamples << " resamples refitted, seed " << b.seed
      << ". " << fmt("%.0f", 100 * b.level) << "% intervals (expanded percentile: the " << fmt("%.3g", 100 * b.tail)
      << "% and " << fmt("%.4g", 100 - 100 * b.tail) << "% points of the refits) beside the formal (Ceres) standard errors.</p>\n";
    for (const auto& w : b.warnings) h << "<div class='warn'><b>Uncertainty:</b> " << escape(w) << "</div>\n";
    h << "<table><tr><th class='l'>parameter</th><th>estimate</th><th>formal stderr</th><th>bootstrap stderr</th>"
         "<th>interval</th><th class='l'>formal errors</th></tr>\n";
    for (const auto& p : b.params) {
        const auto u = parameter_unit(p.key, units);
        h << "<tr><td class='l'>" << escape(p.key) << (u.empty() || u == "-" ? "" : " (" + escape(u) + ")") << "</td><td>"
          << fmt("%.4g", p.estimate) << "</td><td>" << fmt("%.3g", p.formal_stderr) << "</td><td>"
          << fmt("%.3g", p.stderr_boot) << "</td><td>" << fmt("%.4g", p.lo) << " &ndash; " << fmt("%.4g", p.hi)
          << "</td><td class='l'>" << (p.formal_trusted ? "agree" : "<span class='flag'>not to be trusted</span>")
          << "</td></tr>\n";
    }
    if (std::isfinite(b.shrink_lo))
        h << "<tr><td class='l'>held-out shrink</td><td>" << fmt("%.3f", b.shrink) << "</td><td></td><td></td><td>"
          << fmt("%.3f", b.shrink_lo) << " &ndash; " << fmt("%.3f", b.shrink_hi) << "</td><td></td></tr>\n";
    h << "</table>\n";
    return h.str();
}

} // namespace sectan::diagnosis
