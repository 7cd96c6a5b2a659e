// Channel force terms, holdout validation, ambiguity and the HTML report on generated data
// (the real KVLCC2 campaign is the `real-data` test next to this one).
#include <ceres/ceres.h>
#undef CHECK // glog's CHECK would replace Catch's
#include "sectan_catch.hpp"

#include <sectan/diagnosis/diagnosis.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

using namespace sectan::diagnosis;

namespace {

const nominal_model ship{1000.0, 50.0, 2.0, 1.0};

/// Truth: mass*u' + d*u^2 = T + k_true*g(x(t), y(t), u), x = A sin(2 pi t/300) continuous in time,
/// y = 2x + tiny noise (a channel correlated with x), integrated by small RK4 steps here
/// (independently of simulate.hpp), plus white measurement noise.
trial_data make_data(const std::vector<double>& amplitudes, double k_true, unsigned seed, bool speed_term = false,
                     double noise = 0.004) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    trial_data data;
    data.source = "synthetic";
    data.channel_names = {"x", "y"};
    const double T = 200.0, dt = 0.5;
    const std::size_t samples = 1200;
    for (std::size_t k = 0; k < amplitudes.size(); ++k) {
        run_data r;
        r.label = "run" + std::to_string(k + 1);
        const double A = amplitudes[k];
        auto x_of = [&](double t) { return A * std::sin(2 * std::numbers::pi * t / 300.0 + 0.3 * double(k)); };
        auto accel = [&](double t, double u) {
            const double x = x_of(t);
            const double g = speed_term ? x * x * u * u : x * x;
            return (T + k_true * g - ship.d * u * std::abs(u)) / ship.mass;
        };
        double u = 2.0, t = 0.0;
        for (std::size_t i = 0; i < samples; ++i) {
            r.t.push_back(t);
            r.thrust.push_back(T);
            r.speed.push_back(u + noise * n01(rng));
            const double x = x_of(t);
            r.channels["x"].push_back(x);
            r.channels["y"].push_back(2 * x + 1e-4 * n01(rng));
            const int sub = 50;
            const double h = dt / sub;
            for (int s = 0; s < sub; ++s) {
                const double k1 = accel(t, u), k2 = accel(t + h / 2, u + h / 2 * k1),
                             k3 = accel(t + h / 2, u + h / 2 * k2), k4 = accel(t + h, u + h * k3);
                u += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
                t += h;
            }
            t = double(i + 1) * dt; // no drift of the sample clock
        }
        data.runs.push_back(std::move(r));
    }
    return data;
}

/// Writes data in the CSV layout of the CLI (for the command-line tests).
void write_csv(const trial_data& d, const std::string& path) {
    std::ofstream f(path);
    f << "run,t,thrust,speed,x,y\n";
    f.precision(10);
    for (const auto& r : d.runs)
        for (std::size_t i = 0; i < r.size(); ++i)
            f << r.label << ',' << r.t[i] << ',' << r.thrust[i] << ',' << r.speed[i] << ',' << r.channels.at("x")[i]
              << ',' << r.channels.at("y")[i] << '\n';
}

std::string input_error_of(const std::string& id) {
    try {
        (void)parse_channel_term(id);
    } catch (const sectan::input_error& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST_CASE("channel term grammar: parse, canonical id, errors naming the column") {
    const auto a = parse_channel_term("force:v*r");
    REQUIRE(a.factors.size() == 2);
    CHECK(a.factors[0].name == "v");
    CHECK(a.factors[1].name == "r");
    CHECK(a.id() == "force:v*r");
    CHECK_FALSE(a.has_speed());

    const auto b = parse_channel_term("force:delta^2*speed^2");
    REQUIRE(b.factors.size() == 2);
    CHECK(b.factors[0].power == 2);
    CHECK(b.factors[1].is_speed());
    CHECK(b.has_speed());
    CHECK(b.id() == "force:delta^2*speed^2");

    const auto c = parse_channel_term("force:wind*|wind|");
    REQUIRE(c.factors.size() == 2);
    CHECK(c.factors[1].abs);
    CHECK(c.id() == "force:wind*|wind|");

    CHECK(input_error_of("force:").find("column 7") != std::string::npos);
    CHECK(input_error_of("force:v**r").find("column 9") != std::string::npos);
    CHECK(input_error_of("force:v^0").find("outside 1..8") != std::string::npos);
    CHECK(input_error_of("force:v^x").find("integer exponent") != std::string::npos);
    CHECK(input_error_of("force:|v").find("closing '|'") != std::string::npos);
    CHECK(input_error_of("force:v+r").find("expected '*'") != std::string::npos);
    CHECK(input_error_of("forc:v").find("does not start") != std::string::npos);
}

TEST_CASE("registry: the grammar resolves, unknown ids still fail, generator proposes singles and products") {
    const auto reg = catalogue_with_channels();
    CHECK(reg.resolve("force:v*r")->id() == "force:v*r");
    CHECK(reg.resolve("force:v*r")->param_names() == std::vector<std::string>{"k"});
    CHECK(reg.resolve("added_mass")->id() == "added_mass");
    CHECK_THROWS_AS(reg.resolve("warp"), sectan::input_error);
    CHECK_THROWS_AS(reg.resolve("force:v^"), sectan::input_error);

    auto data = make_data({1.0}, 0.0, 1);
    data.channel_names.push_back("z");
    data.runs[0].channels["z"] = data.runs[0].channels["x"];
    const auto terms = generate_channel_terms(data);
    std::vector<std::string> ids;
    for (const auto& t : terms) ids.push_back(t.id());
    CHECK(ids.size() == 3 * 3 + 3); // x, x^2, x*|x| per channel; x*y, x*z, y*z
    for (const char* id : {"force:x", "force:y^2", "force:z*|z|", "force:x*y", "force:y*z"})
        CHECK(std::find(ids.begin(), ids.end(), id) != ids.end());
    channel_term_options only;
    only.channels = {"x"};
    only.speed_scaled = true;
    CHECK(generate_channel_terms(data, only).size() == 4);
    only.channels = {"nope"};
    CHECK_THROWS_AS(generate_channel_terms(data, only), sectan::input_error);
    CHECK(reg.defaults(data).size() == catalogue().fixed().size() + 12);
}

TEST_CASE("channel force: value, speed dependence, skip reasons") {
    auto data = make_data({1.0}, 0.0, 2);
    data.channel_names.push_back("c");
    data.runs[0].channels["c"] = std::vector<double>(data.runs[0].size(), 3.0);
    const auto& run = data.runs[0];
    const effects::channel_force f(parse_channel_term("force:x*y*speed^2"));
    const double k = 2.5;
    for (std::size_t i : {std::size_t(0), std::size_t(7), std::size_t(8), std::size_t(300)}) {
        const double expect = k * run.channels.at("x")[i] * run.channels.at("y")[i] * 1.7 * 1.7;
        CHECK(f.force(&k, 1.7, run, i) == Approx(expect));
        const jet kj(k, 0), uj(1.7, 1);
        // d/du of k*x*y*u^2 is 2*k*x*y*u.
        CHECK(f.force(&kj, uj, run, i).v[1] == Approx(2 * expect / 1.7));
    }
    CHECK_FALSE(f.skip_reason(data).has_value());
    const effects::channel_force missing(parse_channel_term("force:q"));
    REQUIRE(missing.skip_reason(data).has_value());
    CHECK(missing.skip_reason(data)->find("no column 'q'") != std::string::npos);
    const effects::channel_force constant(parse_channel_term("force:c^2"));
    REQUIRE(constant.skip_reason(data).has_value());
    CHECK(constant.skip_reason(data)->find("constant_resistance") != std::string::npos);
    // The same effect on a second data set: the column cache follows the run.
    auto other = make_data({0.3}, 0.0, 3);
    CHECK(f.force(&k, 1.0, other.runs[0], 0) ==
          Approx(k * other.runs[0].channels.at("x")[0] * other.runs[0].channels.at("y")[0]));
}

TEST_CASE("a withheld channel force is found, recovered, and the correlated twin flagged ambiguous") {
    const double k_true = -40.0;
    const auto data = make_data({0.5, 1.0, 0.8}, k_true, 11);
    diagnosis_options o;
    o.registry = catalogue_with_channels();
    o.jobs = 2;
    o.effects = {"force:x^2", "force:y^2", "force:x", "force:x*|x|", "constant_resistance", "added_mass"};
    const auto r = run_diagnosis(ship, data, o);
    const auto& d = r.findings;
    REQUIRE(d.verdict.status == verdict_status::explained);
    REQUIRE(!d.candidates.empty());
    const auto& best = d.candidates.front();
    // x^2 and y^2 = 4 x^2 are the same force: either may win, with the matching scale.
    const auto id = best.spec.ids().at(0);
    REQUIRE((id == "force:x^2" || id == "force:y^2"));
    const double k_expect = id == "force:x^2" ? k_true : k_true / 4;
    CHECK(std::abs(best.params[0] - k_expect) <= std::max(0.1 * std::abs(k_expect), 2 * best.stderr_params[0]));
    CHECK(best.shrink > 0.8);

    const std::string twin = id == "force:x^2" ? "force:y^2" : "force:x^2";
    bool flagged = false;
    for (const auto& ids : d.verdict.ambiguous_with) flagged = flagged || ids == std::vector<std::string>{twin};
    CHECK(flagged);
    // force:x (odd in x) is not the twin.
    for (const auto& ids : d.verdict.ambiguous_with) CHECK(ids != std::vector<std::string>{"force:x"});
    const auto j = to_json(r);
    CHECK(j["candidates"][0]["ambiguous_with"].size() >= 1);
    CHECK(j["verdict"]["ambiguous_with"].size() >= 1);
}

TEST_CASE("speed-dependent term: the simulated speed feeds back") {
    const auto data = make_data({0.6, 1.0, 0.8}, -12.0, 12, true);
    diagnose_options o;
    o.effects = {"force:x^2*speed^2", "force:x^2"};
    const auto d = diagnose(ship, data, catalogue_with_channels(), o);
    REQUIRE(!d.candidates.empty());
    CHECK(d.candidates.front().spec.ids().at(0) == "force:x^2*speed^2");
    CHECK(d.candidates.front().params[0] == Approx(-12.0).epsilon(0.1));
    CHECK(d.candidates.front().heldout_rms < d.candidates.back().heldout_rms);
}

TEST_CASE("holdout: fitted on the data file, scored on the holdout file") {
    const auto train = make_data({0.5, 1.0, 0.8}, -40.0, 21);
    auto hold = make_data({0.9, 0.7}, -40.0, 22, false, 0.006);
    hold.source = "holdout.csv";
    diagnosis_options o;
    o.registry = catalogue_with_channels();
    o.effects = {"force:x^2", "force:x", "constant_resistance"};
    o.holdout = hold;
    const auto r = run_diagnosis(ship, train, o);
    REQUIRE(r.holdout);
    const auto& s = *r.holdout;
    const auto& d = r.findings;
    CHECK(to_json(r)["heldout_method"] == "holdout file");
    CHECK(s.runs == std::vector<std::string>{"run1", "run2"});
    CHECK(s.noise.sigma == Approx(0.006).epsilon(0.25));
    CHECK(s.nominal_gap > 10 * s.noise.sigma);
    REQUIRE(!d.candidates.empty());
    const auto& best = d.candidates.front();
    CHECK(best.spec.ids().at(0) == "force:x^2");
    CHECK(best.heldout_run_rms.size() == 2);
    CHECK_FALSE(best.heldout_is_in_sample);
    CHECK(best.shrink > 0.8);
    CHECK(d.verdict.status == verdict_status::explained);
    // Ranked by the holdout error.
    for (std::size_t i = 1; i < d.candidates.size(); ++i)
        CHECK(d.candidates[i - 1].heldout_rms <= d.candidates[i].heldout_rms);
    const auto j = to_json(s);
    CHECK(j["source"] == "holdout.csv");
    if (const char* dir = std::getenv("SECTAN_CSV_OUT"); dir && *dir) { // inputs of the CLI tests
        write_csv(train, std::string(dir) + "/channel_train.csv");
        write_csv(hold, std::string(dir) + "/channel_holdout.csv");
        std::ofstream(std::string(dir) + "/channel_model.json") << to_json(ship).dump() << '\n';
        CHECK(std::ifstream(std::string(dir) + "/channel_holdout.csv").good());
    }
    CHECK(j["nominal"]["gap"].get<double>() == Approx(s.nominal_gap));
    // A holdout lacking a channel: the candidates needing it are ranked last, and the report says why.
    auto bad = hold;
    for (auto& r : bad.runs) r.channels.erase("x");
    bad.channel_names = {"y"};
    o.holdout = bad;
    const auto r2 = run_diagnosis(ship, train, o);
    const auto& d2 = r2.findings;
    REQUIRE(!d2.candidates.empty());
    CHECK(d2.candidates.front().spec.ids().at(0) == "constant_resistance");
    CHECK_FALSE(d2.candidates.back().usable);
    bool said = false;
    for (const auto& sk : d2.skipped) said = said || (sk.id == "force:x^2" && sk.reason.find("holdout") != std::string::npos);
    CHECK(said);
}

TEST_CASE("HTML report: one figure per run plus the resistance figure, tables, verdict") {
    const auto data = make_data({0.5, 1.0, 0.8}, -40.0, 31);
    diagnosis_options o;
    o.registry = catalogue_with_channels();
    o.effects = {"force:x^2", "constant_resistance"};
    const auto r = run_diagnosis(ship, data, o);
    html_options ho;
    ho.title = "synthetic channel force";
    const std::string page = html_report(r, ho);
    std::size_t svgs = 0;
    for (auto p = page.find("<svg"); p != std::string::npos; p = page.find("<svg", p + 1)) ++svgs;
    CHECK(svgs == data.runs.size() + 2); // runs, resistance, structure path
    CHECK(page.find("<table") != std::string::npos);
    CHECK(page.find("Verdict: explained") != std::string::npos);
    CHECK(page.find("force:x^2") != std::string::npos);
    CHECK(page.find("<script") == std::string::npos); // self-contained, static
    if (const char* out = std::getenv("SECTAN_HTML_OUT"); out && *out) {
        write_html_report(out, r, ho);
        CHECK(std::ifstream(out).good());
    }
}
