// diagnose_kvlcc2: the sim-to-real gap of the KVLCC2 free-running zigzags (HSVA, SIMMAN 2008)
// against a straight-line surge model, with catalogue effects and channel force terms.
//
//   diagnose_kvlcc2 [DATA_DIR] [--json REPORT.json] [--html REPORT.html] [--jobs N] [--check]
//                   [--as-given] [--decimate N] [--speed-scaled] [--priors FILE]
//
// Candidates: the catalogue and the channel terms of the MMG surge polynomial's forms (x, x^2,
// x*|x| of v_b, r, delta and their products), with the MMG signs of the four MMG terms as priors
// (kvlcc2_mmg_signs.json beside this source; --priors FILE replaces it, --priors none drops it):
// a fit of the wrong sign ends on its bound, is flagged and cannot be chosen. --speed-scaled adds
// the x^2*speed^2 forms (a data-driven exploration; docs/kvlcc2.md section 3b). The verdict's
// terms are then compared with the published MMG coefficients (mmg_reference below).
//
// DATA_DIR holds zigzag-dev.csv and model.json; default $SECTAN_DATA_DIR/kvlcc2-hsva, else
// ../shared/data/kvlcc2-hsva. When it is absent the example says so and returns 77 (skipped).
// It prints the diagnosis, then relates the gap to the zigzag's phases: for every run, the extra
// force implied by the measurement (mass*du/dt + R(u) - thrust_factor*thrust, windowed) and the
// span coverage in the turning phase (|r| above half its maximum: rudder hard over and the yaw
// building up or running on) and in the checking phase (|r| small: the heading near its
// extreme, rudder just reversed). --check pins the documented answer (verdict, effects, shrink and coefficient bands; ctest).
//
// Frame: the file's `speed` and `v` are the EARTH-FIXED velocity components (they equal the time
// derivatives dx0/dt, dy0/dt of the raw positions of the source file), not body-frame surge and
// sway. The surge model is a body-frame model, so by default the example rotates them into the
// body frame with the heading psi: u_b = u cos psi + v sin psi, v_b = -u sin psi + v cos psi.
// --as-given diagnoses the columns as they are. --decimate N keeps every N-th sample (to check
// that a coarser sampling leaves the result unchanged).
#include <sectan/diagnosis/diagnosis.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <tuple>
#include <vector>

namespace dg = sectan::diagnosis;

namespace {

struct phase_stats {
    std::string run;
    double r_max = 0;
    std::size_t n_turn = 0, n_check = 0, span_turn = 0, span_check = 0;
    double force_turn = 0, force_check = 0; ///< mean implied extra force (N)
    std::vector<double> extra;              ///< implied extra force per sample (NaN near the ends)
};

/// Implied extra force mass*du/dt + d*u^l - thrust_factor*thrust (window-mean thrust, local slope).
std::vector<double> implied_extra_force(const dg::nominal_model& m, const dg::run_data& run, std::size_t half = 20) {
    std::vector<double> f(run.size(), NAN);
    for (std::size_t i = half; i + half < run.size(); ++i)
        if (const auto w = dg::centred_window(run, i, half))
            f[i] = m.mass * w->slope + m.d * std::pow(w->speed, m.l) - m.thrust_factor * w->thrust;
    return f;
}

std::vector<phase_stats> zigzag_phases(const dg::diagnosis& d, const dg::trial_data& data) {
    std::vector<phase_stats> out;
    for (std::size_t k = 0; k < data.runs.size(); ++k) {
        const auto& run = data.runs[k];
        phase_stats p;
        p.run = run.label;
        const auto* r = dg::find_column(run, "r");
        if (!r) continue;
        for (double x : *r) p.r_max = std::max(p.r_max, std::abs(x));
        std::vector<char> in_span(run.size(), 0);
        for (const auto& s : d.spans)
            if (s.run_index == k)
                for (std::size_t i = s.first; i <= s.last; ++i) in_span[i] = 1;
        p.extra = implied_extra_force(d.model, run);
        for (std::size_t i = 0; i < run.size(); ++i) {
            const bool turning = std::abs((*r)[i]) >= 0.5 * p.r_max;
            (turning ? p.n_turn : p.n_check)++;
            if (in_span[i]) (turning ? p.span_turn : p.span_check)++;
            if (std::isfinite(p.extra[i])) (turning ? p.force_turn : p.force_check) += p.extra[i];
        }
        p.force_turn /= double(std::max<std::size_t>(p.n_turn, 1));
        p.force_check /= double(std::max<std::size_t>(p.n_check, 1));
        out.push_back(std::move(p));
    }
    return out;
}

/// Rotates the earth-fixed (speed, v) of every run into body-frame surge u_b and sway v_b with
/// the same `--derive` texts the CLI takes (docs/kvlcc2.md), and fits u_b.
dg::trial_data to_body_frame(dg::trial_data d) {
    dg::derive_columns(d, {dg::parse_derive("u_b=speed*cos(heading deg)+v*sin(heading deg)"),
                           dg::parse_derive("v_b=-speed*sin(heading deg)+v*cos(heading deg)")});
    dg::select_speed(d, "u_b");
    d.source += " (rotated into the body frame)";
    return d;
}

/// Keeps every n-th sample of every run (all columns).
dg::trial_data decimated(dg::trial_data d, unsigned n) {
    if (n <= 1) return d;
    auto thin = [n](std::vector<double>& v) {
        std::vector<double> o;
        for (std::size_t i = 0; i < v.size(); i += n) o.push_back(v[i]);
        v = std::move(o);
    };
    for (auto& r : d.runs) {
        thin(r.t);
        thin(r.thrust);
        thin(r.speed);
        thin(r.heading);
        thin(r.wind);
        for (auto& [name, c] : r.channels) thin(c);
    }
    return d;
}

/// The documented result of the default mode (docs/kvlcc2.md): shrink, then key, value, stderr.
const std::vector<std::string> pinned_effects = {"force:delta^2", "force:v_b*r"};
constexpr double pinned_shrink = 0.955;
const std::tuple<std::string, double, double> pinned_params[] = {{"force:delta^2.k", -18.20, 0.268},
                                                                 {"force:v_b*r.k", 7112, 19.8}};

/// The MMG surge coefficients (Yasukawa & Yoshimura 2015, KVLCC2 at L = 7 m) of the force the
/// straight-line model lacks, in the channel terms' units; the arithmetic is docs/kvlcc2.md
/// section 4 (the left-hand-side mass terms included; delta^2 is a small-angle estimate).
struct mmg_term {
    const char* key;
    double value;
    const char* unit;
};
constexpr mmg_term mmg_reference[] = {{"force:v_b*r.k", 5780, "kg"},      // m + m_y + X_vr' q L^2
                                      {"force:v_b^2.k", -98.7, "kg/m"},   // (X_vv' - R0') q
                                      {"force:r^2.k", 1655, "kg m"},      // x_G m + X_rr' q L^3
                                      {"force:delta^2.k", -45, "N"}};     // -(1 - t_R) F_N sin(delta)
/// How a fitted term is judged physically interpretable: it is a term of the MMG surge equation,
/// with the MMG sign, and within this factor of the published coefficient.
constexpr double mmg_factor = 3;

struct mmg_comparison {
    std::string key;
    double fitted = NAN, published = NAN; ///< published NaN: no MMG counterpart
    std::string unit;
    [[nodiscard]] bool interpretable() const {
        return std::isfinite(published) && fitted * published > 0 && std::abs(fitted / published) <= mmg_factor &&
               std::abs(published / fitted) <= mmg_factor;
    }
};

std::vector<mmg_comparison> compare_with_mmg(const dg::diagnosis_verdict& v) {
    std::vector<mmg_comparison> out;
    for (const auto& [key, value] : v.params) {
        mmg_comparison c{key, value, NAN, ""};
        for (const auto& m : mmg_reference)
            if (key == m.key) c.published = m.value, c.unit = m.unit;
        out.push_back(c);
    }
    return out;
}

/// The sign priors shipped beside this source (__FILE__ is the absolute path CMake compiles).
std::string default_priors_file() {
    return (std::filesystem::path(__FILE__).parent_path() / "kvlcc2_mmg_signs.json").string();
}

std::string default_data_dir() {
    if (const char* e = std::getenv("SECTAN_DATA_DIR"); e && *e) return std::string(e) + "/kvlcc2-hsva";
    return "../shared/data/kvlcc2-hsva";
}

} // namespace

int main(int argc, char** argv) {
    std::string dir, json_path, html_path, priors_path = default_priors_file();
    unsigned jobs = 2, decimate = 1;
    bool check = false, as_given = false, speed_scaled = false;
    for (int a = 1; a < argc; ++a) {
        const std::string s = argv[a];
        if ((s == "--json" || s == "--html" || s == "--jobs" || s == "--decimate" || s == "--priors") && a + 1 < argc) {
            const std::string v = argv[++a];
            if (s == "--json") json_path = v;
            else if (s == "--html") html_path = v;
            else if (s == "--priors") priors_path = v == "none" ? "" : v;
            else if (s == "--jobs") jobs = unsigned(std::max(1, std::atoi(v.c_str())));
            else decimate = unsigned(std::max(1, std::atoi(v.c_str())));
        } else if (s == "--check") check = true;
        else if (s == "--as-given") as_given = true;
        else if (s == "--speed-scaled") speed_scaled = true;
        else if (!s.empty() && s[0] != '-' && dir.empty()) dir = s;
        else {
            std::cerr << "usage: diagnose_kvlcc2 [DATA_DIR] [--json FILE] [--html FILE] [--jobs N] [--check] [--as-given]\n"
                         "                       [--decimate N] [--speed-scaled] [--priors FILE|none]\n";
            return 2;
        }
    }
    if (dir.empty()) dir = default_data_dir();
    const std::string csv = dir + "/zigzag-dev.csv", model_file = dir + "/model.json";
    if (!std::filesystem::exists(csv) || !std::filesystem::exists(model_file)) {
        std::cout << "SKIPPED: KVLCC2 data not found (" << csv << "); pass the kvlcc2-hsva folder as the first argument\n";
        return 77;
    }
    try {
        dg::silence_solver_log();
        dg::check_outputs({{"--json", json_path}, {"--html", html_path}}, {{"data", csv}, {"model", model_file}});
        const auto t0 = std::chrono::steady_clock::now();
        const auto model = dg::read_model(model_file);
        const auto data =
            decimated(as_given ? dg::read_trial_csv(csv) : to_body_frame(dg::read_trial_csv(csv)), decimate);
        dg::channel_term_options terms;
        terms.speed_scaled = speed_scaled; // x^2*speed^2: hull and rudder forces scale with the dynamic pressure
        if (!as_given) // the body-frame sway v_b in the place of the earth-fixed v it was rotated from
            for (const auto& c : data.channel_names)
                if (c != "v_b") terms.channels.push_back(c == "v" ? "v_b" : c);
        dg::diagnosis_options opt;
        opt.registry = dg::catalogue_with_channels(terms);
        opt.jobs = jobs;
        if (!priors_path.empty() && !as_given) opt.priors = dg::read_priors(priors_path); // keys name v_b
        const auto result = dg::run_diagnosis(model, data, opt);
        const auto& d = result.findings;
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

        dg::print_summary(result, std::cout);
        std::printf("frame: %s\n", as_given ? "as given (earth-fixed speed and v)" : "body (surge u_b, sway v_b)");
        if (decimate > 1) std::printf("decimated: every %u-th sample\n", decimate);
        std::printf("diagnosis of %zu runs, %zu samples, %zu candidates: %.1f s wall\n", d.runs, d.samples,
                    d.candidates.size(), seconds);

        std::printf("priors: %s\n", opt.priors ? opt.priors->source.c_str() : "none");

        // The verdict's terms against the published MMG coefficients.
        const auto mmg = compare_with_mmg(d.verdict);
        std::printf("\nverdict's terms against MMG (interpretable: MMG term, MMG sign, within %gx):\n", mmg_factor);
        for (const auto& c : mmg)
            if (std::isfinite(c.published))
                std::printf("  %-24s %10.4g  MMG %8.4g %-5s ratio %5.2f  %s\n", c.key.c_str(), c.fitted, c.published,
                            c.unit.c_str(), c.fitted / c.published, c.interpretable() ? "interpretable" : "NOT interpretable");
            else
                std::printf("  %-24s %10.4g  no MMG counterpart\n", c.key.c_str(), c.fitted);

        // Where: the gap against the zigzag's phases.
        const auto phases = zigzag_phases(d, data);
        std::printf("\nzigzag phases (turning: |r| >= 0.5 max|r|; checking: the rest)\n");
        std::printf("  %-8s %8s %12s %12s %14s %14s\n", "run", "max r", "span% turn", "span% check", "F_extra turn",
                    "F_extra check");
        for (const auto& p : phases)
            std::printf("  %-8s %8.4f %11.0f%% %11.0f%% %12.2f N %12.2f N\n", p.run.c_str(), p.r_max,
                        100.0 * double(p.span_turn) / double(std::max<std::size_t>(p.n_turn, 1)),
                        100.0 * double(p.span_check) / double(std::max<std::size_t>(p.n_check, 1)), p.force_turn,
                        p.force_check);

        // How stable are the coefficients? The verdict's candidate refitted on each run alone.
        if (!result.refits.empty()) {
            const auto keys = d.candidates[d.verdict.candidate].spec.keys();
            std::printf("\nverdict's candidate refitted on each run alone:\n");
            for (const auto& f : result.refits) {
                std::printf("  %-8s", f.run.c_str());
                for (std::size_t q = 0; q < keys.size() && q < f.params.size(); ++q)
                    std::printf("  %s = %.4g", keys[q].c_str(), f.params[q]);
                std::printf("  (rms %.4f m/s)\n", f.rms);
            }
        }
        std::printf("initial speeds (measured start, band, nominal u0):\n");
        for (std::size_t k = 0; k < d.band.measured.size(); ++k)
            std::printf("  %-8s %.4f  [%.4f, %.4f]  %.4f\n", d.band.runs[k].c_str(), d.band.measured[k], d.band.lo[k],
                        d.band.hi[k], d.nominal.u0[k]);

        auto report = dg::to_json(result);
        report["zigzag_phases"] = nlohmann::json::array();
        for (const auto& p : phases)
            report["zigzag_phases"].push_back({{"run", p.run}, {"r_max", p.r_max},
                                               {"turning_samples", p.n_turn}, {"checking_samples", p.n_check},
                                               {"span_samples_turning", p.span_turn},
                                               {"span_samples_checking", p.span_check},
                                               {"mean_extra_force_turning", p.force_turn},
                                               {"mean_extra_force_checking", p.force_check}});
        report["mmg_comparison"] = nlohmann::json::array();
        for (const auto& c : mmg)
            report["mmg_comparison"].push_back(
                {{"key", c.key}, {"fitted", c.fitted},
                 {"published", std::isfinite(c.published) ? nlohmann::json(c.published) : nlohmann::json()},
                 {"unit", c.unit}, {"interpretable", c.interpretable()}});
        report["wall_seconds"] = seconds;
        report["frame"] = as_given ? "as given" : "body";
        report["speed_scaled"] = speed_scaled;
        report["decimate"] = decimate;
        std::vector<dg::output_file> files;
        if (!json_path.empty()) files.emplace_back(json_path, report.dump(2) + '\n');
        if (!html_path.empty()) {
            dg::html_options ho;
            ho.title = "KVLCC2 zigzags (HSVA): sim-to-real gap of a straight-line surge model";
            ho.channel_units = {{"v", "m/s"}, {"v_b", "m/s"}, {"r", "rad/s"}, {"delta", "rad"}, {"rpm", "1/min"}}; // the data's README
            files.emplace_back(html_path, dg::html_report(result, ho));
        }
        dg::write_files(files); // all, or none
        if (!html_path.empty()) std::cout << "wrote " << html_path << '\n';

        if (check) {
            // The documented answer (docs/kvlcc2.md, section 3), pinned: the verdict's status and
            // effects, its held-out shrink within +-0.02 and each coefficient within 5 of its formal
            // standard errors, each term judged interpretable against MMG (body frame, every sample,
            // default candidates and priors; other modes only get the sanity checks).
            int failures = 0;
            auto expect = [&](bool ok, const std::string& what) {
                if (!ok) {
                    std::cout << "CHECK FAILED: " << what << '\n';
                    ++failures;
                }
            };
            expect(d.runs == 3 && !d.candidates.empty() && d.candidates.front().heldout_run_rms.size() == 3,
                   "leave-one-run-out over the 3 runs");
            if (!as_given && decimate == 1 && !speed_scaled && priors_path == default_priors_file()) {
                const auto& v = d.verdict;
                expect(v.status == dg::verdict_status::explained, "verdict explained, got '" + to_string(v.status) + "'");
                expect(v.effects == pinned_effects, "verdict effects " + pinned_effects[0] + " + " + pinned_effects[1]);
                expect(std::abs(v.shrink - pinned_shrink) <= 0.02,
                       sectan::message("held-out shrink ", v.shrink, " within 0.02 of ", pinned_shrink));
                for (const auto& [key, value, se] : pinned_params) {
                    const auto it = v.params.find(key);
                    expect(it != v.params.end() && std::abs(it->second - value) <= 5 * se,
                           sectan::message(key, " = ", it != v.params.end() ? it->second : NAN, " within 5 stderr (", 5 * se,
                                           ") of ", value));
                }
                expect(v.residual_spans > 0, "the explanation is flagged incomplete (residual spans remain)");
                for (const auto& c : mmg)
                    expect(c.interpretable(), c.key + " is an MMG term of the MMG sign within 3x of the published value");
            }
            for (const auto& p : phases)
                expect(p.span_turn > 0 && p.force_turn < p.force_check,
                       "run " + p.run + ": spans reach the turning phase and the turns brake harder");
            if (failures) return 1;
            std::cout << "checks passed\n";
        }
    } catch (const std::exception& e) {
        std::cerr << "diagnose_kvlcc2: error: " << e.what() << '\n';
        return 1;
    }
    return 0;
}
