// The containment campaign: randomized and adversarial problems, at every output time
// lower - eps <= reference <= upper + eps with eps the CVODE reference's own error estimate.
//
// Environment (all optional): SECTAN_CONTAINMENT_SEED (default 20261214), SECTAN_CONTAINMENT_FIRST
// (first problem index, default 0), SECTAN_CONTAINMENT_COUNT (default 10000),
// SECTAN_CONTAINMENT_REPORTS (full reports printed, default 10), SECTAN_CONTAINMENT_PROGRESS (a
// progress line every N problems, default off). A failure prints the
// full problem and the command that reruns exactly that problem.
#include "containment_check.hpp"
#include "sectan_catch.hpp"

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

TEST_CASE("containment campaign: the CVODE reference lies inside every bracket", "[cvode][property]") {
    const auto [seed, first, count, max_reports, progress] = containment::settings_from_env();  // progress: a line every N problems

    sectan::cvode::solver cv;  // reused: CVodeReInit between problems
    std::map<std::string, std::uint64_t> families;
    std::array<std::array<std::uint64_t, containment::forcing_kinds>, containment::resistance_kinds> coverage{};
    std::map<containment::status, std::uint64_t> outcomes;
    std::map<std::string, std::uint64_t> kinds;  // failures grouped by message, numbers removed
    std::uint64_t checks = 0, evenly_checks = 0, reports = 0;
    double slowest = 0;
    std::uint64_t slowest_index = first;
    const auto start = std::chrono::steady_clock::now();

    for (std::uint64_t i = first; i < first + count; ++i) {
        const containment::problem p = containment::make_problem(seed, i);
        const auto t_begin = std::chrono::steady_clock::now();
        const containment::verdict v = containment::check(p, cv);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
        if (seconds > slowest) {
            slowest = seconds;
            slowest_index = i;
        }
        ++families[p.family];
        ++coverage[static_cast<int>(p.r.kind)][static_cast<int>(p.f.kind)];
        ++outcomes[v.result];
        checks += v.checks;
        evenly_checks += v.evenly_checks;
        if (v.result != containment::status::ok) ++kinds[std::string(containment::name(v.result)) + ": " + containment::gist(v.detail)];
        if (progress > 0 && (i + 1 - first) % progress == 0) {
            const double so_far = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            std::cout << "progress: " << i + 1 - first << " problems, " << outcomes[containment::status::violation]
                      << " violations, " << outcomes[containment::status::engine_error] << " engine errors, "
                      << outcomes[containment::status::reference_error] + outcomes[containment::status::reference_inexact]
                      << " reference failures, " << so_far << " s" << std::endl;
        }
        if (v.result != containment::status::ok && reports++ < max_reports) {
            std::cout << "---- " << containment::name(v.result) << "\n"
                      << containment::describe(p) << v.detail << "  rerun: SECTAN_CONTAINMENT_SEED=" << seed
                      << " SECTAN_CONTAINMENT_FIRST=" << i << " SECTAN_CONTAINMENT_COUNT=1 ./test_cvode_containment\n";
        }
    }
    const double total_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::cout << "containment: seed " << seed << ", problems [" << first << ", " << first + count << "), " << checks
              << " output checks and " << evenly_checks << " of evaluate_evenly, " << total_time << " s (slowest: problem " << slowest_index << ", " << slowest << " s)\n";
    for (const auto& [family, n] : families) std::cout << "  " << family << ": " << n << '\n';
    containment::print_tally(outcomes, kinds);

    CHECK(outcomes[containment::status::violation] == 0);
    // Every problem is valid: a refusal (a clear sectan::error, never a wrong bracket) is a bug
    // too, printed above with its rerun line.
    CHECK(outcomes[containment::status::engine_error] == 0);
    CHECK(outcomes[containment::status::reference_error] == 0);
    CHECK(outcomes[containment::status::reference_inexact] == 0);
    CHECK(checks > 0);
    CHECK(evenly_checks > 0); // the output recurrences are really checked
    if (count >= 5000) {
        // Every resistance family meets every forcing family (the generator's coverage).
        for (int r = 0; r < containment::resistance_kinds; ++r)
            for (int f = 0; f < containment::forcing_kinds; ++f) {
                // A zero-mean sinusoid alone makes sense only for a resistance that works astern.
                if (f == static_cast<int>(containment::forcing_kind::sinusoid) &&
                    r != static_cast<int>(containment::resistance_kind::signed_power_law))
                    continue;
                INFO(containment::name(static_cast<containment::resistance_kind>(r))
                     << " x " << containment::name(static_cast<containment::forcing_kind>(f)));
                CHECK(coverage[r][f] > 0);
            }
        for (const char* family : {"generic", "graze", "start_on_edge", "equilibrium_on_edge", "approach_zero", "many_switches"}) {
            INFO(family);
            CHECK(families[family] > 0);
        }
    }
}
