// The containment campaign under bracket_order::riccati: the problems of the campaign whose
// forcing is constant on pieces (constant, engine orders), solved with Riccati brackets, against
// the same CVODE reference and exact solutions: 0 violations, 0 refusals, and the quadratics
// really used. Environment as test_containment.cpp (SECTAN_CONTAINMENT_SEED, _FIRST, _COUNT =
// problems drawn, of which about a quarter have such forcing; _REPORTS).
#include "containment_check.hpp"
#include "sectan_catch.hpp"

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

TEST_CASE("containment campaign, Riccati order: the reference lies inside every bracket", "[cvode][property]") {
    const auto [seed, first, count, max_reports, progress] = containment::settings_from_env();
    (void)progress;
    sectan::cvode::solver cv;
    std::map<containment::status, std::uint64_t> outcomes;
    std::map<std::string, std::uint64_t> kinds;
    std::uint64_t problems = 0, with_quadratics = 0, checks = 0, evenly_checks = 0, reports = 0, quadratic_segments = 0;
    for (std::uint64_t i = first; i < first + count; ++i) {
        const containment::problem p = containment::make_problem(seed, i);
        if (p.f.kind != containment::forcing_kind::constant && p.f.kind != containment::forcing_kind::engine_orders) continue;
        ++problems;
        const containment::verdict v = containment::check(p, cv, sectan::bracket_order::riccati);
        ++outcomes[v.result];
        checks += v.checks;
        evenly_checks += v.evenly_checks;
        quadratic_segments += v.quadratic_segments;
        with_quadratics += v.quadratic_segments > 0;
        if (v.result != containment::status::ok) ++kinds[std::string(containment::name(v.result)) + ": " + containment::gist(v.detail)];
        if (v.result != containment::status::ok && reports++ < max_reports)
            std::cout << "---- " << containment::name(v.result) << "\n"
                      << containment::describe(p) << v.detail << "  rerun: SECTAN_CONTAINMENT_SEED=" << seed
                      << " SECTAN_CONTAINMENT_FIRST=" << i << " SECTAN_CONTAINMENT_COUNT=1 ./test_cvode_containment_riccati\n";
    }
    std::cout << "containment (riccati): seed " << seed << ", problems [" << first << ", " << first + count << "): " << problems
              << " with piecewise-constant forcing, " << with_quadratics << " of them on quadratics (" << quadratic_segments
              << " segments), " << checks << " output checks and " << evenly_checks << " of evaluate_evenly\n";
    containment::print_tally(outcomes, kinds);
    CHECK(outcomes[containment::status::violation] == 0);
    CHECK(outcomes[containment::status::engine_error] == 0);
    CHECK(outcomes[containment::status::reference_error] == 0);
    CHECK(outcomes[containment::status::reference_inexact] == 0);
    CHECK(problems > 0);
    CHECK(evenly_checks == problems * containment::evenly_outputs); // every problem: forcing constant on pieces
    CHECK(with_quadratics * 2 > problems); // the order is really exercised
}
