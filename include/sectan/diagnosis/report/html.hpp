// sectan::diagnosis: the visual report (`--html REPORT.html`), one self-contained page.
//
// Per run: measured speed, the nominal envelope and the best augmented model, the gap spans
// shaded; below it the extra force of the best model and the run's channels (normalised), so
// spans can be related to the manoeuvre's phases. Then the resistance view (implied resistance
// and its residual against speed, with the model curve), the candidate ranking table and the
// verdict in words. Figures are gnuplot SVG (gnuplot.hpp: rendering runs gnuplot) pasted inline:
// no scripts, no external files, so the page opens anywhere.
#pragma once

#include <sectan/diagnosis/data/window.hpp>
#include <sectan/diagnosis/fit/ambiguity.hpp>
#include <sectan/diagnosis/pipeline/run.hpp>
#include <sectan/diagnosis/report/bootstrap.hpp>
#include <sectan/diagnosis/report/discrepancy.hpp>
#include <sectan/diagnosis/report/gnuplot.hpp>
#include <sectan/diagnosis/report/maneuvering.hpp>
#include <sectan/diagnosis/report/structure.hpp>
#include <sectan/diagnosis/report/output.hpp>
#include <sectan/diagnosis/report/priors.hpp>
#include <sectan/diagnosis/report/units.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct html_options {
    std::string title = "sectan diagnosis";
    std::size_t max_plot_points = 2000; ///< per series; longer runs are thinned for drawing only
    double shade_below = 0.6;           ///< shade a run's gap spans only when they cover less of it
    double kilonewton_above = 1e4;      ///< forces drawn in kN from this magnitude (N)
    std::map<std::string, std::string> channel_units{}; ///< channel name -> unit (coefficients, keys)
};

/// One speed bin of the implied resistance, for the figure.
struct implied_bin {
    double speed = 0, implied = 0, stderr_implied = 0, model = 0;
    std::size_t count = 0;
    bool significant = false;
};

/// Implied resistance thrust_factor*mean(thrust) - mass*du/dt over centred windows (local
/// linear slope of the measured speed), binned by speed. Unlike fit/residual.hpp it averages the
/// thrust over the window instead of skipping windows with thrust changes, so it also works
/// with a measured (noisy) thrust; it is used for the figure when the resistance view is empty.
[[nodiscard]] inline std::vector<implied_bin> implied_resistance(const nominal_model& m, const trial_data& data,
                                                                 std::size_t half = 15, double z = 4.0) {
    std::vector<double> us, rs;
    for (const auto& run : data.runs) {
        if (run.size() < 2 * half + 1) continue;
        for (std::size_t i = half; i + half < run.size(); ++i) {
            const auto w = centred_window(run, i, half);
            if (!w || w->speed <= 0) continue;
            us.push_back(w->speed);
            rs.push_back(m.thrust_factor * w->thrust - m.mass * w->slope);
        }
    }
    std::vector<implied_bin> bins;
    if (us.empty()) return bins;
    const auto [mn, mx] = std::minmax_element(us.begin(), us.end());
    const double raw = (*mx - *mn) / 12.0;
    double w = 5.0;
    for (double st : {0.01, 0.02, 0.025, 0.05, 0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 5.0})
        if (st >= raw) {
            w = st;
            break;
        }
    const double start = std::floor(*mn / w) * w;
    const std::size_t nb = std::size_t(std::floor((*mx - start) / w)) + 1;
    std::vector<double> s(nb), s2(nb), su(nb);
    std::vector<std::size_t> c(nb);
    for (std::size_t i = 0; i < us.size(); ++i) {
        const std::size_t b = std::min(nb - 1, std::size_t((us[i] - start) / w));
        s[b] += rs[i];
        s2[b] += rs[i] * rs[i];
        su[b] += us[i];
        ++c[b];
    }
    for (std::size_t b = 0; b < nb; ++b) {
        if (c[b] < 2 * half + 1) continue;
        implied_bin x;
        x.count = c[b];
        x.speed = su[b] / double(c[b]);
        x.implied = s[b] / double(c[b]);
        const double var = std::max(s2[b] / double(c[b]) - x.implied * x.implied, 0.0);
        const double n_eff = std::max(1.0, double(c[b]) / double(2 * half + 1));
        x.stderr_implied = std::sqrt(var / n_eff);
        x.model = m.d * std::pow(x.speed, m.l);
        x.significant = n_eff >= 2 && std::abs(x.implied - x.model) > z * x.stderr_implied;
        bins.push_back(x);
    }
    return bins;
}

namespace detail {

inline std::string html_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
        case '<': o += "&lt;"; break;
        case '>': o += "&gt;"; break;
        case '&': o += "&amp;"; break;
        case '"': o += "&quot;"; break;
        default: o += c;
        }
    }
    return o;
}

inline std::string fmt(const char* f, double x) {
    if (!std::isfinite(x)) return "n/a";
    char b[64];
    std::snprintf(b, sizeof b, f, x);
    return b;
}

inline std::string join_ids(const std::vector<std::string>& ids) {
    std::string s;
    for (const auto& e : ids) s += (s.empty() ? "" : " + ") + e;
    return s.empty() ? "(nominal)" : s;
}

/// The run's channel columns that vary (normalised to max |x| = 1 for the lower panel).
inline std::vector<std::string> varying_channels(const run_data& run) {
    std::vector<std::string> out;
    for (const auto& [name, col] : run.channels) {
        const auto [a, b] = std::minmax_element(col.begin(), col.end());
        if (a != col.end() && *b - *a > 1e-12 * std::max(std::abs(*a), std::abs(*b))) out.push_back(name);
    }
    return out;
}

/// The candidate the verdict rests on (the best usable one when there is no verdict), or null.
inline const candidate_result* drawn_candidate(const diagnosis& d) {
    const std::size_t i = d.verdict.candidate < d.candidates.size() ? d.verdict.candidate : 0;
    return i < d.candidates.size() && d.candidates[i].usable ? &d.candidates[i] : nullptr;
}

/// Share of run k's samples inside gap spans.
inline double span_coverage(const diagnosis& d, std::size_t k, std::size_t n) {
    std::size_t in = 0;
    for (const auto& s : d.spans)
        if (s.run_index == k) in += s.last - s.first + 1;
    return n ? double(in) / double(n) : 0.0;
}

/// "delta / 0.611 rad": how a normalised trace was scaled.
inline std::string scaled_label(const std::string& name, double scale, const std::string& unit) {
    return name + " / " + fmt("%.3g", scale) + (unit.empty() || unit[0] == '[' ? "" : " " + unit);
}

inline gnuplot_figure run_figure(const diagnosis& d, const trial_data& data, std::size_t k, const html_options& o) {
    const auto& run = data.runs[k];
    const nominal_model& m = d.model;
    const candidate_result* best = drawn_candidate(d);
    std::vector<double> y, force;
    if (best && k < best->u0.size()) {
        y = simulate_run(m, best->spec.effects, best->params, run, best->u0[k]);
        // Extra force of the best model on this run only.
        trial_data one;
        one.runs.push_back(run);
        candidate_result c1 = *best;
        c1.u0 = {best->u0[k]};
        force = equivalent_force(m, one, c1);
    }
    // The lower panel's traces, each scaled to max |x| = 1 and labelled with its scale: the
    // thrust (the run's input) and every varying channel.
    std::vector<std::string> names{"thrust"};
    std::vector<const std::vector<double>*> cols{&run.thrust};
    for (const auto& c : varying_channels(run)) {
        names.push_back(c);
        cols.push_back(&run.channels.at(c));
    }
    std::vector<double> scale;
    for (const auto* c : cols) {
        double s = 0;
        for (double x : *c) s = std::max(s, std::abs(x));
        scale.push_back(s > 0 ? s : 1);
    }
    double fmax = 0;
    for (double x : force)
        if (std::isfinite(x)) fmax = std::max(fmax, std::abs(x));
    const bool kilo = fmax >= o.kilonewton_above;
    const double fdiv = kilo ? 1000.0 : 1.0;
    const std::size_t stride = std::max<std::size_t>(1, (run.size() + o.max_plot_points - 1) / o.max_plot_points);
    std::ostringstream sp, fo;
    sp.precision(7);
    fo.precision(6);
    const bool env = k < d.envelopes.size() && d.envelopes[k].lower.size() == run.size();
    for (std::size_t i = 0; i < run.size(); i += stride) {
        const double lo = env ? d.envelopes[k].lower[i] : NAN, hi = env ? d.envelopes[k].upper[i] : NAN;
        const double yb = y.empty() ? NAN : y[i];
        sp << run.t[i] << ' ' << run.speed[i] << ' ' << lo << ' ' << hi << ' ' << yb << ' '
           << run.speed[i] - 0.5 * (lo + hi) << ' ' << run.speed[i] - yb << '\n';
        fo << run.t[i] << ' ' << (i < force.size() ? force[i] / fdiv : NAN);
        for (std::size_t c = 0; c < cols.size(); ++c) fo << ' ' << (*cols[c])[i] / scale[c];
        fo << '\n';
    }
    gnuplot_figure f;
    f.width = 1000;
    f.height = 900;
    f.data["speed.dat"] = sp.str();
    f.data["force.dat"] = fo.str();
    std::ostringstream s;
    s << "set datafile missing 'nan'\nset grid lc rgb '#dddddd'\n";
    s << "set xrange [" << run.t.front() << ":" << run.t.back() << "]\n";
    // Shading says something only where it leaves part of the run unshaded.
    const double cover = span_coverage(d, k, run.size());
    const bool shade = cover < o.shade_below;
    int obj = 1;
    if (shade)
        for (const auto& span : d.spans)
            if (span.run_index == k)
                s << "set object " << obj++ << " rect from " << span.t_start << ", graph 0 to "
                  << std::max(span.t_end, span.t_start + 1e-3 * (run.t.back() - run.t.front()))
                  << ", graph 1 fc rgb '#f6c3bd' fs solid 0.55 noborder behind\n";
    const std::string title =
        "run " + run.label +
        (obj > 1 ? "  (shaded: gap spans, " + fmt("%.0f", 100 * cover) + "% of the run)"
                 : cover > 0 ? "  (gap spans cover " + fmt("%.0f", 100 * cover) + "% of the run: not shaded)"
                             : "  (no gap span)");
    s << "set multiplot title " << gnuplot_text(title) << "\n";
    s << "set lmargin at screen 0.09\nset rmargin at screen 0.91\n";
    // Keys sit above their panels, never over the curves.
    s << "set key at screen 0.5, screen 0.915 center center horizontal maxcols 2 font ',10' samplen 3\n";
    s << "set tmargin at screen 0.88\nset bmargin at screen 0.60\nset format x ''\n";
    s << "set ylabel 'speed (m/s)'\n";
    s << "plot 'speed.dat' u 1:2 w l lw 1 lc rgb '#555555' t 'measured', "
      << "'' u 1:3 w l lw 2 lc rgb '#1f77b4' t 'nominal envelope, lower bound', "
      << "'' u 1:4 w l lw 2 dt 2 lc rgb '#ff7f0e' t 'nominal envelope, upper bound'";
    if (best) s << ", '' u 1:5 w l lw 2 lc rgb '#d62728' t " << gnuplot_text("best: " + join_ids(best->spec.ids()));
    s << "\nset key at screen 0.5, screen 0.555 center center horizontal maxcols 2 font ',10' samplen 3\n";
    s << "set tmargin at screen 0.53\nset bmargin at screen 0.39\n";
    s << "set ylabel 'measured - model (m/s)'\n";
    s << "plot 0 w l lc rgb '#888888' notitle, 'speed.dat' u 1:6 w l lw 1 lc rgb '#1f77b4' t 'measured - nominal (envelope middle)'";
    if (best) s << ", '' u 1:7 w l lw 1 lc rgb '#d62728' t 'measured - best model'";
    s << "\nset key at screen 0.5, screen 0.33 center center horizontal maxcols 3 font ',10' samplen 3\n";
    s << "set tmargin at screen 0.29\nset bmargin at screen 0.07\nset format x '%g'\nset xlabel 't (s)'\n";
    s << "set ylabel " << gnuplot_text(std::string("extra force of best model (") + (kilo ? "kN" : "N") + ")") << "\n";
    s << "set y2range [-1.05:1.05]\nset y2tics\nset y2label 'trace / its scale (in the key)'\n";
    s << "plot 'force.dat' u 1:2 w l lw 2 lc rgb '#d62728' t "
      << gnuplot_text(std::string("extra force (") + (kilo ? "kN" : "N") + ")");
    const char* colors[] = {"#000000", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};
    for (std::size_t c = 0; c < cols.size(); ++c)
        s << ", '' u 1:" << c + 3 << " axes x1y2 w l lw 1 " << (c == 0 ? "dt 3 " : "") << "lc rgb '" << colors[c % 7]
          << "' t " << gnuplot_text(scaled_label(names[c], scale[c], column_unit(names[c], o.channel_units)));
    s << "\nunset multiplot\n";
    f.script = s.str();
    return f;
}

inline gnuplot_figure resistance_figure(const diagnosis& d, const trial_data& data, std::string& note,
                                        const html_options& o) {
    const nominal_model& m = d.model;
    std::vector<implied_bin> bins;
    if (!d.resistance.bins.empty()) {
        for (const auto& b : d.resistance.bins) {
            implied_bin x;
            x.speed = 0.5 * (b.speed_lo + b.speed_hi);
            x.model = m.d * std::pow(x.speed, m.l);
            x.implied = x.model + b.force_residual;
            x.stderr_implied = b.stderr_force;
            x.significant = b.significant;
            x.count = b.count;
            bins.push_back(x);
        }
        note = "Bins of the diagnosis' resistance view (windows across a thrust change left out).";
    } else {
        bins = implied_resistance(m, data);
        note = "The diagnosis' resistance view is empty (the thrust changes within every fitting window, as a "
               "measured thrust does), so this figure bins the implied resistance with the thrust averaged over "
               "each 31-sample window instead.";
    }
    std::ostringstream b;
    b.precision(7);
    double lo = INFINITY, hi = -INFINITY, fmax = 0;
    for (const auto& x : bins) fmax = std::max(fmax, std::abs(x.implied));
    const bool kilo = fmax >= o.kilonewton_above;
    const double div = kilo ? 1000.0 : 1.0;
    const std::string unit = kilo ? "kN" : "N";
    for (auto x : bins) {
        x.implied /= div, x.stderr_implied /= div, x.model /= div;
        b << x.speed << ' ' << x.implied << ' ' << x.stderr_implied << ' ' << x.model << ' ' << x.implied - x.model
          << ' ' << (x.significant ? 1 : 0) << '\n';
        lo = std::min(lo, x.speed);
        hi = std::max(hi, x.speed);
    }
    if (bins.empty()) b << "nan nan nan nan nan 0\n";
    gnuplot_figure f;
    f.width = 1000;
    f.height = 560;
    f.data["bins.dat"] = b.str();
    std::ostringstream s;
    s.precision(8);
    s << "set datafile missing 'nan'\nset grid lc rgb '#dddddd'\n";
    s << "set key at screen 0.5, screen 0.90 center center horizontal font ',10' samplen 3\n"; // above the panel
    if (std::isfinite(lo)) {
        const double pad = std::max(0.05 * (hi - lo), 1e-3);
        s << "set xrange [" << lo - pad << ":" << hi + pad << "]\n";
    }
    s << "d = " << m.d / div << "\nl = " << m.l << "\nR(x) = d*abs(x)**l\nset samples 200\n";
    s << "set multiplot title 'resistance against speed'\n";
    s << "set lmargin at screen 0.09\nset rmargin at screen 0.95\n";
    s << "set tmargin at screen 0.87\nset bmargin at screen 0.52\nset format x ''\n";
    s << "set ylabel " << gnuplot_text("resistance (" + unit + ")") << "\n";
    s << "plot R(x) w l lw 2 lc rgb '#1f77b4' t " << gnuplot_text("model d*u^l, d = " + fmt("%.4g", m.d) + ", l = " + fmt("%.3g", m.l))
      << ", 'bins.dat' u 1:2:3 w yerrorbars pt 7 ps 0.7 lc rgb '#d62728' t 'implied (bin mean +- stderr)'\n";
    s << "set tmargin at screen 0.43\nset bmargin at screen 0.10\nset format x '%g'\nset xlabel 'speed (m/s)'\n";
    s << "set ylabel " << gnuplot_text("residual implied - model (" + unit + ")") << "\n";
    s << "set key at screen 0.5, screen 0.47 center center horizontal font ',10' samplen 3\n";
    s << "plot 0 w l lc rgb '#888888' notitle, 'bins.dat' u 1:5:3 w yerrorbars pt 7 ps 0.7 lc rgb '#d62728' t 'residual', "
      << "'' u 1:($6 > 0 ? $5 : 1/0) w p pt 6 ps 1.6 lc rgb '#000000' t 'significant (> 4 stderr)'\n";
    s << "unset multiplot\n";
    f.script = s.str();
    return f;
}

/// "leave-one-run-out" or "holdout file PATH".
inline std::string heldout_words(const diagnosis_result& r) {
    return r.holdout ? "holdout file " + r.holdout->source : r.heldout_method();
}

/// "force:v*r.k = 6872 &plusmn; 16 kg" with its unit; a flagged value says so ("&plusmn; 0 (degenerate)").
inline std::string param_html(const candidate_result& c, std::size_t q, const html_options& o) {
    const auto key = c.spec.keys()[q];
    const auto unit = parameter_unit(key, o.channel_units);
    const auto flag = c.flags.find(key);
    const bool degenerate = flag != c.flags.end() && flag->second == "degenerate_covariance";
    std::string t = html_escape(key) + " = " + fmt("%.4g", c.params[q]) + " &plusmn; " +
                    (degenerate ? fmt("%.2g", c.stderr_params[q]) + " <span class='flag'>(degenerate)</span>"
                                : fmt("%.2g", c.stderr_params[q]));
    if (!unit.empty() && unit != "-") t += " " + html_escape(unit);
    if (flag != c.flags.end() && !degenerate) t += " <span class='flag'>(at its bound)</span>";
    return t;
}

inline std::string verdict_words(const diagnosis_result& r, const html_options& o) {
    std::ostringstream w;
    const auto& d = r.findings;
    const auto& v = d.verdict;
    const std::string method = heldout_words(r);
    std::size_t flagged = 0;
    for (const auto& s : d.spans) flagged += s.last - s.first + 1;
    if (v.status == verdict_status::none) {
        w << "<p><b>No significant gap.</b> The measured speed stays within the noise threshold of the nominal "
             "envelope on every run (noise sigma "
          << fmt("%.3g", d.noise.sigma) << " m/s).</p>";
        return w.str();
    }
    w << "<p>The measurement leaves the nominal envelope in <b>" << d.spans.size() << " span(s)</b> covering "
      << fmt("%.0f", 100.0 * double(flagged) / double(std::max<std::size_t>(d.samples, 1)))
      << "% of the samples. The nominal model's held-out RMS is " << fmt("%.4g", d.nominal_rms) << " m/s against a noise sigma of "
      << fmt("%.3g", d.noise.sigma) << " m/s (gap " << fmt("%.4g", d.nominal_gap) << " m/s).</p>";
    for (const auto& x : d.scale.warnings) w << "<div class='warn'><b>Scale:</b> " << html_escape(x) << "</div>";
    const candidate_result* drawn = drawn_candidate(d);
    if (!drawn) {
        w << "<p><b>Unexplained:</b> no candidate could be fitted.</p><p class='small'>" << html_escape(v.reason) << "</p>";
        return w.str();
    }
    const auto& b = *drawn;
    std::string params;
    for (std::size_t q = 0; q < b.params.size(); ++q) params += (params.empty() ? "" : ", ") + param_html(b, q, o);
    if (v.status == verdict_status::explained)
        w << "<p><b>Explained</b> by <code>" << html_escape(join_ids(b.spec.ids())) << "</code> (" << params
          << "): it removes <b>" << fmt("%.0f", 100 * b.shrink) << "%</b> of the held-out gap (" << html_escape(method)
          << ").</p>";
    else
        w << "<p><b>Unexplained:</b> the best candidate, <code>" << html_escape(join_ids(b.spec.ids())) << "</code> ("
          << params << "), removes only " << fmt("%.0f", 100 * b.shrink) << "% of the held-out gap ("
          << html_escape(method) << "); at least " << fmt("%.0f", 100 * r.options.explained_fraction)
          << "% is needed.</p>";
    if (!v.ambiguous_with.empty()) {
        w << "<p><b>Ambiguous:</b> the data cannot tell it apart from ";
        for (std::size_t i = 0; i < v.ambiguous_with.size(); ++i)
            w << (i ? ", " : "") << "<code>" << html_escape(join_ids(v.ambiguous_with[i])) << "</code>";
        w << ".</p>";
    }
    if (v.residual_spans > 0)
        w << "<div class='warn'><b>Incomplete explanation:</b> " << v.residual_spans
          << " significant span(s) remain in the residual of this candidate: an effect outside the catalogue, or a "
             "confound, is still missing.</div>";
    if (v.candidate > 0)
        w << "<div class='warn'><b>Not used:</b> better-ranked candidates have a parameter at its bound or a degenerate "
             "covariance (see the table); a fit like that is a symptom, not a finding.</div>";
    w << "<p class='small'>" << html_escape(v.reason) << "</p>";
    return w.str();
}

} // namespace detail

/// The whole page (runs gnuplot once per figure: see render_svg).
[[nodiscard]] inline std::string html_report(const diagnosis_result& r, const html_options& o = {}) {
    using detail::fmt;
    using detail::html_escape;
    const auto& d = r.findings;
    const auto& data = r.data;
    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>" << html_escape(o.title)
      << "</title>\n<style>body{font-family:Helvetica,Arial,sans-serif;max-width:1060px;margin:1.5em auto;color:#222;"
         "padding:0 1em}h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:1.6em}"
         "table{border-collapse:collapse;font-size:0.85em;margin:0.5em 0}td,th{border:1px solid #ccc;padding:3px 6px;"
         "text-align:right}td.l,th.l{text-align:left}tr.best{background:#fdeaea}.small{color:#555;font-size:0.85em}"
         "figure{margin:0.6em 0}figure svg{width:100%;height:auto}.verdict{background:#f5f7fa;border-left:4px solid "
         "#d62728;padding:0.4em 1em}code{font-size:0.95em}.warn{background:#fff4d6;border:2px solid #e0a800;"
         "padding:0.5em 0.8em;margin:0.6em 0;font-size:1.0em}.flag{color:#b00020;font-weight:bold}</style></head><body>\n";
    h << "<h1>" << html_escape(o.title) << "</h1>\n<p class='small'>data " << html_escape(d.source) << ": " << d.runs
      << " run(s), " << d.samples << " samples; nominal model mass " << fmt("%.6g", d.model.mass) << " kg, d "
      << fmt("%.6g", d.model.d) << ", l " << fmt("%.4g", d.model.l) << ", thrust factor "
      << fmt("%.4g", d.model.thrust_factor) << ". Held-out scoring: " << html_escape(detail::heldout_words(r));
    if (r.holdout)
        h << " (" << r.holdout->runs.size() << " run(s) of " << html_escape(r.holdout->source) << ", noise sigma "
          << fmt("%.3g", r.holdout->noise.sigma) << " m/s, nominal gap " << fmt("%.4g", r.holdout->nominal_gap) << " m/s)";
    h << ". Every run's simulation starts within " << fmt("%.3g", d.band.n_sigma) << " noise sigmas (&plusmn; "
      << fmt("%.2g", d.band.n_sigma * d.band.sigma) << " m/s) of its measured start.</p>\n";
    h << "<h2>Verdict: " << html_escape(to_string(d.verdict.status)) << "</h2>\n<div class='verdict'>" << detail::verdict_words(r, o)
      << "</div>\n";

    if (!r.screened.samples.empty()) {
        const auto& sc = r.screened;
        h << "<h2>Screening</h2>\n<p class='small'>" << sc.excluded() << " sample(s) excluded"
          << (sc.kept ? " (none: kept on request)" : "") << "; times are run-local (s).</p>\n<table><tr><th class='l'>"
             "action</th><th class='l'>run</th><th>t (s)</th><th class='l'>column</th><th>value</th><th class='l'>reason"
             "</th></tr>\n";
        for (std::size_t i = 0; i < sc.samples.size() && i < 20; ++i) {
            const auto& e = sc.samples[i];
            h << "<tr><td class='l'>" << sc.action(e) << "</td><td class='l'>" << html_escape(e.run) << "</td><td>"
              << fmt("%.3f", e.t) << "</td><td class='l'>" << html_escape(e.column) << "</td><td>" << fmt("%.6g", e.value)
              << "</td><td class='l'>" << html_escape(e.reason) << "</td></tr>\n";
        }
        h << "</table>\n";
        if (sc.samples.size() > 20) h << "<p class='small'>" << sc.samples.size() - 20 << " more in the JSON report.</p>\n";
    }
    h << "<h2>Runs</h2>\n";
    for (std::size_t k = 0; k < data.runs.size(); ++k)
        h << "<figure id='run-" << k << "'>" << render_svg(detail::run_figure(d, data, k, o)) << "</figure>\n";

    if (!d.spans.empty()) {
        h << "<table><tr><th class='l'>run</th><th>t start (s)</th><th>t end (s)</th><th>speed (m/s)</th><th class='l'>"
             "phase</th><th>mean gap (m/s)</th><th>max gap (m/s)</th></tr>\n";
        std::size_t shown = 0;
        for (const auto& s : d.spans) {
            if (++shown > 40) break;
            h << "<tr><td class='l'>" << html_escape(s.run) << "</td><td>" << fmt("%.1f", s.t_start) << "</td><td>"
              << fmt("%.1f", s.t_end) << "</td><td>" << fmt("%.3f", s.speed_min) << "&ndash;" << fmt("%.3f", s.speed_max)
              << "</td><td class='l'>" << html_escape(s.phase) << "</td><td>" << fmt("%+.4f", s.mean_gap) << "</td><td>"
              << fmt("%+.4f", s.max_gap) << "</td></tr>\n";
        }
        h << "</table>\n";
        if (d.spans.size() > 40) h << "<p class='small'>" << d.spans.size() - 40 << " more spans in the JSON report.</p>\n";
    }

    std::string note;
    h << "<h2>Resistance</h2>\n<figure id='resistance'>" << render_svg(detail::resistance_figure(d, data, note, o))
      << "</figure>\n<p class='small'>" << html_escape(note) << "</p>\n";

    h << "<h2>Candidates (best first)</h2>\n<table><tr><th>#</th><th class='l'>effects</th><th class='l'>parameters "
         "(&plusmn; stderr)</th><th>held-out RMS (m/s)</th><th>held-out gap (m/s)</th><th>shrink</th><th>&Delta;BIC</th>"
         "<th class='l'>per-run held-out RMS</th><th class='l'>ambiguous with</th></tr>\n";
    for (std::size_t i = 0; i < d.candidates.size(); ++i) {
        const auto& c = d.candidates[i];
        std::string params, runs;
        const auto keys = c.spec.keys();
        for (std::size_t q = 0; q < keys.size() && q < c.params.size(); ++q)
            params += (params.empty() ? "" : "<br>") + detail::param_html(c, q, o);
        if (!c.usable) params += (params.empty() ? "" : "<br>") + html_escape("unusable: " + c.unusable_reason);
        for (double r : c.heldout_run_rms) runs += (runs.empty() ? "" : ", ") + fmt("%.4f", r);
        h << "<tr" << (i == 0 ? " class='best'" : "") << "><td>" << i + 1 << "</td><td class='l'><code>"
          << html_escape(detail::join_ids(c.spec.ids())) << "</code></td><td class='l'>" << params << "</td><td>"
          << fmt("%.4f", c.heldout_rms) << "</td><td>" << fmt("%.4f", c.heldout_gap) << "</td><td>" << fmt("%.3f", c.shrink)
          << "</td><td>" << fmt("%.1f", c.delta_bic) << "</td><td class='l'>" << runs << "</td>";
        std::string w;
        if (i < r.ambiguous.with.size())
            for (std::size_t j : r.ambiguous.with[i])
                w += (w.empty() ? "" : "<br>") + html_escape(detail::join_ids(d.candidates[j].spec.ids()));
        h << "<td class='l'>" << w << "</td></tr>\n";
    }
    h << "</table>\n";
    h << structure_section_html(d.structure);
    if (!r.refits.empty()) {
        const auto& c = d.candidates[d.verdict.candidate];
        const auto keys = c.spec.keys();
        h << "<h2>Per-run refits</h2>\n<p class='small'><code>" << html_escape(detail::join_ids(c.spec.ids()))
          << "</code> refitted on each run alone, beside the pooled fit: their spread, not the formal stderr, is the "
             "uncertainty when the residual is model error.</p>\n<table><tr><th class='l'>run</th>";
        for (const auto& k : keys) {
            const auto u = parameter_unit(k, o.channel_units);
            h << "<th>" << html_escape(k) << (u.empty() || u == "-" ? "" : " (" + html_escape(u) + ")") << "</th>";
        }
        h << "<th>fit RMS (m/s)</th></tr>\n<tr class='best'><td class='l'>pooled (all runs)</td>";
        for (std::size_t q = 0; q < keys.size(); ++q) h << "<td>" << fmt("%.4g", c.params[q]) << "</td>";
        h << "<td>" << fmt("%.4f", c.n ? std::sqrt(c.rss / double(c.n)) : NAN) << "</td></tr>\n";
        for (const auto& f : r.refits) {
            h << "<tr><td class='l'>" << html_escape(f.run) << "</td>";
            for (std::size_t q = 0; q < keys.size(); ++q)
                h << "<td>" << (f.usable && q < f.params.size() ? fmt("%.4g", f.params[q]) : "fit failed") << "</td>";
            h << "<td>" << fmt("%.4f", f.rms) << "</td></tr>\n";
        }
        h << "</table>\n";
    }
    if (r.bootstrap) h << bootstrap_html(*r.bootstrap, o.channel_units, detail::html_escape, detail::fmt);
    if (!d.skipped.empty()) {
        h << "<p class='small'>Skipped: ";
        for (std::size_t i = 0; i < d.skipped.size(); ++i)
            h << (i ? "; " : "") << "<code>" << html_escape(d.skipped[i].id) << "</code> (" << html_escape(d.skipped[i].reason)
              << ")";
        h << ".</p>\n";
    }
    if (!d.rejected_pairs.empty())
        h << "<p class='small'>" << d.rejected_pairs.size() << " pair(s) tried and not reported (see the JSON report).</p>\n";
    h << discrepancy_html(r, detail::html_escape);
    h << maneuvering_html(r, html_escape) << priors_html(r, html_escape); // report/maneuvering.hpp, report/priors.hpp
    h << "<p class='small'>Generated by sectan::diagnosis; figures by gnuplot.</p>\n</body></html>\n";
    return h.str();
}

/// Writes html_report(r, o) to `path` through write_file (report/output.hpp), or throws
/// output_error naming the path.
inline void write_html_report(const std::string& path, const diagnosis_result& r, const html_options& o = {}) {
    write_file(path, html_report(r, o));
}

} // namespace sectan::diagnosis
