// sectan::diagnosis: the `maneuvering` family in the reports: every ranked candidate with a
// maneuvering effect, its coefficients in N per unit and in the MMG nondimensional form
// (model/maneuvering.hpp), as the JSON key "maneuvering", an HTML section and summary lines.
#pragma once

#include <sectan/diagnosis/model/maneuvering.hpp>
#include <sectan/diagnosis/model/priors.hpp>
#include <sectan/diagnosis/pipeline/run.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace sectan::diagnosis {

/// One candidate's maneuvering effect, converted.
struct maneuvering_fit {
    std::vector<std::string> ids; ///< the candidate's effects
    const effects::maneuvering* family = nullptr;
    double u_ref = 0;
    std::vector<maneuvering_coefficient> coefficients;
};

[[nodiscard]] inline std::vector<maneuvering_fit> maneuvering_fits(const diagnosis_result& r) {
    std::vector<maneuvering_fit> out;
    for (const auto& c : r.findings.candidates) {
        if (!c.usable) continue;
        std::size_t off = 0;
        for (const auto& e : c.spec.effects) {
            const auto* m = dynamic_cast<const effects::maneuvering*>(&underlying(*e));
            if (m) {
                maneuvering_fit f{c.spec.ids(), m, reference_speed(r.data, m->columns()), {}};
                const auto b = std::ptrdiff_t(off), n = std::ptrdiff_t(e->size());
                f.coefficients = nondimensional({c.params.begin() + b, c.params.begin() + b + n},
                                                {c.stderr_params.begin() + b, c.stderr_params.begin() + b + n},
                                                dimensions_of(r.findings.model), f.u_ref);
                out.push_back(std::move(f));
            }
            off += e->size();
        }
    }
    return out;
}

/// The report's "maneuvering" key (null when no candidate has the family).
[[nodiscard]] inline nlohmann::json maneuvering_json(const diagnosis_result& r) {
    const auto fits = maneuvering_fits(r);
    if (fits.empty()) return nullptr;
    auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
    const auto s = dimensions_of(r.findings.model);
    nlohmann::json j = {{"lpp", num(s.lpp)}, {"draft", num(s.draft)}, {"rho", num(s.rho)},
                        {"normalisation", "X' = X / (1/2 rho lpp draft U^2), v' = v/U, r' = r lpp/U: "
                                          "X'_vv = X_vv/q, X'_vr = X_vr/(q lpp), X'_rr = X_rr/(q lpp^2), "
                                          "X'_dd = X_dd/(q U_ref^2), X'_vvvv = X_vvvv U_ref^2/q, q = 1/2 rho lpp draft"},
                        {"U_ref", "mean over the samples of sqrt(speed^2 + v^2)"},
                        {"candidates", nlohmann::json::array()}};
    for (const auto& f : fits) {
        nlohmann::json co = nlohmann::json::object();
        for (const auto& c : f.coefficients)
            co[c.name] = {{"value", num(c.value)}, {"stderr", num(c.stderr_value)}, {"unit", c.unit},
                          {"nondim", num(c.nondim)}, {"nondim_stderr", num(c.nondim_stderr)}};
        const auto& cols = f.family->columns();
        j["candidates"].push_back({{"effects", f.ids}, {"family", f.family->id()},
                                   {"columns", {{"v", cols.v}, {"r", cols.r}, {"delta", cols.delta}}},
                                   {"U_ref", num(f.u_ref)}, {"coefficients", co}});
    }
    return j;
}

namespace detail {
inline std::string mmg_fmt(double x) {
    if (!std::isfinite(x)) return "-";
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", x);
    return b;
}
} // namespace detail

/// Summary lines (nothing when no candidate has the family).
inline void print_maneuvering(const diagnosis_result& r, std::ostream& out) {
    for (const auto& f : maneuvering_fits(r)) {
        std::string ids;
        for (const auto& e : f.ids) ids += (ids.empty() ? "" : "+") + e;
        out << "maneuvering in " << ids << " (U_ref " << detail::mmg_fmt(f.u_ref) << " m/s):";
        for (const auto& c : f.coefficients)
            out << ' ' << c.name << '=' << detail::mmg_fmt(c.value) << "+-" << detail::mmg_fmt(c.stderr_value) << ' '
                << c.unit << " (X'=" << detail::mmg_fmt(c.nondim) << "+-" << detail::mmg_fmt(c.nondim_stderr) << ')';
        out << '\n';
    }
}

/// The HTML section (empty when no candidate has the family); `escape` is the page's HTML escape.
[[nodiscard]] inline std::string maneuvering_html(const diagnosis_result& r, std::string (*escape)(const std::string&)) {
    const auto fits = maneuvering_fits(r);
    if (fits.empty()) return {};
    std::ostringstream h;
    h << "<h2>MMG surge coefficients (maneuvering family)</h2>\n<p class='small'>X' = X / (&frac12; &rho; L d U&sup2;), "
         "v' = v/U, r' = r L/U; X'<sub>dd</sub>, X'<sub>vvvv</sub> at U = U<sub>ref</sub> (mean resultant speed). "
         "Without lpp, draft, rho in the model file only N per unit is shown.</p>\n";
    for (const auto& f : fits) {
        std::string ids;
        for (const auto& e : f.ids) ids += (ids.empty() ? "" : "+") + e;
        h << "<p><code>" << escape(ids) << "</code>, U<sub>ref</sub> = " << detail::mmg_fmt(f.u_ref) << " m/s</p>\n"
          << "<table><tr><th class='l'>term</th><th>value</th><th>&plusmn;</th><th class='l'>unit</th><th>X'</th>"
             "<th>&plusmn;</th></tr>\n";
        for (const auto& c : f.coefficients)
            h << "<tr><td class='l'>" << c.name << "</td><td>" << detail::mmg_fmt(c.value) << "</td><td>"
              << detail::mmg_fmt(c.stderr_value) << "</td><td class='l'>" << c.unit << "</td><td>"
              << detail::mmg_fmt(c.nondim) << "</td><td>" << detail::mmg_fmt(c.nondim_stderr) << "</td></tr>\n";
        h << "</table>\n";
    }
    return h.str();
}

} // namespace sectan::diagnosis
