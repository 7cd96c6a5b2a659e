// End-to-end diagnosis on small generated data sets and the pinned report schema.
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/pipeline/diagnose.hpp>
#include <sectan/diagnosis/report/json.hpp>
#include <sectan/diagnosis/report/summary.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <sstream>

using namespace sectan::diagnosis;

namespace {

synth_result small(std::vector<truth_effect> effs, unsigned long long seed, bool wind = true) {
    synth_config c;
    c.runs = 4;
    c.samples = 1500;
    c.seed = seed;
    c.effects = std::move(effs);
    auto s = synthesize(c);
    if (!wind) {
        s.data.has_wind = false;
        for (auto& r : s.data.runs) r.wind.clear();
    }
    return s;
}

} // namespace

TEST_CASE("nominal data: verdict none, no spans") {
    const auto s = small({}, 21);
    const auto d = diagnose(synth_config{}.ship, s.data, catalogue(), {});
    CHECK(d.verdict.status == verdict_status::none);
    CHECK(d.spans.empty());
    CHECK(d.noise.sigma == Approx(0.05).epsilon(0.08));
}

TEST_CASE("thrust_scale: explained, parameter recovered, report schema") {
    const auto s = small({{"thrust_scale", {{"eta", 0.9}}}}, 22);
    diagnose_options o;
    o.jobs = 2;
    std::size_t calls = 0, first_total = 0, last_total = 0, last_done = 0;
    bool monotone = true;
    o.progress = [&](std::size_t done, std::size_t total) { // total fixed from the start, done never back
        if (!calls++) first_total = total;
        monotone = monotone && done > last_done && done <= total;
        last_done = done;
        last_total = total;
    };
    const auto d = diagnose(synth_config{}.ship, s.data, catalogue(), o);
    REQUIRE(d.verdict.status == verdict_status::explained);
    CHECK(d.verdict.effects == std::vector<std::string>{"thrust_scale"});
    CHECK(d.verdict.params.at("thrust_scale.eta") == Approx(0.9).epsilon(0.01));
    CHECK(d.verdict.shrink > 0.8);
    CHECK(monotone);
    CHECK(first_total == last_total);
    CHECK(last_done == last_total);
    CHECK(calls >= 11);
    const std::size_t singles = catalogue().defaults(s.data).size() - d.skipped.size();
    // Pairs and the structure search's fits counted from the start.
    CHECK(last_total == singles + detail::max_pairs(singles, o.pair_anchors) + max_structure_fits(singles, o.max_terms));
    CHECK_FALSE(d.spans.empty());
    const auto j = to_json(d);
    CHECK(j["schema"] == "sectan.diagnosis/1");
    for (const char* k : {"noise_sigma", "nominal", "spans", "resistance_residual", "candidates", "verdict"})
        CHECK(j.contains(k));
    CHECK(j["nominal"].contains("rms"));
    CHECK(j["nominal"].contains("gap"));
    for (const char* k : {"run", "t_start", "t_end", "speed_min", "speed_max", "phase", "mean_gap", "max_gap"})
        CHECK(j["spans"][0].contains(k));
    for (const char* k : {"speed_lo", "speed_hi", "force_residual", "relative", "significant"})
        CHECK(j["resistance_residual"][0].contains(k));
    for (const char* k : {"effects", "params", "stderr", "heldout_rms", "heldout_gap", "shrink", "delta_bic"})
        CHECK(j["candidates"][0].contains(k));
    CHECK(j["candidates"][0]["params"].contains("thrust_scale.eta"));
    for (std::size_t i = 1; i < j["candidates"].size(); ++i)
        CHECK(j["candidates"][i - 1]["heldout_rms"].get<double>() <= j["candidates"][i]["heldout_rms"].get<double>());
    for (const char* k : {"status", "effects", "params", "shrink"}) CHECK(j["verdict"].contains(k));
    std::ostringstream out;
    print_summary(d, out);
    CHECK(out.str().find("verdict: explained by thrust_scale") != std::string::npos);
}

TEST_CASE("--effects restricts the candidates; a missing channel is skipped with a reason") {
    const auto s = small({{"constant_resistance", {{"r0", 6e4}}}}, 23, /*wind*/ false);
    diagnose_options o;
    o.effects = {"constant_resistance", "wind_drag", "sensor_bias"};
    const auto d = diagnose(synth_config{}.ship, s.data, catalogue(), o);
    REQUIRE(d.skipped.size() == 1);
    CHECK(d.skipped[0].id == "wind_drag");
    CHECK(d.skipped[0].reason == "no 'wind' column");
    CHECK(d.candidates.size() >= 2);
    CHECK(d.verdict.effects == std::vector<std::string>{"constant_resistance"});
    o.effects = {"nonsense"};
    CHECK_THROWS_AS(diagnose(synth_config{}.ship, s.data, catalogue(), o), sectan::input_error);
}

TEST_CASE("an out-of-catalogue hump is not attributed") {
    const auto s = small({{"hump", {{"amplitude", 1.2e5}, {"speed", 7.0}, {"width", 0.4}}}}, 24);
    const auto d = diagnose(synth_config{}.ship, s.data, catalogue(), {});
    CHECK(d.verdict.status == verdict_status::unexplained);
    CHECK_FALSE(d.spans.empty());
    CHECK_FALSE(d.candidates.empty()); // the best candidate is still reported
}

TEST_CASE("degenerate data gives a verdict or a sectan error, never a crash") {
    auto make = [](double thrust, double speed, double dt) {
        trial_data d;
        d.source = "degenerate";
        for (int r = 0; r < 2; ++r) {
            run_data run;
            run.label = std::to_string(r);
            for (int i = 0; i < 40; ++i) {
                run.t.push_back(dt * i);
                run.thrust.push_back(thrust);
                run.speed.push_back(speed + 0.01 * ((i * 7919) % 13 - 6));
            }
            d.runs.push_back(run);
        }
        return d;
    };
    const nominal_model m = synth_config{}.ship;
    for (const auto& d : {make(0, 0, 1), make(1e6, 8, 1), make(1e6, 8, 1e4), make(0, -3, 1), make(1e9, 0.5, 0.01)}) {
        try {
            const auto r = diagnose(m, d, catalogue(), {});
            CHECK((r.verdict.status == verdict_status::none || r.verdict.status == verdict_status::explained || r.verdict.status == verdict_status::unexplained));
        } catch (const sectan::error& e) {
            CHECK(std::string(e.what()).size() > 0);
        }
    }
}
