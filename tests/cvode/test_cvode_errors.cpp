// Bad input and CVODE failures: each a sectan error whose message names what went wrong.
#include "sectan_catch.hpp"

#include <sectan/cvode.hpp>
#include <sectan/error.hpp>
#include <sectan/forcing.hpp>
#include <sectan/resistance.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#define SECTAN_TEST_CAPTURE_FDS 1
#endif

namespace {
const auto example_forcing = [](double t) { return t * t + 1; };
const sectan::power_law drag{1.0, 2.0};
} // namespace

TEST_CASE("bad output times name the index and the value", "[cvode]") {
    const std::vector<double> before{0.5, 1.0, -0.25};
    CHECK_THROWS_AS(sectan::cvode::solve(drag, example_forcing, 0.0, 4.0, before), sectan::invalid_argument);
    CHECK_THROWS_WITH(sectan::cvode::solve(drag, example_forcing, 0.0, 4.0, before),
                      SECTAN_CATCH_CONTAINS("times[2] = -0.25 is before t0 = 0"));
    const std::vector<double> decreasing{0.5, 2.0, 1.5};
    CHECK_THROWS_WITH(sectan::cvode::solve(drag, example_forcing, 0.0, 4.0, decreasing),
                      SECTAN_CATCH_CONTAINS("times[2] = 1.5 is before times[1] = 2"));
    const std::vector<double> nan_time{0.5, std::numeric_limits<double>::quiet_NaN()};
    CHECK_THROWS_AS(sectan::cvode::solve(drag, example_forcing, 0.0, 4.0, nan_time), sectan::invalid_argument);
    CHECK(sectan::cvode::solve(drag, example_forcing, 0.0, 4.0, std::vector<double>{}).empty());
}

TEST_CASE("non-finite initial values and bad options are rejected", "[cvode]") {
    const std::vector<double> times{1.0};
    CHECK_THROWS_WITH(sectan::cvode::solve(drag, example_forcing, 0.0, std::numeric_limits<double>::infinity(), times),
                      SECTAN_CATCH_CONTAINS("y0 = inf must be finite"));
    CHECK_THROWS_WITH(sectan::cvode::solve(drag, example_forcing, std::nan(""), 1.0, times),
                      SECTAN_CATCH_CONTAINS("t0 = nan must be finite"));
    sectan::cvode::options o;
    o.rtol = -1e-3;
    CHECK_THROWS_WITH(sectan::cvode::solve(drag, example_forcing, 0.0, 4.0, times, o),
                      SECTAN_CATCH_CONTAINS("options.rtol = -0.001"));
    o = {};
    o.max_steps = 0;
    CHECK_THROWS_WITH(sectan::cvode::solve(drag, example_forcing, 0.0, 4.0, times, o),
                      SECTAN_CATCH_CONTAINS("options.max_steps = 0"));
    o = {};
    o.levels = {1.0, std::numeric_limits<double>::infinity()};
    CHECK_THROWS_WITH(sectan::cvode::solve(drag, example_forcing, 0.0, 4.0, times, o),
                      SECTAN_CATCH_CONTAINS("options.levels[1] = inf"));
}

TEST_CASE("a forcing returning NaN is a forcing_error naming t", "[cvode]") {
    const auto broken = [](double t) { return t < 1.0 ? 1.0 : std::numeric_limits<double>::quiet_NaN(); };
    const std::vector<double> times{0.5, 2.0};
    CHECK_THROWS_AS(sectan::cvode::solve(drag, broken, 0.0, 1.0, times), sectan::forcing_error);
    CHECK_THROWS_WITH(sectan::cvode::solve(drag, broken, 0.0, 1.0, times),
                      SECTAN_CATCH_CONTAINS("forcing returned nan at t = "));
    // Caught also as the common base and as the standard exception.
    CHECK_THROWS_AS(sectan::cvode::solve(drag, broken, 0.0, 1.0, times), sectan::error);
    CHECK_THROWS_AS(sectan::cvode::solve(drag, broken, 0.0, 1.0, times), std::runtime_error);
}

TEST_CASE("CVODE failures are solver_errors naming the flag and the time reached", "[cvode]") {
    const std::vector<double> times{1.0, 100.0};
    sectan::cvode::options o;
    o.max_steps = 20;
    CHECK_THROWS_AS(sectan::cvode::solve(drag, example_forcing, 0.0, 4.0, times, o), sectan::solver_error);
    CHECK_THROWS_WITH(sectan::cvode::solve(drag, example_forcing, 0.0, 4.0, times, o),
                      SECTAN_CATCH_CONTAINS("CVode failed with CV_TOO_MUCH_WORK at t = ") &&
                          SECTAN_CATCH_CONTAINS("on the way to t = 1"));

    // y' = y^2, y(0) = 1 blows up at t = 1: CVODE cannot pass it.
    const auto blow_up = [](double, double y) { return y * y; };
    const std::vector<double> past{0.5, 2.0};
    try {
        (void)sectan::cvode::integrate(blow_up, sectan::cvode::no_jacobian, 0.0, 1.0, past);
        FAIL("no exception for a finite-time blow-up");
    } catch (const sectan::solver_error& e) {
        INFO(e.what());
        CHECK(std::string(e.what()).find("CVode failed with CV_") != std::string::npos);
        // The time reached is reported, and it is near the singularity.
        const auto at = std::string(e.what()).find(" at t = ");
        REQUIRE(at != std::string::npos);
        const double t_reached = std::stod(std::string(e.what()).substr(at + 8));
        CHECK(t_reached > 0.99);
        CHECK(t_reached <= 1.0 + 1e-6);
    }

    // A right-hand side that is never finite.
    const auto hopeless = [](double, double) { return std::numeric_limits<double>::quiet_NaN(); };
    CHECK_THROWS_WITH(sectan::cvode::integrate(hopeless, sectan::cvode::no_jacobian, 0.0, 1.0, past),
                      SECTAN_CATCH_CONTAINS("CV_") && SECTAN_CATCH_CONTAINS("the right-hand side returned nan"));
}

TEST_CASE("an exception thrown by the right-hand side reaches the caller unchanged", "[cvode]") {
    struct custom : std::runtime_error {
        using std::runtime_error::runtime_error;
    };
    const auto throws_later = [](double t, double y) -> double {
        if (t > 0.3) throw custom("stop here");
        return -y;
    };
    const std::vector<double> times{1.0};
    CHECK_THROWS_AS(sectan::cvode::integrate(throws_later, sectan::cvode::no_jacobian, 0.0, 1.0, times), custom);

    // The solver is still usable after a failure.
    sectan::cvode::solver s;
    CHECK_THROWS_AS(s.integrate(throws_later, sectan::cvode::no_jacobian, 0.0, 1.0, times), custom);
    const auto r = s.integrate([](double, double y) { return -y; }, [](double, double) { return -1.0; }, 0.0, 1.0, times);
    CHECK(std::abs(r.values[0] - std::exp(-1.0)) < 1e-10);
}

TEST_CASE("the resistance is validated and y0 must lie in its domain", "[cvode]") {
    const std::vector<double> times{1.0};
    CHECK_THROWS_AS(sectan::cvode::solve(sectan::power_law{0.0, 2.0}, example_forcing, 0.0, 1.0, times),
                    sectan::invalid_argument);
    CHECK_THROWS_WITH(sectan::cvode::solve(sectan::power_law{0.0, 2.0}, example_forcing, 0.0, 1.0, times),
                      SECTAN_CATCH_CONTAINS("power_law.d = 0"));
    CHECK_THROWS_AS(sectan::cvode::solve(sectan::power_law{1.0, 2.5}, example_forcing, 0.0, -1.0, times),
                    sectan::domain_error);
    CHECK_THROWS_WITH(sectan::cvode::solve(sectan::power_law{1.0, 2.5}, example_forcing, 0.0, -1.0, times),
                      SECTAN_CATCH_CONTAINS("y0 = -1 is outside the resistance's domain (y >= 0)"));
    // An integer exponent is defined on the whole line, so a negative start is allowed.
    CHECK(sectan::cvode::solve(sectan::power_law{1.0, 2.0}, example_forcing, 0.0, -0.5, times).size() == 1);
    // The forcing is validated as the engine validates it.
    const sectan::forcing::piecewise_constant<double> bad_orders{{0.0, 2.0, 1.0}, {1.0, 2.0, 3.0}};
    CHECK_THROWS_WITH(sectan::cvode::solve(drag, bad_orders, 0.0, 1.0, times),
                      SECTAN_CATCH_CONTAINS("strictly increasing"));
}

#ifdef SECTAN_TEST_CAPTURE_FDS
namespace {
/// Runs fn with the process's stdout and stderr (file descriptors 1 and 2, which C code such as
/// SUNDIALS writes to) sent to a temporary file, and returns what was written there.
template <class Fn>
std::string captured_output(Fn fn) {
    std::fflush(stdout);
    std::fflush(stderr);
    std::FILE* sink = std::tmpfile();
    REQUIRE(sink != nullptr);
    const int saved_out = dup(1), saved_err = dup(2);
    REQUIRE(saved_out >= 0);
    REQUIRE(saved_err >= 0);
    dup2(fileno(sink), 1);
    dup2(fileno(sink), 2);
    try {
        fn();
    } catch (...) {
    }
    std::fflush(stdout);
    std::fflush(stderr);
    dup2(saved_out, 1);
    dup2(saved_err, 2);
    close(saved_out);
    close(saved_err);
    std::string text;
    std::rewind(sink);
    for (int c = std::fgetc(sink); c != EOF; c = std::fgetc(sink)) text.push_back(static_cast<char>(c));
    std::fclose(sink);
    return text;
}
} // namespace

TEST_CASE("CVODE prints nothing: errors become exceptions, warnings are switched off", "[cvode]") {
    // The capture itself works.
    CHECK(captured_output([] { std::fputs("seen", stderr); }) == "seen");

    // Steps below roundoff before a finite-time blow-up: CVODE warns "t + h = t" (10 times) and
    // then fails; SUNDIALS 7 sends such warnings to its logger (stdout) past the error handlers.
    bool threw = false;
    const auto blow_up = [](double, double y) { return y * y; };
    const std::vector<double> past{0.5, 2.0};
    CHECK(captured_output([&] {
              try {
                  (void)sectan::cvode::integrate(blow_up, sectan::cvode::no_jacobian, 0.0, 1.0, past);
              } catch (const sectan::solver_error&) {
                  threw = true;
              }
          }) == "");
    CHECK(threw);

    // A level the solution stays on: the root function is 0 at t0 and just after it, so CVODE
    // deactivates it with the warning "some root functions are zero at t0 and remain so".
    sectan::cvode::options o;
    o.levels = {1.0};
    sectan::cvode::result r;
    const auto at_rest = [](double, double) { return 0.0; };
    CHECK(captured_output([&] { r = sectan::cvode::integrate(at_rest, at_rest, 0.0, 1.0, past, o); }) == "");
    REQUIRE(r.values.size() == past.size());
    CHECK(r.values[1] == 1.0);

    // A failure with an error message (CV_TOO_MUCH_WORK) is reported in the exception only.
    o = {};
    o.max_steps = 5;
    std::string what;
    CHECK(captured_output([&] {
              try {
                  (void)sectan::cvode::solve(drag, example_forcing, 0.0, 4.0, past, o);
              } catch (const sectan::solver_error& e) {
                  what = e.what();
              }
          }) == "");
    CHECK(what.find("CV_TOO_MUCH_WORK") != std::string::npos);
}
#endif
