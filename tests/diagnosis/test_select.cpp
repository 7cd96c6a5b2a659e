// The structure search (pipeline/select.hpp) on scripted scores: the standard error of the
// held-out RMS, the forward steps, the backward check, the guards, the one-standard-error rule
// and the fit bound. The fitter is a table (no Ceres fit), so every number is known.
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/pipeline/diagnose.hpp>
#include <sectan/diagnosis/pipeline/select.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <vector>

using namespace sectan::diagnosis;

namespace {

std::string key_of(const candidate_spec& s) {
    std::string k;
    for (const auto& id : s.ids()) k += (k.empty() ? "" : "+") + id;
    return k;
}

/// A scored candidate of `spec` with held-out RMS `rms` (two runs at rms*(1 -+ spread)).
candidate_result scored(const candidate_spec& spec, double rms, double spread = 0.02) {
    candidate_result c;
    c.spec = spec;
    c.usable = true;
    c.params.assign(spec.size(), 1.0);
    c.stderr_params.assign(spec.size(), 0.1);
    c.heldout_run_rms = {rms * (1 - spread), rms * (1 + spread)};
    c.heldout_rms = std::sqrt(0.5 * (c.heldout_run_rms[0] * c.heldout_run_rms[0] + c.heldout_run_rms[1] * c.heldout_run_rms[1]));
    c.bic = 1000 * std::log(rms) + double(spec.effects.size()); // 1.7% lower RMS: BIC lower by more than 10
    c.shrink = 0.5;
    c.residual_spans = 1;
    return c;
}

struct scripted {
    std::vector<effect_ptr> pool;
    std::map<std::string, double> rms; ///< by key; unscripted keys score 2.0
    std::vector<std::string> fitted;
    candidate_spec spec(std::initializer_list<int> idx) const {
        candidate_spec s;
        for (int i : idx) s.effects.push_back(pool[std::size_t(i)]);
        return s;
    }
    structure_fitter fitter() {
        return [this](const std::vector<candidate_spec>& specs, const std::vector<std::vector<double>>& warm) {
            std::vector<candidate_result> out;
            for (std::size_t i = 0; i < specs.size(); ++i) {
                REQUIRE(warm[i].size() == specs[i].size()); // warm start for every parameter
                const auto k = key_of(specs[i]);
                fitted.push_back(k);
                out.push_back(scored(specs[i], rms.count(k) ? rms.at(k) : 2.0));
            }
            return out;
        };
    }
};

} // namespace

TEST_CASE("structure search: standard error of the held-out RMS from the per-run spread") {
    candidate_result c;
    c.heldout_run_rms = {1.0, 2.0};
    c.heldout_rms = std::sqrt(2.5);
    // e = {1, 4}, MSE 2.5; se(MSE)^2 = 2/1 * (0.25*2.25 + 0.25*2.25) = 2.25; se(RMS) = 1.5 / (2 sqrt(2.5)).
    CHECK(heldout_rms_se(c, {1.0, 1.0}) == Approx(1.5 / (2 * std::sqrt(2.5))));
    // Weights: run 2 three times as long; MSE = (1 + 12) / 4 = 3.25.
    c.heldout_rms = std::sqrt(3.25);
    const double v = 2 * (0.0625 * 2.25 * 2.25 + 0.5625 * 0.75 * 0.75);
    CHECK(heldout_rms_se(c, {1.0, 3.0}) == Approx(std::sqrt(v) / (2 * std::sqrt(3.25))));
    c.heldout_run_rms = {1.0};
    CHECK(heldout_rms_se(c, {1.0}) == 0); // one run: no spread
}

TEST_CASE("structure search: forward steps, backward check, one-standard-error rule, bound") {
    const auto reg = catalogue();
    scripted t;
    for (int i = 0; i < 4; ++i) t.pool.push_back(reg.fixed()[std::size_t(i)]);
    const std::string A = t.pool[0]->id(), B = t.pool[1]->id(), C = t.pool[2]->id(), D = t.pool[3]->id();
    std::vector<candidate_result> known = {scored(t.spec({0}), 1.0), scored(t.spec({1}), 1.2), scored(t.spec({2}), 1.3),
                                           scored(t.spec({3}), 1.4), scored(t.spec({0, 1}), 0.6)};
    t.rms = {{A + "+" + B + "+" + C, 0.30}, {A + "+" + B + "+" + D, 0.50}, {B + "+" + C, 0.55}, {A + "+" + C, 0.9},
             {A + "+" + B + "+" + C + "+" + D, 0.295}};
    diagnose_options opt;
    opt.max_terms = 4;
    const auto path = search_structure(
        known, t.pool, opt, {1.0, 1.0}, [](const candidate_result&, const candidate_result&) { return std::string(); },
        [](const candidate_result&) { return true; }, t.fitter());
    REQUIRE(path.steps.size() == 4);
    CHECK(path.steps[0].model.spec.ids() == std::vector<std::string>{A});
    // The backward check: dropping A from A+B+C beats the pair A+B, which it replaces.
    CHECK(path.steps[1].model.spec.ids() == std::vector<std::string>{B, C});
    CHECK(path.steps[1].backward);
    CHECK(path.steps[2].model.spec.ids() == std::vector<std::string>{A, B, C});
    CHECK(path.steps[3].model.spec.size() == 4);
    // Fits: m = 3 forward A+B+C, A+B+D and backward B+C, A+C; m = 4 forward A+B+C+D and backward
    // B+C+D, A+C+D (A+B+D cached): 7 <= (4 - 2) * 4.
    CHECK(path.fits == 7);
    CHECK(t.fitted.size() == 7);
    CHECK(path.max_fits == 8);
    // Lowest RMS: four terms (0.295); three terms (0.300) are within its one standard error.
    for (const auto& s : path.steps) CHECK(s.admissible);
    const double se4 = heldout_rms_se(path.steps[3].model, {1.0, 1.0});
    CHECK(se4 > 0.005);
    CHECK(path.threshold == Approx(path.steps[3].model.heldout_rms + se4));
    CHECK(path.chosen == 2);
    CHECK(path.steps[2].chosen);
    CHECK_FALSE(path.steps[3].chosen);
}

TEST_CASE("structure search: guards decide what may be chosen; a noise-level model stops the path") {
    const auto reg = catalogue();
    scripted t;
    for (int i = 0; i < 3; ++i) t.pool.push_back(reg.fixed()[std::size_t(i)]);
    const std::string A = t.pool[0]->id(), B = t.pool[1]->id(), C = t.pool[2]->id();
    std::vector<candidate_result> known = {scored(t.spec({0}), 1.0), scored(t.spec({1}), 1.2), scored(t.spec({2}), 1.3),
                                           scored(t.spec({0, 1}), 0.6)};
    t.rms = {{A + "+" + B + "+" + C, 0.3}};
    diagnose_options opt; // max_terms 3
    SECTION("pair rejected, triple insignificant: the single is chosen") {
        auto insignificant = t.fitter();
        structure_fitter fit = [&](const auto& specs, const auto& warm) {
            auto out = insignificant(specs, warm);
            for (auto& c : out) c.stderr_params.back() = 1.0; // |1| < 2 stderr
            return out;
        };
        const auto path = search_structure(
            known, t.pool, opt, {1.0, 1.0}, [](const candidate_result&, const candidate_result&) { return std::string("no"); },
            [](const candidate_result&) { return true; }, fit);
        REQUIRE(path.steps.size() == 3);
        CHECK_FALSE(path.steps[1].admissible);
        CHECK(path.steps[1].rejection == "no");
        CHECK_FALSE(path.steps[2].admissible);
        CHECK(path.steps[2].rejection.find("not significant") != std::string::npos);
        CHECK(path.chosen == 0);
    }
    SECTION("the triple's BIC is compared with the last admissible step (the single)") {
        const auto path = search_structure(
            known, t.pool, opt, {1.0, 1.0}, [](const candidate_result&, const candidate_result&) { return std::string("no"); },
            [](const candidate_result&) { return true; }, t.fitter());
        REQUIRE(path.steps.size() == 3);
        CHECK(path.steps[2].admissible);
        CHECK(path.chosen == 2);
    }
    SECTION("extend() false after the pair: no forward fits") {
        const auto path = search_structure(
            known, t.pool, opt, {1.0, 1.0}, [](const candidate_result&, const candidate_result&) { return std::string(); },
            [](const candidate_result& c) { return c.spec.effects.size() < 2; }, t.fitter());
        CHECK(path.steps.size() == 2);
        CHECK(path.fits == 0);
        CHECK(t.fitted.empty());
        CHECK(path.chosen == 1);
    }
    SECTION("max_terms = 1: the best single only") {
        opt.max_terms = 1;
        const auto path = search_structure(
            known, t.pool, opt, {1.0, 1.0}, [](const candidate_result&, const candidate_result&) { return std::string(); },
            [](const candidate_result&) { return true; }, t.fitter());
        CHECK(path.steps.size() == 1);
        CHECK(path.chosen == 0);
    }
}

TEST_CASE("structure search in diagnose(): within its bound, progress monotone with a fixed total") {
    synth_config cfg;
    cfg.runs = 4;
    cfg.samples = 1500;
    cfg.seed = 77;
    cfg.effects = {{"resistance_scale", {{"s", 0.15}}}, {"wind_drag", {{"k", 300}}}, {"engine_lag", {{"tau", 20}}}};
    const auto s = synthesize(cfg);
    diagnose_options o;
    o.jobs = 2;
    std::vector<std::pair<std::size_t, std::size_t>> ticks;
    std::mutex m;
    o.progress = [&](std::size_t done, std::size_t total) {
        std::lock_guard lock(m);
        ticks.emplace_back(done, total);
    };
    const auto d = diagnose(cfg.ship, s.data, catalogue(), o);
    REQUIRE(!ticks.empty());
    for (std::size_t i = 1; i < ticks.size(); ++i) {
        CHECK(ticks[i].second == ticks[0].second);
        CHECK(ticks[i].first >= ticks[i - 1].first);
    }
    CHECK(ticks.back().first == ticks.back().second);
    REQUIRE(d.structure.steps.size() == 3); // the pair leaves spans: the path reaches three terms
    CHECK(d.structure.fits > 0);
    CHECK(d.structure.fits <= d.structure.max_fits);
    const auto* c = d.structure.chosen_step();
    REQUIRE(c != nullptr);
    // The verdict rests on the chosen step.
    CHECK(d.verdict.effects == c->model.spec.ids());
}
