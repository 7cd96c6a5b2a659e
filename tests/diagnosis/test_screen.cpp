// Screening before the fit (data/screen.hpp) and the refusals (data/admissible.hpp): a dropout,
// a spike, a frozen speed and a gap are excluded and reported, clean data loses nothing, the
// verdict equals the clean data's, keep_outliers keeps them; epoch timestamps change nothing.
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/diagnosis.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <filesystem>
#include <string>
#include <vector>

using namespace sectan::diagnosis;

namespace {

synth_config lag_trials() {
    synth_config c;
    c.effects = {{"engine_lag", {{"tau", 15}}}};
    c.samples = 1200;
    c.seed = 5;
    return c;
}

/// Rows [a, b) of r removed.
void drop_rows(run_data& r, std::size_t a, std::size_t b) {
    auto cut = [&](std::vector<double>& v) {
        if (!v.empty()) v.erase(v.begin() + std::ptrdiff_t(a), v.begin() + std::ptrdiff_t(b));
    };
    cut(r.t), cut(r.thrust), cut(r.speed), cut(r.heading), cut(r.wind);
    for (auto& [name, v] : r.channels) cut(v);
}

/// The clean trials with one dropout (run 1), one thrust spike (run 2), a frozen speed for 40
/// samples (run 3) and a 150-sample gap (run 4).
trial_data dirty(const trial_data& clean) {
    trial_data d = clean;
    d.runs[0].speed[300] = -999;
    d.runs[1].thrust[500] = 1e7;
    for (std::size_t i = 701; i < 741; ++i) d.runs[2].speed[i] = d.runs[2].speed[700];
    drop_rows(d.runs[3], 600, 750);
    return d;
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

} // namespace

TEST_CASE("clean synthetic trials lose nothing in screening") {
    const auto s = synthesize(lag_trials());
    screening found;
    const auto out = screen_trials(s.data, false, found);
    CHECK(found.samples.empty());
    REQUIRE(out.runs.size() == s.data.runs.size());
    for (std::size_t k = 0; k < out.runs.size(); ++k) CHECK(out.runs[k].speed == s.data.runs[k].speed);
}

TEST_CASE("dropout, spike, frozen speed and gap are excluded and reported") {
    const auto clean = synthesize(lag_trials()).data;
    const auto bad = dirty(clean);
    screening found;
    const auto out = screen_trials(bad, false, found);
    for (const auto& e : found.samples) UNSCOPED_INFO(e.run << " t=" << e.t << " " << e.column << " " << e.reason);
    REQUIRE(found.samples.size() == 1 + 1 + 40 + 1);
    const auto& e0 = found.samples[0];
    CHECK(e0.run == "1");
    CHECK(e0.column == "speed");
    CHECK(e0.value == -999);
    CHECK(e0.t == clean.runs[0].t[300]);
    CHECK(has(e0.reason, "spike or dropout"));
    CHECK(found.action(e0) == std::string("excluded"));
    CHECK(found.samples[1].column == "thrust");
    CHECK(found.samples[1].t == clean.runs[1].t[500]);
    for (std::size_t q = 2; q < 42; ++q) {
        CHECK(found.samples[q].run == "3");
        CHECK(has(found.samples[q].reason, "frozen sensor"));
        CHECK(found.samples[q].t == clean.runs[2].t[699 + q]);
    }
    const auto& gap = found.samples[42];
    CHECK(gap.run == "4");
    CHECK(gap.column == "t");
    CHECK(gap.t == clean.runs[3].t[599]);
    CHECK(found.action(gap) == std::string("split"));
    CHECK(has(gap.reason, "the run is split here"));
    CHECK(found.excluded() == 42);
    // Run 4 is split at the gap; the others lost exactly the bad rows.
    REQUIRE(out.runs.size() == 5);
    CHECK(out.runs[0].size() == 1199);
    CHECK(out.runs[2].size() == 1200 - 40);
    CHECK(out.runs[3].label == "4");
    CHECK(out.runs[4].label == "4#2");
    CHECK(out.runs[3].size() == 600);
    CHECK(out.runs[4].size() == 450);
    CHECK(out.runs[4].t.front() == 0.0);
    CHECK(out.runs[4].t_offset == clean.runs[3].t[750]);

    screening kept;
    const auto same = screen_trials(bad, true, kept);
    CHECK(kept.samples.size() == found.samples.size());
    CHECK(kept.excluded() == 0);
    CHECK(kept.action(kept.samples[0]) == std::string("kept"));
    REQUIRE(same.runs.size() == 4);
    CHECK(same.runs[0].speed[300] == -999);
}

TEST_CASE("the verdict on screened data equals the clean data's; keep_outliers keeps them") {
    const auto clean = synthesize(lag_trials()).data;
    diagnosis_options o;
    o.effects = {"engine_lag", "added_mass", "resistance_scale"};
    o.jobs = 2;
    const auto want = run_diagnosis(lag_trials().ship, clean, o);
    REQUIRE(want.verdict().status == verdict_status::explained);
    REQUIRE(want.verdict().effects == std::vector<std::string>{"engine_lag"});
    const auto got = run_diagnosis(lag_trials().ship, dirty(clean), o);
    CHECK(got.verdict().status == want.verdict().status);
    CHECK(got.verdict().effects == want.verdict().effects);
    CHECK(got.screened.excluded() == 42);
    CHECK(std::abs(got.verdict().params.at("engine_lag.tau") - want.verdict().params.at("engine_lag.tau")) < 1.0);
    const auto json = to_json(got);
    CHECK(json.at("excluded_count") == 42);
    CHECK(json.at("excluded_samples").at(0).at("value") == -999);
    CHECK(json.at("excluded_samples").at(0).at("run") == "1");
    // Kept, the dropout reaches the refusal of negative speeds (astern) before any work.
    o.keep_outliers = true;
    const auto kept = dirty(clean);
    CHECK_THROWS_AS((void)run_diagnosis(lag_trials().ship, kept, o), sectan::input_error);
    CHECK_THROWS_WITH((void)run_diagnosis(lag_trials().ship, kept, o), Catch::Contains("run '1' has negative speed -999 m/s at t = "));
}

TEST_CASE("epoch timestamps give the same diagnosis") {
    auto data = synthesize(lag_trials()).data;
    const auto dir = std::filesystem::temp_directory_path();
    const std::string plain = (dir / "sectan_screen_plain.csv").string(), epoch = (dir / "sectan_screen_epoch.csv").string();
    write_trial_csv(data, plain);
    for (auto& r : data.runs) r.t_offset = 1.7e9 + 3600.0 * double(&r - data.runs.data());
    write_trial_csv(data, epoch);
    diagnosis_options o;
    o.effects = {"engine_lag", "added_mass"};
    o.jobs = 2;
    const auto want = run_diagnosis(lag_trials().ship, read_trial_csv(plain), o);
    const auto got = run_diagnosis(lag_trials().ship, read_trial_csv(epoch), o);
    CHECK(got.verdict().status == want.verdict().status);
    CHECK(got.verdict().effects == want.verdict().effects);
    CHECK(got.verdict().params.at("engine_lag.tau") == Approx(want.verdict().params.at("engine_lag.tau")).epsilon(1e-6));
    CHECK(to_json(got).at("run_time_offsets").at("2") == 1.7e9 + 3600.0);
    std::filesystem::remove(plain);
    std::filesystem::remove(epoch);
}
