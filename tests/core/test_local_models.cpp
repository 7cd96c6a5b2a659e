// sectan::local_models and takagi_sugeno: the bands are the solve's partition with the paper's
// lines (secant above, tangent below for convex R, swapped for concave), the strip width
// (b - B) / a, memberships summing to 1, and the JSON export.
#include "sectan_catch.hpp"

#include <sectan/local_models.hpp>
#include <sectan/sectan.hpp>

#include <cmath>
#include <string>

using Catch::Matchers::WithinRel;

TEST_CASE("local_models: the partition's bands with secant, tangent and strip width", "[core]") {
    sectan::options o;
    o.width_tol = 1e-3;
    const auto sol = sectan::solve(sectan::power_law{1.0, 2.0}, sectan::forcing::polynomial<double>{{1.0, 0.0, 1.0}}, 0.0, 4.0, 4.0, o);
    const auto bands = sectan::local_models(sol);
    REQUIRE(bands.size() == sol.intervals().size());
    for (std::size_t k = 0; k < bands.size(); ++k) {
        const auto& b = bands[k];
        const auto& c = sol.intervals()[k];
        CHECK(b.lo == c.lo);
        CHECK(b.hi == c.hi);
        CHECK(b.a == c.slope);
        CHECK(b.kind == sectan::curvature::convex);
        CHECK(b.secant == c.intercept_above); // convex: the secant drives the lower bound
        CHECK(b.tangent == c.intercept_below);
        CHECK(b.width == (b.above - b.below) / b.a);
        const double h = b.hi - b.lo; // y^2: b - B = h^2 / 4 before the engine's padding
        CHECK_THAT(b.secant - b.tangent, WithinRel(h * h / 4, 1e-6));
        if (k > 0) CHECK(bands[k - 1].hi == b.lo);
    }
}

TEST_CASE("local_models: a concave resistance swaps the roles", "[core]") {
    sectan::options o;
    o.width_tol = 1e-3;
    const auto sol = sectan::solve(sectan::power_law{1.0, 0.5}, sectan::forcing::constant<double>{1.0}, 0.0, 1.0, 2.0, o);
    for (const auto& b : sectan::local_models(sol)) {
        CHECK(b.kind == sectan::curvature::concave);
        CHECK(b.secant == b.below);
        CHECK(b.tangent == b.above);
        CHECK(b.width >= 0);
    }
}

TEST_CASE("takagi_sugeno: memberships sum to 1, the blend is the band's mid line at its centre, JSON", "[core]") {
    sectan::options o;
    o.width_tol = 1e-2;
    const auto sol = sectan::solve(sectan::power_law{1.0, 2.0}, sectan::forcing::constant<double>{2.0}, 0.0, 0.0, 4.0, o);
    const sectan::takagi_sugeno ts(sectan::local_models(sol));
    const auto& bands = ts.bands();
    for (double y = -0.5; y <= 2.0; y += 0.01) {
        double sum = 0;
        for (std::size_t k = 0; k < bands.size(); ++k) sum += ts.membership(k, y);
        CHECK_THAT(sum, WithinRel(1.0, 1e-12));
    }
    for (std::size_t k = 0; k < bands.size(); ++k) {
        const double c = ts.centres()[k];
        CHECK_THAT(ts.resistance(c), WithinRel(bands[k].a * c + (bands[k].above + bands[k].below) / 2, 1e-12));
        CHECK(ts.excess(c) <= 0); // the mid line lies inside its own strip
    }
    const std::string j = ts.to_json();
    CHECK(j.find("\"schema\": \"sectan.takagi_sugeno/1\"") != std::string::npos);
    CHECK(j.find("\"membership\": [null, ") != std::string::npos); // the lower shoulder
    CHECK_THROWS_AS(sectan::takagi_sugeno<double>({}), sectan::invalid_argument);
}
