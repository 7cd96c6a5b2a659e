// sectan::diagnosis: the discrepancy (fit/discrepancy.hpp) in the reports: the JSON key
// "discrepancy", the HTML section (the curve against speed, then one per run against time, each
// with its band, the zero line and the window points) and the summary line.
#pragma once

#include <sectan/diagnosis/pipeline/run.hpp>
#include <sectan/diagnosis/report/gnuplot.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <string>

namespace sectan::diagnosis {

namespace detail {

inline constexpr const char* discrepancy_definition =
    "D = mass*du/dt - (thrust_factor*thrust - d*u^l + X): the extra force (N) the model needs to follow the "
    "measurement; u the measured speed less the model's output offsets, X the force the model's effects add along "
    "its fitted trajectory (0 for the nominal model); du/dt the least-squares slope over non-overlapping windows of "
    "2*half_window+1 samples, forces averaged over each window with the slope's weights";
inline constexpr const char* discrepancy_method =
    "P-spline (cubic B-splines on equal segments, second-difference penalty; Eilers & Marx 1996); lambda by GCV "
    "corrected for the residual's autocorrelation, RSS/n / (1 - tau*edf/n)^2 (Altman 1990); band estimate +- "
    "z*sqrt(tau*sigma^2 * b'(B'B + lambda*P)^-1 b), the Bayesian covariance inflated by tau, the residual's "
    "integrated autocorrelation (n/tau effective points)";

/// Nominal resistance d*u^l (N) at speed u.
inline double nominal_resistance(const nominal_model& m, double u) {
    return m.d * (u < 0 ? -std::pow(-u, m.l) : std::pow(u, m.l));
}

inline nlohmann::json curve_json(const discrepancy_curve& c) {
    if (!c.fit) return {{"fitted", false}, {"reason", c.note}};
    const auto& f = *c.fit;
    auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
    nlohmann::json ex = nlohmann::json::array();
    for (const auto& [a, b] : f.zero_excluded_ranges()) ex.push_back({a, b});
    const std::size_t k = f.argmax_abs();
    return {{"fitted", true},          {"knots", f.knots},       {"grid", f.grid},
            {"estimate", f.estimate},  {"lower", f.lower},       {"upper", f.upper},
            {"lambda", num(f.lambda)}, {"edf", num(f.edf)},      {"sigma", num(f.sigma)},
            {"tau", num(f.tau)},       {"n", f.n},               {"n_effective", num(f.n_effective())},
            {"max_abs", {{"x", f.grid[k]}, {"estimate", f.estimate[k]}}},
            {"excludes_zero", ex},     {"share_excluding_zero", f.share_excluding_zero()}};
}

inline std::string g4(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", x);
    return b;
}

/// One figure: a curve with its band, zero line and the window points (x, force).
inline gnuplot_figure discrepancy_figure(const pspline_fit& f, const std::vector<double>& px,
                                         const std::vector<double>& py, const std::string& title,
                                         const std::string& xlabel, int height) {
    double fmax = 0;
    for (std::size_t i = 0; i < f.grid.size(); ++i) fmax = std::max({fmax, std::abs(f.lower[i]), std::abs(f.upper[i])});
    const bool kilo = fmax >= 1e4;
    const double div = kilo ? 1000.0 : 1.0;
    std::ostringstream c, p;
    c.precision(8);
    p.precision(8);
    double lo = 0, hi = 0; // y range: the band and zero, widened by half (points beyond are clipped)
    for (std::size_t i = 0; i < f.grid.size(); ++i) {
        c << f.grid[i] << ' ' << f.estimate[i] / div << ' ' << f.lower[i] / div << ' ' << f.upper[i] / div << '\n';
        lo = std::min(lo, f.lower[i] / div);
        hi = std::max(hi, f.upper[i] / div);
    }
    for (std::size_t i = 0; i < px.size(); ++i) p << px[i] << ' ' << py[i] / div << '\n';
    if (px.empty()) p << "nan nan\n";
    const double pad = 0.5 * std::max(hi - lo, 1e-9);
    gnuplot_figure g;
    g.width = 1000;
    g.height = height;
    g.data["curve.dat"] = c.str();
    g.data["points.dat"] = p.str();
    std::ostringstream s;
    s << "set datafile missing 'nan'\nset grid lc rgb '#dddddd'\nset key top right font ',10' samplen 3 opaque\n"
      << "set title " << gnuplot_text(title) << "\nset xlabel " << gnuplot_text(xlabel) << "\nset ylabel "
      << gnuplot_text(std::string("discrepancy D (") + (kilo ? "kN" : "N") + ")") << "\n"
      << "set xrange [" << f.grid.front() << ":" << f.grid.back() << "]\nset yrange [" << lo - pad << ":" << hi + pad
      << "]\nset lmargin 11\n"
      << "plot 'curve.dat' u 1:3:4 w filledcurves fc rgb '#f6c4c4' fs solid 1.0 noborder t 'pointwise ~95% band', "
      << "'points.dat' u 1:2 w p pt 7 ps 0.35 lc rgb '#9a9a9a' t 'window points', "
      << "0 w l lw 1.5 lc rgb '#000000' dt 2 t 'zero', "
      << "'curve.dat' u 1:2 w l lw 2.5 lc rgb '#c0151b' t 'estimate'\n";
    g.script = s.str();
    return g;
}

} // namespace detail

/// The report's "discrepancy" key: the curves, or {"fitted": false, "reason"} when not computed.
[[nodiscard]] inline nlohmann::json discrepancy_json(const diagnosis_result& r) {
    if (!r.discrepancy)
        return {{"fitted", false},
                {"reason", "fitted only when the verdict is unexplained or leaves residual spans (and not with "
                           "--no-discrepancy)"}};
    const auto& x = *r.discrepancy;
    nlohmann::json j{{"fitted", true},
                     {"model", x.model},
                     {"definition", detail::discrepancy_definition},
                     {"method", detail::discrepancy_method},
                     {"half_window", x.half_window},
                     {"points", x.data.force.size()},
                     {"against_speed", detail::curve_json(x.speed)},
                     {"against_time", nlohmann::json::array()}};
    if (x.speed.fit) {
        const auto& f = *x.speed.fit;
        const std::size_t k = f.argmax_abs();
        const double res = detail::nominal_resistance(r.findings.model, f.grid[k]);
        j["against_speed"]["max_abs"]["nominal_resistance"] = res;
        j["against_speed"]["max_abs"]["relative"] = res != 0 ? nlohmann::json(f.estimate[k] / res) : nullptr;
    }
    for (const auto& c : x.time) {
        auto cj = detail::curve_json(c);
        cj["run"] = c.run;
        j["against_time"].push_back(cj);
    }
    return j;
}

/// The summary line (nothing when no discrepancy was fitted).
inline void print_discrepancy_summary(const diagnosis_result& r, std::ostream& out) {
    if (!r.discrepancy) return;
    const auto& x = *r.discrepancy;
    out << "discrepancy of the " << (x.model == "nominal" ? "nominal model" : x.model + " model") << " against speed: ";
    if (!x.speed.fit) out << "not fitted: " << x.speed.note;
    else {
        const auto& f = *x.speed.fit;
        const std::size_t k = f.argmax_abs();
        const double res = detail::nominal_resistance(r.findings.model, f.grid[k]);
        out << "max |D| " << detail::g4(std::abs(f.estimate[k])) << " N at " << detail::g4(f.grid[k]) << " m/s";
        if (res != 0) out << " (" << detail::g4(100 * std::abs(f.estimate[k] / res)) << "% of the nominal resistance there)";
        out << "; band ";
        const auto ex = f.zero_excluded_ranges();
        if (ex.empty()) out << "contains zero everywhere";
        else {
            out << "excludes zero on " << detail::g4(100 * f.share_excluding_zero()) << "% of "
                << detail::g4(f.grid.front()) << ".." << detail::g4(f.grid.back()) << " m/s (";
            for (std::size_t i = 0; i < ex.size() && i < 3; ++i)
                out << (i ? ", " : "") << detail::g4(ex[i].first) << ".." << detail::g4(ex[i].second);
            out << (ex.size() > 3 ? ", ..." : "") << ")";
        }
    }
    std::size_t fitted = 0, excl = 0;
    for (const auto& c : x.time) {
        fitted += c.fit.has_value();
        excl += c.fit && !c.fit->zero_excluded_ranges().empty();
    }
    out << "; against time: band excludes zero in " << excl << " of " << fitted << " fitted run(s)\n";
}

/// The HTML section (empty when no discrepancy was fitted); `escape` is the page's HTML escape.
template <class Escape>
[[nodiscard]] std::string discrepancy_html(const diagnosis_result& r, Escape escape) {
    if (!r.discrepancy) return "";
    const auto& x = *r.discrepancy;
    std::ostringstream h;
    h << "<h2>Discrepancy: what the " << (x.model == "nominal" ? "nominal model" : "<code>" + escape(x.model) + "</code> model")
      << " misses</h2>\n<p class='small'>" << detail::discrepancy_definition << " (half_window " << x.half_window << ", "
      << x.data.force.size() << " points). " << detail::discrepancy_method
      << ". Where the band excludes zero the model misses a force there.</p>\n";
    if (x.speed.fit)
        h << "<figure id='discrepancy-speed'>"
          << render_svg(detail::discrepancy_figure(*x.speed.fit, x.data.speed, x.data.force,
                                                   "discrepancy against speed (all runs)", "speed (m/s)", 440))
          << "</figure>\n";
    else
        h << "<p class='small'>Against speed: not fitted: " << escape(x.speed.note) << "</p>\n";
    for (std::size_t k = 0; k < x.time.size(); ++k) {
        const auto& c = x.time[k];
        if (!c.fit) {
            h << "<p class='small'>Run " << escape(c.run) << " against time: not fitted: " << escape(c.note) << "</p>\n";
            continue;
        }
        std::vector<double> t, f;
        for (std::size_t i = 0; i < x.data.force.size(); ++i)
            if (x.data.run[i] == k) t.push_back(x.data.time[i]), f.push_back(x.data.force[i]);
        h << "<figure id='discrepancy-run-" << k << "'>"
          << render_svg(detail::discrepancy_figure(*c.fit, t, f, "discrepancy against time, run " + c.run,
                                                   "time (s, run-local)", 320))
          << "</figure>\n";
    }
    return h.str();
}

} // namespace sectan::diagnosis
