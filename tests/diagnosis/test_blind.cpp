// The blind suite: data from a true ship with withheld effects (the diagnosis only sees the CSV
// content and the nominal model), scored against the targets. Writes the score table to
// $SECTAN_BLIND_REPORT (default: blind_scores.md in the working directory).
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/pipeline/diagnose.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <string>
#include <vector>

using namespace sectan::diagnosis;

namespace {

struct blind_case {
    std::string kind; // single | null | pair | triple | outside
    std::vector<truth_effect> effects;
};

std::vector<blind_case> cases() {
    std::vector<blind_case> c;
    auto single = [&](const char* id, const char* p, double small, double large) {
        c.push_back({"single", {{id, {{p, small}}}}});
        c.push_back({"single", {{id, {{p, large}}}}});
    };
    single("current", "c", 0.1, 0.3);
    single("sensor_bias", "b", 0.08, 0.25);
    single("added_mass", "k", 0.15, 0.4);
    single("resistance_scale", "s", 0.05, 0.15);
    single("exponent_shift", "dl", 0.03, 0.1);
    single("linear_damping", "c1", 4000, 15000);
    single("constant_resistance", "r0", 2e4, 8e4);
    single("wind_drag", "k", 80, 300);
    single("engine_lag", "tau", 6, 20);
    single("thrust_scale", "eta", 0.95, 0.85);
    single("time_delay", "tau", 4, 12);
    for (int k = 0; k < 4; ++k) c.push_back({"null", {}});
    c.push_back({"pair", {{"resistance_scale", {{"s", 0.1}}}, {"engine_lag", {{"tau", 15}}}}});
    c.push_back({"pair", {{"current", {{"c", 0.2}}}, {"added_mass", {{"k", 0.3}}}}});
    c.push_back({"pair", {{"constant_resistance", {{"r0", 5e4}}}, {"time_delay", {{"tau", 8}}}}});
    c.push_back({"outside", {{"hump", {{"amplitude", 1.2e5}, {"speed", 7.0}, {"width", 0.4}}}}});
    c.push_back({"outside", {{"hump", {{"amplitude", 8e4}, {"speed", 9.0}, {"width", 0.3}}}}});
    c.push_back({"outside", {{"periodic_force", {{"amplitude", 6e4}, {"period", 240}}}}});
    c.push_back({"outside", {{"run_resistance", {{"spread", 0.08}}}}});
    // Three-term truths (the structure search, pipeline/select.hpp): each term large alone;
    // appended, so the earlier cases keep their seeds (1000 + index).
    // Neither linear_damping nor sensor_bias (at l = 2 one is exactly the other plus a thrust
    // offset, docs/diagnosis.md) nor resistance_scale with thrust_scale absent: linear_damping +
    // wind_drag + engine_lag came out as sensor_bias + the two, sensor_bias + constant_resistance +
    // time_delay as linear_damping + the two, resistance_scale + wind_drag + engine_lag as
    // thrust_scale + the two (equal at steady state: d (1 + s) u^2 = T against d u^2 = eta T).
    c.push_back({"triple", {{"added_mass", {{"k", 0.4}}}, {"wind_drag", {{"k", 300}}}, {"constant_resistance", {{"r0", 8e4}}}}});
    c.push_back({"triple", {{"current", {{"c", 0.3}}}, {"constant_resistance", {{"r0", 8e4}}}, {"time_delay", {{"tau", 12}}}}});
    return c;
}

std::string describe(const blind_case& c) {
    if (c.effects.empty()) return "(none)";
    std::string s;
    for (const auto& e : c.effects) {
        if (!s.empty()) s += " + ";
        s += e.id;
        for (const auto& [k, v] : e.params) {
            char b[48];
            std::snprintf(b, sizeof b, " %s=%g", k.c_str(), v);
            s += b;
        }
    }
    return s;
}

} // namespace

TEST_CASE("blind suite: withheld effects, scored against the targets") {
    const auto all = cases();
    REQUIRE(all.size() >= 30);
    const auto registry = catalogue();
    struct score {
        std::string kind, truth, verdict, params;
        double gap_sigma = 0, shrink = 0, recall = -1, precision = -1, seconds = 0;
        bool right = false, ambiguous = false, eligible = false, params_ok = true;
    };
    std::vector<score> scores;
    for (std::size_t i = 0; i < all.size(); ++i) {
        const auto& bc = all[i];
        synth_config cfg;
        cfg.seed = 1000 + i;
        cfg.effects = bc.effects;
        if (i % 2) { // white + AR(1) (OU, 5 s) noise on odd cases
            cfg.noise_white = 0.03;
            cfg.noise_ar1 = 0.04;
        }
        const double sigma_true = std::hypot(cfg.noise_white, cfg.noise_ar1);
        const auto s = synthesize(cfg);
        // The diagnosis sees only the data and the nominal model.
        diagnose_options o;
        o.jobs = 2;
        const auto t0 = std::chrono::steady_clock::now();
        const auto d = diagnose(cfg.ship, s.data, registry, o);
        score sc;
        sc.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        sc.kind = bc.kind;
        sc.truth = describe(bc);
        sc.verdict = to_string(d.verdict.status);
        for (const auto& e : d.verdict.effects) sc.verdict += " " + e;
        if (!d.verdict.ambiguous_with.empty()) sc.verdict += " (ambiguous with " + std::to_string(d.verdict.ambiguous_with.size()) + ")";
        sc.shrink = d.verdict.shrink;
        // Largest noise-free departure of the truth from the nominal model, in noise sigmas.
        std::size_t region = 0, flagged = 0, both = 0;
        for (std::size_t r = 0; r < s.truth.size(); ++r) {
            std::vector<char> flag(s.truth[r].size(), 0);
            for (const auto& sp : d.spans)
                if (sp.run_index == r) std::fill(flag.begin() + std::ptrdiff_t(sp.first), flag.begin() + std::ptrdiff_t(sp.last + 1), 1);
            for (std::size_t k = 0; k < s.truth[r].size(); ++k) {
                const double g = std::abs(s.truth[r][k] - s.nominal[r][k]);
                sc.gap_sigma = std::max(sc.gap_sigma, g / sigma_true);
                const bool in = g > 2 * sigma_true;
                region += in;
                flagged += flag[k];
                both += in && flag[k];
            }
        }
        if (region) sc.recall = double(both) / double(region);
        if (flagged && region) sc.precision = double(both) / double(flagged);
        std::set<std::string> truth_ids;
        for (const auto& e : bc.effects) truth_ids.insert(e.id);
        const std::set<std::string> top(d.verdict.effects.begin(), d.verdict.effects.end());
        if (bc.kind == "null") sc.right = d.verdict.status == verdict_status::none;
        else if (bc.kind == "outside") sc.right = d.verdict.status == verdict_status::unexplained;
        else {
            sc.eligible = sc.gap_sigma > 5;
            if (d.verdict.status == verdict_status::explained) {
                sc.right = top == truth_ids;
                for (const auto& alt : d.verdict.ambiguous_with)
                    if (!sc.right && std::set<std::string>(alt.begin(), alt.end()) == truth_ids) sc.right = sc.ambiguous = true;
            }
            if (sc.right) {
                // Parameters of the candidate with the true effects: within 10% or 2 stderr.
                for (const auto& c : d.candidates) {
                    const auto ids = c.spec.ids();
                    if (std::set<std::string>(ids.begin(), ids.end()) != truth_ids) continue;
                    const auto keys = c.spec.keys();
                    for (const auto& e : bc.effects)
                        for (const auto& [p, v] : e.params) {
                            const auto it = std::find(keys.begin(), keys.end(), e.id + "." + p);
                            REQUIRE(it != keys.end());
                            const std::size_t q = std::size_t(it - keys.begin());
                            const double err = std::abs(c.params[q] - v);
                            const bool ok = err <= 0.1 * std::abs(v) || err <= 2 * c.stderr_params[q];
                            sc.params_ok = sc.params_ok && ok;
                            char b[96];
                            std::snprintf(b, sizeof b, "%s%s=%.4g+-%.2g", sc.params.empty() ? "" : " ", (e.id + "." + p).c_str(),
                                          c.params[q], c.stderr_params[q]);
                            sc.params += b;
                        }
                    if (sc.ambiguous) sc.shrink = c.shrink;
                    break;
                }
            }
        }
        scores.push_back(sc);
        std::fprintf(stderr, "case %2zu %-8s %-52s -> %-40s %s %.1fs\n", i + 1, sc.kind.c_str(), sc.truth.c_str(),
                     sc.verdict.c_str(), sc.right ? "right" : "WRONG", sc.seconds);
    }

    // Summary against the targets.
    std::size_t eligible = 0, eligible_right = 0, strict = 0, nulls = 0, nulls_right = 0, outs = 0, outs_right = 0,
                right = 0, shrink_ok = 0, params_ok = 0, pairs = 0, pairs_right = 0, triples = 0, triples_right = 0;
    double total_seconds = 0;
    for (const auto& sc : scores) {
        total_seconds += sc.seconds;
        if (sc.kind == "single" && sc.eligible) {
            ++eligible;
            eligible_right += sc.right;
            strict += sc.right && !sc.ambiguous;
        }
        if (sc.kind == "null") { ++nulls; nulls_right += sc.right; }
        if (sc.kind == "outside") { ++outs; outs_right += sc.right; }
        if (sc.kind == "pair") { ++pairs; pairs_right += sc.right; }
        if (sc.kind == "triple") { ++triples; triples_right += sc.right; }
        if ((sc.kind == "single" || sc.kind == "pair" || sc.kind == "triple") && sc.right) {
            ++right;
            shrink_ok += sc.shrink >= 0.8;
            params_ok += sc.params_ok;
        }
    }
    const char* path = std::getenv("SECTAN_BLIND_REPORT");
    std::ofstream out(path ? path : "blind_scores.md");
    out << "| # | kind | truth (withheld) | max gap / sigma | verdict | right | shrink | params (est +- stderr) | params ok | span recall | span precision | s |\n";
    out << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    char b[160];
    for (std::size_t i = 0; i < scores.size(); ++i) {
        const auto& sc = scores[i];
        out << "| " << i + 1 << " | " << sc.kind << " | " << sc.truth << " | ";
        std::snprintf(b, sizeof b, "%.1f", sc.gap_sigma);
        out << b << " | " << sc.verdict << " | " << (sc.right ? (sc.ambiguous ? "yes (ambiguous)" : "yes") : "**no**") << " | ";
        std::snprintf(b, sizeof b, "%.3f", sc.shrink);
        const bool scored = sc.kind == "single" || sc.kind == "pair" || sc.kind == "triple";
        out << (scored ? b : "-") << " | " << (sc.params.empty() ? "-" : sc.params) << " | "
            << (sc.right && scored ? (sc.params_ok ? "yes" : "**no**") : "-") << " | ";
        if (sc.recall >= 0) std::snprintf(b, sizeof b, "%.2f", sc.recall); else std::snprintf(b, sizeof b, "-");
        out << b << " | ";
        if (sc.precision >= 0) std::snprintf(b, sizeof b, "%.2f", sc.precision); else std::snprintf(b, sizeof b, "-");
        out << b << " | ";
        std::snprintf(b, sizeof b, "%.1f", sc.seconds);
        out << b << " |\n";
    }
    out << "\nTargets:\n\n";
    std::snprintf(b, sizeof b, "- single effects with gap > 5 sigma: %zu/%zu right (%.0f%%; %zu with the truth as the top candidate), target >= 95%%\n",
                  eligible_right, eligible, eligible ? 100.0 * double(eligible_right) / double(eligible) : 0.0, strict);
    out << b;
    std::snprintf(b, sizeof b, "- null cases: %zu/%zu `none`\n", nulls_right, nulls);
    out << b;
    std::snprintf(b, sizeof b, "- out-of-catalogue cases: %zu/%zu `unexplained`\n", outs_right, outs);
    out << b;
    std::snprintf(b, sizeof b, "- two-effect cases: %zu/%zu right (scored, no target in the issue)\n", pairs_right, pairs);
    out << b;
    std::snprintf(b, sizeof b, "- three-effect cases: %zu/%zu right, all three terms (target: all)\n", triples_right, triples);
    out << b;
    std::snprintf(b, sizeof b, "- right verdicts with held-out shrink >= 0.8: %zu/%zu\n", shrink_ok, right);
    out << b;
    std::snprintf(b, sizeof b, "- right verdicts with parameters within 10%% or 2 stderr: %zu/%zu\n", params_ok, right);
    out << b;
    std::snprintf(b, sizeof b, "- total diagnosis time %.1f s for %zu cases (4 runs x 3600 samples each, --jobs 2)\n",
                  total_seconds, scores.size());
    out << b;
    out.close();

    CHECK(double(eligible_right) >= 0.95 * double(eligible));
    CHECK(eligible >= 11); // the large magnitude of every effect departs by more than 5 sigma
    CHECK(nulls_right == nulls);
    CHECK(outs_right == outs);
    CHECK(triples >= 2);
    CHECK(triples_right == triples); // every term of a three-term truth recovered
    CHECK(shrink_ok == right);
    CHECK(params_ok == right);
}
