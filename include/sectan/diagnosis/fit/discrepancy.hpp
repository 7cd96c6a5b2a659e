// sectan::diagnosis: what the catalogue misses, as a smooth force (issue 16, item 5).
//
// The discrepancy is the extra force the model would need to follow the measurement:
//   D = mass*du/dt - (thrust_factor*thrust - R(u) + X),
// u the measured speed less the model's output offsets (sensor bias...), X the extra force the
// model's effects add (equivalent_force, fit/ambiguity.hpp: along the model's own fitted
// trajectory; X = 0 for the nominal model). du/dt is the least-squares slope over
// non-overlapping windows of 2*half_window+1 samples (data/window.hpp), so neighbouring points
// share no sample; that slope is a weighted mean of the per-interval accelerations, and the
// forces are averaged over the window with the same weights, so a thrust step inside a window
// leaves no spurious force. R is taken at each interval's mean measured speed (not at the
// window's line, which misses the kink after a thrust step by up to a*window/8 and would bias R
// there); its noise averages out over the window. Each window gives one point
// (mean speed, window centre time, D); P-splines (fit/pspline.hpp) fit D against speed (all runs
// pooled) and against time per run.
#pragma once

#include <sectan/diagnosis/data/window.hpp>
#include <sectan/diagnosis/fit/ambiguity.hpp>
#include <sectan/diagnosis/fit/pspline.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct discrepancy_settings {
    bool enabled = true;          ///< `--no-discrepancy` turns it off
    std::size_t half_window = 15; ///< window of 2*half_window+1 samples per point
    pspline_settings speed{};     ///< against speed, runs pooled
    pspline_settings time{40};    ///< against time, per run (finer: time shapes are narrower)
};

/// The discrepancy's points: one per window.
struct discrepancy_points {
    std::vector<double> speed, time, force;
    std::vector<std::size_t> run;       ///< run index of each point
    std::vector<std::size_t> run_start; ///< first point of each run (runs with no point: repeated)
};

struct discrepancy_curve {
    std::string run;                ///< run label (empty: against speed)
    std::optional<pspline_fit> fit; ///< nothing when it could not be fitted...
    std::string note;               ///< ...and why
};

struct discrepancy_result {
    std::string model;      ///< "nominal" or the verdict's effects joined by '+'
    std::size_t half_window = 0;
    discrepancy_points data; ///< the window points the curves are fitted to
    discrepancy_curve speed;
    std::vector<discrepancy_curve> time; ///< per run
};

/// The points of the discrepancy of `c` (nullptr: the nominal model) on `data`.
[[nodiscard]] inline discrepancy_points discrepancy_data(const nominal_model& m, const trial_data& data,
                                                         const candidate_result* c, std::size_t half_window) {
    discrepancy_points p;
    std::vector<double> extra;
    if (c) extra = equivalent_force(m, data, *c);
    std::size_t off = 0; // of the run in `extra` (run.size() - 1 intervals each)
    const std::size_t w = 2 * half_window + 1;
    for (std::size_t k = 0; k < data.runs.size(); ++k) {
        p.run_start.push_back(p.force.size());
        run_data run = data.runs[k]; // a copy: the speed less the model's output offsets
        if (c) {
            std::size_t q = 0;
            for (const auto& e : c->spec.effects) {
                if (e->has_output())
                    for (std::size_t i = 0; i < run.size(); ++i) run.speed[i] -= e->output(c->params.data() + q, run, i);
                q += e->size();
            }
        }
        const bool has_x = extra.size() >= off + run.size() - 1;
        for (std::size_t i = half_window; i + half_window < run.size(); i += w) {
            const auto win = centred_window(run, i, half_window);
            if (!win) continue;
            const std::size_t a = i - half_window, b = i + half_window;
            double tm = 0;
            for (std::size_t j = a; j <= b; ++j) tm += run.t[j];
            tm /= double(w);
            double sxx = 0;
            for (std::size_t j = a; j <= b; ++j) sxx += (run.t[j] - tm) * (run.t[j] - tm);
            // slope = sum_j (t_j - tm) u_j / sxx = sum over intervals of wt_j*(u_{j+1} - u_j),
            // wt_j = sum_{q > j} (t_q - tm)/sxx; wt_j*h_j sums to 1.
            double tail = 0, force = 0;
            for (std::size_t j = b; j > a; --j) {
                tail += (run.t[j] - tm) / sxx;
                const std::size_t iv = j - 1;
                const double h = run.t[j] - run.t[iv];
                const double um = 0.5 * (run.speed[j] + run.speed[iv]);
                const double r = m.d * (um < 0 ? -std::pow(-um, m.l) : std::pow(um, m.l));
                const double x = has_x && c ? extra[off + iv] : 0.0;
                force += tail * h * (m.thrust_factor * run.thrust[iv] - r + x);
            }
            p.speed.push_back(win->speed);
            p.time.push_back(run.t[i]);
            p.force.push_back(m.mass * win->slope - force);
            p.run.push_back(k);
        }
        off += run.size() - 1;
    }
    return p;
}

/// The discrepancy of `c` (nullptr: the nominal model) against speed and per run against time.
/// A curve that cannot be fitted (too few points, one speed) carries the reason instead.
[[nodiscard]] inline discrepancy_result fit_discrepancy(const nominal_model& m, const trial_data& data,
                                                        const candidate_result* c, const discrepancy_settings& s = {}) {
    discrepancy_result r;
    if (c) {
        for (const auto& id : c->spec.ids()) r.model += (r.model.empty() ? "" : "+") + id;
    } else
        r.model = "nominal";
    r.half_window = s.half_window;
    r.data = discrepancy_data(m, data, c, s.half_window);
    const auto& p = r.data;
    auto attempt = [](discrepancy_curve& curve, auto&& fit) {
        try {
            curve.fit = fit();
        } catch (const sectan::input_error& e) {
            curve.note = e.what();
        }
    };
    attempt(r.speed, [&] { return fit_pspline(p.speed, p.force, p.run_start, "speed (m/s)", s.speed); });
    for (std::size_t k = 0; k < data.runs.size(); ++k) {
        discrepancy_curve curve;
        curve.run = data.runs[k].label;
        const std::size_t a = p.run_start[k], b = k + 1 < p.run_start.size() ? p.run_start[k + 1] : p.force.size();
        const std::vector<double> t(p.time.begin() + std::ptrdiff_t(a), p.time.begin() + std::ptrdiff_t(b));
        const std::vector<double> f(p.force.begin() + std::ptrdiff_t(a), p.force.begin() + std::ptrdiff_t(b));
        attempt(curve, [&] { return fit_pspline(t, f, {}, "time (s) in run '" + curve.run + "'", s.time); });
        r.time.push_back(std::move(curve));
    }
    return r;
}

} // namespace sectan::diagnosis
