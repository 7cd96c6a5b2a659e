// The exponential-integrator kernels (numeric/kernels.hpp) against long-double references across
// their switch points (|a tau| = 0.5 and 1.5 for decay_and_integral; for the fused monomials 1.5
// (degree <= 2) and 2 (degree 3)), in units of the relative error u = epsilon<double>. The
// [closed-form] pad (docs/method.md, "Rounding pads") counts e and I0 within a few u and each I_n
// within 8 u of its size; the measured maxima are printed and must stay below those counts.
#include "sectan_catch.hpp"

#include <sectan/numeric/kernels.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

namespace {

using ld = long double;
const double u = std::numeric_limits<double>::epsilon();

/// I_n(a, tau) = tau^(n+1) n! sum_k (-a tau)^k / (n + k + 1)!, in long double (|a tau| <= 4:
/// 80 terms leave nothing; the alternating sum's cancellation costs at most e^8 / 2^64 here).
ld monomial_reference(ld a, ld tau, int n) {
    const ld z = a * tau;
    ld term = 1.0L, sum = 0.0L;
    for (int m = 1; m <= n + 1; ++m) term /= m; // 1/(n+1)!
    for (int k = 0; k < 80; ++k) {
        sum += term;
        term *= -z / (n + k + 2);
    }
    ld f = 1.0L, p = tau;
    for (int m = 1; m <= n; ++m) {
        f *= m;
        p *= tau;
    }
    return p * f * sum;
}

double rel(double got, ld ref) { return static_cast<double>(std::fabs(static_cast<ld>(got) - ref) / (std::fabs(ref) * u)); }

/// (a, tau) pairs with a tau spread over [-4, 4], dense near the switch points +-0.5, +-1.5, +-2, a
/// over six decades.
std::vector<std::pair<double, double>> samples() {
    std::mt19937_64 rng(15);
    std::uniform_real_distribution<double> wide(-4.0, 4.0), near(-1e-3, 1e-3), decade(-3.0, 3.0);
    std::vector<std::pair<double, double>> out;
    for (int i = 0; i < 200000; ++i) {
        const double a = std::pow(10.0, decade(rng)) * (i % 7 == 0 ? -1.0 : 1.0);
        double z = wide(rng);
        if (i % 3 == 1) z = (i % 5 == 0 ? 0.5 : (i % 2 ? 1.5 : 2.0)) * (i % 4 < 2 ? 1.0 : -1.0) + near(rng);
        if (i % 11 == 0) z = std::nextafter(1.5, i % 2 ? 2.0 : 0.0);
        out.emplace_back(a, z / a);
    }
    return out;
}

} // namespace

TEST_CASE("decay and integral: within 4 u of long double across |a tau| = 0.5", "[kernels]") {
    double worst_e = 0, worst_i0 = 0;
    for (const auto& [a, tau] : samples()) {
        const auto [e, i0] = sectan::numeric::decay_and_integral(a, tau);
        const ld z = -static_cast<ld>(a) * static_cast<ld>(tau);
        worst_e = std::max(worst_e, rel(e, std::exp(z)));
        worst_i0 = std::max(worst_i0, rel(i0, -std::expm1(z) / static_cast<ld>(a)));
    }
    std::printf("decay_and_integral: max error e %.2f u, I0 %.2f u\n", worst_e, worst_i0);
    CHECK(worst_e <= 4.0);
    CHECK(worst_i0 <= 4.0);
    // The exact cases stay exact.
    CHECK(sectan::numeric::decay_and_integral(0.0, 2.0).e == 1.0);
    CHECK(sectan::numeric::decay_and_integral(0.0, 2.0).i0 == 2.0);
    CHECK(sectan::numeric::decay_and_integral(3.0, 0.0).i0 == 0.0);
}

TEST_CASE("fused monomial convolutions: within 8 u of long double across the switch points", "[kernels]") {
    for (int degree = 0; degree <= 3; ++degree) {
        double worst = 0;
        for (const auto& [a, tau] : samples()) {
            if (a * tau < -2.0) continue; // the adaptive series' side, unchanged
            sectan::numeric::monomial_convolutions(a, tau, degree, [&, a = a, tau = tau](int n, double in) {
                worst = std::max(worst, rel(in, monomial_reference(a, tau, n)));
            });
        }
        std::printf("monomial_convolutions degree %d: max error %.2f u\n", degree, worst);
        CHECK(worst <= 8.0);
    }
}

TEST_CASE("float keeps the fused monomials accurate to its own epsilon", "[kernels]") {
    const float uf = std::numeric_limits<float>::epsilon();
    double worst = 0;
    for (float z = -2.0f; z <= 2.0f; z += 1e-3f) {
        if (z == 0.0f) continue;
        sectan::numeric::monomial_convolutions(1.0f, z, 3, [&](int n, float in) {
            const ld ref = monomial_reference(1.0L, static_cast<ld>(z), n);
            worst = std::max(worst, static_cast<double>(std::fabs(static_cast<ld>(in) - ref) / (std::fabs(ref) * uf)));
        });
    }
    std::printf("float monomial_convolutions degree 3: max error %.2f u\n", worst);
    CHECK(worst <= 8.0);
}
