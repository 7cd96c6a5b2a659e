// The pipeline's pieces: verdict status names, thresholds taken from the options, and the
// run_diagnosis() result that cannot be changed after the call.
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/diagnosis.hpp>
#include <sectan/diagnosis/testing/synth.hpp>

#include <sstream>
#include <type_traits>

using namespace sectan::diagnosis;

// Built once inside run_diagnosis, never patched: no assignment, every member const.
static_assert(!std::is_copy_assignable_v<diagnosis_result>);
static_assert(!std::is_move_assignable_v<diagnosis_result>);
static_assert(std::is_const_v<decltype(diagnosis_result::findings)>);
static_assert(std::is_const_v<decltype(diagnosis_result::holdout)>);
static_assert(std::is_const_v<decltype(diagnosis_result::ambiguous)>);
static_assert(std::is_const_v<decltype(diagnosis_result::options)>);
static_assert(std::is_const_v<decltype(diagnosis_result::data)>);
static_assert(std::is_same_v<decltype(std::declval<const diagnosis_result&>().verdict()), const diagnosis_verdict&>);

namespace {

/// A ranking of one usable candidate with the given shrink, on data with one span.
struct one_candidate {
    std::vector<gap_span> spans{gap_span{}};
    std::vector<candidate_result> ranked;
    noise_estimate noise;
    explicit one_candidate(double shrink) {
        candidate_result c;
        c.usable = true;
        c.shrink = shrink;
        ranked.push_back(c);
        noise.sigma = noise.sigma_white = 0.05;
    }
};

} // namespace

TEST_CASE("verdict_status: to_string gives the report's strings") {
    CHECK(to_string(verdict_status::none) == "none");
    CHECK(to_string(verdict_status::unexplained) == "unexplained");
    CHECK(to_string(verdict_status::explained) == "explained");
}

TEST_CASE("verdict: the explained_fraction option decides and is quoted") {
    const one_candidate c(0.7);
    diagnose_options o;
    const auto v = decide_verdict(c.spans, c.ranked, c.noise, o);
    CHECK(v.status == verdict_status::explained);
    CHECK(v.reason == "the best candidate removes at least half of the held-out gap");
    o.explained_fraction = 0.8;
    const auto w = decide_verdict(c.spans, c.ranked, c.noise, o);
    CHECK(w.status == verdict_status::unexplained);
    CHECK(w.reason == "the best candidate removes less than 80% of the held-out gap");
    o.explained_fraction = 0.6;
    CHECK(decide_verdict(c.spans, c.ranked, c.noise, o).reason ==
          "the best candidate removes at least 60% of the held-out gap");
    CHECK(decide_verdict({}, c.ranked, c.noise, o).status == verdict_status::none);
}

TEST_CASE("pairs: the pair thresholds are options and are quoted") {
    candidate_result single, pair;
    single.usable = pair.usable = true;
    single.heldout_gap = 1.0;
    single.bic = 100;
    pair.heldout_gap = 0.4;
    pair.bic = 50;
    pair.params = {1.0};
    pair.stderr_params = {0.4}; // 2.5 standard errors
    const auto reg = catalogue();
    pair.spec.effects = {reg.resolve("current")};
    diagnose_options o;
    CHECK(detail::pair_rejection(pair, single, o).empty());
    o.pair_param_z = 3;
    CHECK(detail::pair_rejection(pair, single, o) == "parameter current.c not significant (< 3 stderr)");
    o.pair_gap_ratio = 0.3;
    CHECK(detail::pair_rejection(pair, single, o) == "held-out gap not cut to 30% relative to the best single effect");
    o = {};
    o.pair_delta_bic = 60;
    CHECK(detail::pair_rejection(pair, single, o) == "BIC not lower than the best single effect's by the required margin");
}

TEST_CASE("run_diagnosis: one call, thresholds change the verdict, the report comes from the result") {
    synth_config c;
    c.runs = 3;
    c.samples = 1200;
    c.seed = 41;
    c.effects = {{"thrust_scale", {{"eta", 0.9}}}};
    const auto s = synthesize(c);
    diagnosis_options o;
    o.jobs = 2;
    o.effects = {"thrust_scale", "sensor_bias"};
    const auto r = run_diagnosis(c.ship, s.data, o);
    REQUIRE(r.verdict().status == verdict_status::explained);
    CHECK(r.verdict().effects == std::vector<std::string>{"thrust_scale"});
    CHECK(r.heldout_method() == "leave-one-run-out");
    CHECK_FALSE(r.holdout);
    CHECK(r.ambiguous.with.size() == r.findings.candidates.size());
    const auto j = to_json(r);
    CHECK(j["schema"] == "sectan.diagnosis/1");
    CHECK(j["verdict"]["status"] == "explained");
    CHECK(j["heldout_method"] == "leave-one-run-out");
    CHECK(j["verdict"]["reason"] == r.verdict().reason);
    std::ostringstream out;
    print_summary(r, out);
    CHECK(out.str().rfind("verdict: explained by thrust_scale", 0) == 0);

    // The same data with a share above any shrink: unexplained, said with the option's value.
    o.explained_fraction = 1.5;
    const auto u = run_diagnosis(c.ship, s.data, o);
    CHECK(u.verdict().status == verdict_status::unexplained);
    CHECK(u.verdict().reason.rfind("the best candidate removes less than 150% of the held-out gap", 0) == 0);
    CHECK(to_json(u)["verdict"]["status"] == "unexplained");
}
