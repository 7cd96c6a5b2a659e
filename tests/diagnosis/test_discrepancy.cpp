// The non-parametric discrepancy (fit/pspline.hpp, fit/discrepancy.hpp): a withheld force of
// known shape lies within the bands; with nothing withheld the bands hold zero; degenerate input
// gets a clear message; the pipeline and the reports carry it.
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/fit/discrepancy.hpp>
#include <sectan/diagnosis/report/json.hpp>
#include <sectan/diagnosis/report/summary.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <cmath>
#include <numbers>
#include <sstream>

using namespace sectan::diagnosis;

namespace {

synth_config trials(std::vector<truth_effect> effects, unsigned long long seed) {
    synth_config c;
    c.effects = std::move(effects);
    c.seed = seed;
    c.samples = 2400;
    return c;
}

/// Share of the fit's grid points whose band holds truth(x).
template <class F>
double coverage(const pspline_fit& f, F truth) {
    std::size_t in = 0;
    for (std::size_t i = 0; i < f.grid.size(); ++i) in += f.lower[i] <= truth(f.grid[i]) && truth(f.grid[i]) <= f.upper[i];
    return double(in) / double(f.grid.size());
}

} // namespace

// Coverage and the share of grid points excluding zero are statistical properties of the
// pointwise bands: checked as means over seeds (one seed in ~7 has a slope error of 2 stderr,
// whose band then excludes zero over a third of the range).
TEST_CASE("a withheld resistance hump is recovered against speed within the band") {
    const double a = 5e4, u0 = 7.5, w = 0.8;
    double cov = 0;
    const std::vector<unsigned long long> seeds{3, 13, 23};
    for (auto seed : seeds) {
        CAPTURE(seed);
        const auto cfg = trials({{"hump", {{"amplitude", a}, {"speed", u0}, {"width", w}}}}, seed);
        const auto s = synthesize(cfg);
        const auto r = fit_discrepancy(cfg.ship, s.data, nullptr);
        REQUIRE(r.speed.fit);
        const auto& f = *r.speed.fit;
        cov += coverage(f, [&](double u) { return -a * std::exp(-std::pow((u - u0) / w, 2)); });
        // The band excludes zero at the hump, and the largest |D| is near it with the right sign.
        const std::size_t k = f.argmax_abs();
        CHECK(std::abs(f.grid[k] - u0) < w);
        CHECK(f.estimate[k] < 0);
        bool hump_found = false;
        for (const auto& [lo, hi] : f.zero_excluded_ranges()) hump_found |= lo <= u0 && u0 <= hi;
        CHECK(hump_found);
        CHECK(r.model == "nominal");
    }
    CHECK(cov / double(seeds.size()) >= 0.9);
}

TEST_CASE("a withheld periodic force is recovered against time within each run's band") {
    const double a = 4e4, period = 900;
    const auto seed = GENERATE(4ull, 14ull, 24ull);
    CAPTURE(seed);
    const auto cfg = trials({{"periodic_force", {{"amplitude", a}, {"period", period}}}}, seed);
    const auto s = synthesize(cfg);
    const auto r = fit_discrepancy(cfg.ship, s.data, nullptr);
    REQUIRE(r.time.size() == s.data.runs.size());
    double cov = 0;
    for (const auto& c : r.time) {
        REQUIRE(c.fit);
        cov += coverage(*c.fit, [&](double t) { return a * std::sin(2 * std::numbers::pi * t / period); });
        CHECK_FALSE(c.fit->zero_excluded_ranges().empty());
    }
    CHECK(cov / double(r.time.size()) >= 0.9);
}

TEST_CASE("with nothing withheld the bands contain zero nearly everywhere, also under AR(1) noise") {
    for (unsigned long long seed : {5ull, 6ull, 15ull, 16ull}) {
        auto cfg = trials({}, seed);
        cfg.noise_white = 0.03;
        cfg.noise_ar1 = 0.04;
        cfg.ar1_time = 8;
        const auto s = synthesize(cfg);
        const auto r = fit_discrepancy(cfg.ship, s.data, nullptr);
        REQUIRE(r.speed.fit);
        CAPTURE(seed);
        CHECK(r.speed.fit->share_excluding_zero() <= 0.1);
        CHECK(r.speed.fit->tau >= 1);
        double excl = 0;
        for (const auto& c : r.time) {
            REQUIRE(c.fit);
            excl += c.fit->share_excluding_zero();
        }
        CHECK(excl / double(r.time.size()) <= 0.1);
    }
}

TEST_CASE("the verdict's effects are taken out: an explained force leaves no discrepancy") {
    // linear_damping withheld, and its fitted candidate given to the discrepancy.
    const double c1 = 2e4;
    double cov = 0, share = 0;
    const std::vector<unsigned long long> seeds{7, 17, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29};
    for (auto seed : seeds) {
        CAPTURE(seed);
        const auto cfg = trials({{"linear_damping", {{"c1", c1}}}}, seed);
        const auto s = synthesize(cfg);
        const auto nominal = fit_discrepancy(cfg.ship, s.data, nullptr);
        REQUIRE(nominal.speed.fit);
        cov += coverage(*nominal.speed.fit, [&](double u) { return -c1 * u; });
        CHECK(nominal.speed.fit->share_excluding_zero() > 0.5);
        candidate_result c;
        c.spec.effects = {catalogue().resolve("linear_damping")};
        c.usable = true;
        c.params = {c1};
        c.u0 = s.u0;
        const auto with = fit_discrepancy(cfg.ship, s.data, &c);
        REQUIRE(with.speed.fit);
        CHECK(with.model == "linear_damping");
        share += with.speed.fit->share_excluding_zero();
    }
    CHECK(cov / double(seeds.size()) >= 0.85);
    CHECK(share / double(seeds.size()) <= 0.15);
}

TEST_CASE("degenerate input gets a clear message, not NaN") {
    const std::vector<double> five{1, 2, 3, 4, 5};
    CHECK(input_error_of([&] { (void)fit_pspline(five, five, {}, "speed (m/s)"); }) ==
          "discrepancy against speed (m/s): 5 points, at least 12 are needed");
    const std::vector<double> same(20, 3.5), y(20, 1.0);
    CHECK(input_error_of([&] { (void)fit_pspline(same, y, {}, "speed (m/s)"); }) ==
          "discrepancy against speed (m/s): all 20 points at 3.5: nothing to fit a curve along");
    std::vector<double> x(20), bad(20, 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = double(i);
    bad[4] = NAN;
    CHECK(input_error_of([&] { (void)fit_pspline(x, bad, {}, "time (s)"); }) ==
          "discrepancy against time (s): point 4 is not finite (x 4, y nan)");
    // In fit_discrepancy a curve that cannot be fitted carries the reason; the others are fitted.
    auto cfg = trials({}, 8);
    auto s = synthesize(cfg);
    s.data.runs[1].t.resize(100), s.data.runs[1].speed.resize(100), s.data.runs[1].thrust.resize(100);
    const auto r = fit_discrepancy(cfg.ship, s.data, nullptr);
    CHECK(r.speed.fit);
    CHECK_FALSE(r.time[1].fit);
    CHECK(r.time[1].note == "discrepancy against time (s) in run '2': 3 points, at least 12 are needed");
    CHECK(r.time[0].fit);
}

TEST_CASE("run_diagnosis fits the discrepancy when unexplained; JSON and summary report it") {
    auto cfg = trials({{"hump", {{"amplitude", 5e4}, {"speed", 7.5}, {"width", 0.8}}}}, 9);
    cfg.samples = 1500;
    const auto s = synthesize(cfg);
    diagnosis_options o;
    o.effects = {"sensor_bias"};
    o.pairs = false;
    const auto r = run_diagnosis(cfg.ship, s.data, o);
    REQUIRE(r.verdict().status == verdict_status::unexplained);
    REQUIRE(r.discrepancy);
    const auto j = to_json(r);
    CHECK(j["discrepancy"]["fitted"] == true);
    CHECK(j["discrepancy"]["model"] == "nominal");
    CHECK(j["discrepancy"]["against_speed"]["grid"].size() == 101);
    CHECK(j["discrepancy"]["against_time"].size() == s.data.runs.size());
    std::ostringstream out;
    print_summary(r, out);
    CHECK(out.str().find("discrepancy of the nominal model against speed: max |D| ") != std::string::npos);
    CHECK(out.str().find("band excludes zero on ") != std::string::npos);
    o.discrepancy.enabled = false;
    const auto off = run_diagnosis(cfg.ship, s.data, o);
    CHECK_FALSE(off.discrepancy);
    CHECK(to_json(off)["discrepancy"]["fitted"] == false);
}
