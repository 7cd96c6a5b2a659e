// A quad-precision reference for the constant-coefficient Riccati flow y' = g - a y - c y^2, by
// the textbook case formulas (Bernoulli form, tan form, 1/(1 + k t)): independent of
// numeric/riccati.hpp's one-formula T(tau). GCC's __float128 (link quadmath).
#pragma once

#include <quadmath.h>

namespace sectan_test {

__extension__ typedef __float128 quad;

/// y(tau) from y_s, in quad precision.
inline quad riccati_reference(quad c, quad a, quad g, quad ys, quad tau) {
    const quad disc = a * a + 4 * c * g;
    if (c == 0) { // linear
        const quad e = expq(-a * tau);
        return ys * e + g * (1 - e) / a;
    }
    if (disc > 0) { // Bernoulli form around the stable equilibrium
        const quad lam = sqrtq(disc), ye = (-a + lam) / (2 * c), u0 = ys - ye;
        const quad e = expq(-lam * tau);
        return ye + u0 * e / (1 + c * u0 * (1 - e) / lam);
    }
    const quad yv = -a / (2 * c);
    if (disc == 0) return yv + 1 / (1 / (ys - yv) + c * tau);
    const quad s = sqrtq(-disc) / (2 * c), w = sqrtq(-disc) / 2; // y = yv - s tan(w tau - theta0)
    return yv + s * tanq(atanq((ys - yv) / s) - w * tau);
}

} // namespace sectan_test
