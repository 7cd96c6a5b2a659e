// sectan::diagnosis: the structure path (pipeline/select.hpp) in the reports: the JSON key
// "structure_path", the summary's text table and the HTML figure (held-out RMS +- SE against the
// number of terms, the chosen model marked).
#pragma once

#include <sectan/diagnosis/pipeline/diagnose.hpp>
#include <sectan/diagnosis/report/gnuplot.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <string>

namespace sectan::diagnosis {

namespace detail {
inline nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
} // namespace detail

/// The report's "structure_path" object: the rule, the fit bound and one entry per step.
[[nodiscard]] inline nlohmann::json structure_json(const structure_path& p, const diagnose_options& opt) {
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& s : p.steps) {
        const auto& c = s.model;
        nlohmann::json params = nlohmann::json::object();
        const auto keys = c.spec.keys();
        for (std::size_t q = 0; q < keys.size() && q < c.params.size(); ++q) params[keys[q]] = detail::finite_or_null(c.params[q]);
        steps.push_back({{"terms", c.spec.ids()},
                         {"n_terms", c.spec.effects.size()},
                         {"n_params", c.spec.size()},
                         {"params", params},
                         {"heldout_rms", detail::finite_or_null(c.heldout_rms)},
                         {"heldout_rms_se", detail::finite_or_null(s.heldout_se)},
                         {"shrink", detail::finite_or_null(c.shrink)},
                         {"bic", detail::finite_or_null(c.bic)},
                         {"admissible", s.admissible},
                         {"rejection", s.admissible ? nlohmann::json(nullptr) : nlohmann::json(s.rejection)},
                         {"replaced_by_backward_check", s.backward},
                         {"chosen", s.chosen}});
    }
    return {{"max_terms", opt.max_terms},
            {"rule", "one standard error: the admissible step with the fewest terms whose held-out RMS is within one "
                     "standard error of the lowest admissible held-out RMS"},
            {"threshold_rms", detail::finite_or_null(p.chosen_step() ? p.threshold : NAN)},
            {"chosen", p.chosen_step() ? nlohmann::json(p.chosen) : nlohmann::json(nullptr)},
            {"fits", p.fits},
            {"max_fits", p.max_fits},
            {"steps", steps}};
}

/// The summary's table of the path.
inline void print_structure(const structure_path& p, std::ostream& out) {
    if (p.steps.empty()) return;
    char buf[256];
    out << "structure path (held-out RMS +- SE; chosen: fewest terms within one SE of the best admissible):\n";
    for (std::size_t i = 0; i < p.steps.size(); ++i) {
        const auto& s = p.steps[i];
        std::snprintf(buf, sizeof buf, "  %zu %-44s %10.4g +- %-9.2g %12.1f  %s%s\n", i + 1,
                      detail::spec_key(s.model.spec).c_str(), s.model.heldout_rms, s.heldout_se, s.model.bic,
                      s.chosen ? "chosen" : s.admissible ? "admissible" : ("not admissible: " + s.rejection).c_str(),
                      s.backward ? " (backward check)" : "");
        out << buf;
    }
}

/// The HTML figure: held-out RMS +- SE against the number of terms, the chosen step ringed.
[[nodiscard]] inline gnuplot_figure structure_figure(const structure_path& p) {
    std::ostringstream b;
    b.precision(8);
    for (std::size_t i = 0; i < p.steps.size(); ++i) {
        const auto& s = p.steps[i];
        b << i + 1 << ' ' << s.model.heldout_rms << ' ' << s.heldout_se << ' ' << (s.admissible ? 1 : 0) << ' '
          << (s.chosen ? 1 : 0) << ' ' << detail::spec_key(s.model.spec) << '\n'; // ids have no blanks
    }
    gnuplot_figure f{.width = 1000, .height = 380, .script = {}, .data = {{"path.dat", b.str()}}};
    std::ostringstream s;
    s.precision(8);
    s << "set grid lc rgb '#dddddd'\nset key top right font ',10'\n";
    s << "set xrange [0.5:" << double(p.steps.size()) + 0.5 << "]\nset xtics 1\n";
    s << "set xlabel 'number of terms'\nset ylabel 'held-out RMS (m/s)'\n";
    s << "set title 'structure path: held-out RMS +- one standard error'\n";
    if (p.chosen_step()) s << "set arrow from graph 0, first " << p.threshold << " to graph 1, first " << p.threshold
                           << " nohead dt 2 lc rgb '#888888'\n";
    s << "plot 'path.dat' u 1:2:3 w yerrorlines pt 7 ps 0.8 lw 1.5 lc rgb '#1f77b4' t 'held-out RMS +- SE', "
      << "'' u 1:($4 > 0 ? 1/0 : $2) w p pt 2 ps 1.4 lc rgb '#d62728' t 'not admissible (guards)', "
      << "'' u 1:($5 > 0 ? $2 : 1/0) w p pt 6 ps 2.6 lw 2 lc rgb '#000000' t 'chosen (one-SE rule)', "
      << "'' u 1:2:6 w labels offset 0,1.2 font ',9' notitle, "
      << "1/0 w l dt 2 lc rgb '#888888' t 'best admissible + one SE'\n";
    f.script = s.str();
    return f;
}

/// The HTML page's "Structure path" section (empty without a path).
[[nodiscard]] inline std::string structure_section_html(const structure_path& p) {
    if (p.steps.empty()) return {};
    return "<h2>Structure path</h2>\n<figure id='structure'>" + render_svg(structure_figure(p)) +
           "</figure>\n<p class='small'>Forward selection with a backward check; steps marked not admissible fail the "
           "pair rule (two terms) or the BIC and significance guards (three or more). Chosen: the fewest terms whose "
           "held-out RMS is within one standard error (run-to-run spread) of the best admissible step; the verdict "
           "rests on it.</p>\n";
}

} // namespace sectan::diagnosis
