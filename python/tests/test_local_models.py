"""The partition's local models and their Takagi-Sugeno blend: a speed driven by the blend stays in
the bracket wherever the blend lies between each band's lines (docs/python.md#local-models)."""
import json

import numpy as np
import pytest

import sectan
from sectan import forcing


def rk4(g, f, t0, y0, t1, n, breaks=()):
    """z' = f(t) - g(z) by classical Runge-Kutta, n steps per piece between the forcing's breaks
    (no step straddles a jump): the fuzzy model's speed at the step ends."""
    edges = [t0] + [b for b in breaks if t0 < b < t1] + [t1]
    ts, zs, z = [t0], [y0], y0
    for a, b in zip(edges, edges[1:]):
        h = (b - a) / n
        for i in range(n):
            t = a + i * h
            mid, end = t + h / 2, (b if i + 1 == n else t + h)
            k1 = f(min(max(t, a), b - 1e-15 * h)) - g(z)  # the piece's own side of a break
            k2 = f(mid) - g(z + h / 2 * k1)
            k3 = f(mid) - g(z + h / 2 * k2)
            k4 = f(end - 1e-12 * h) - g(z + h * k3)
            z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            ts.append(end), zs.append(z)
    return np.array(ts), np.array(zs)


def test_bands_are_the_partition():
    sol = sectan.solve(sectan.PowerLaw(1.0, 2.0), forcing.Polynomial([1.0, 0.0, 1.0]), 0.0, 4.0, 4.0,
                       sectan.Options(width_tol=1e-3))
    bands = sol.local_models()
    assert all(b["lo"] < b["hi"] for b in bands)
    assert all(a["hi"] == b["lo"] for a, b in zip(bands, bands[1:]))
    for b in bands:  # y^2 convex: secant above, tangent below, width (b - B)/a = h^2/(4 (lo + hi)) / ...
        assert b["curvature"] == "convex" and b["b"] == b["above"] and b["B"] == b["below"]
        assert b["width"] == pytest.approx((b["b"] - b["B"]) / b["a"])
        h = b["hi"] - b["lo"]
        assert b["b"] - b["B"] == pytest.approx(h * h / 4, rel=1e-6)  # (b - B) for d y^2, before padding
    doc = json.loads(sol.takagi_sugeno().to_json())
    assert doc["schema"] == "sectan.takagi_sugeno/1" and len(doc["rules"]) == len(bands)
    assert doc["rules"][0]["membership"][0] is None  # the shoulder


@pytest.mark.parametrize("case", ["quadratic", "engine_orders", "astern"])
def test_fuzzy_speed_and_the_bracket(case):
    """The blend G does not stay inside each band's strip (the containment condition fails by
    up to about (R'' h^2) x its weight, docs/python.md#local-models), so the theory only bounds
    the fuzzy speed z by the bracket widened by excess / a_min (comparison with a perturbed
    lower line: z >= lower - eps (1 - exp(-a t)) / a). That bound is what is tested; in the
    quadratic case z also stays inside the bracket itself."""
    opt = sectan.Options(width_tol=1e-3)
    breaks = ()
    if case == "quadratic":
        r, f, y0, fn = sectan.PowerLaw(1.0, 2.0), forcing.Polynomial([1.0, 0.0, 1.0]), 4.0, lambda t: t * t + 1
    elif case == "engine_orders":
        r, f, y0 = sectan.PowerLaw(0.5, 2.0), forcing.PiecewiseConstant([0.0, 1.0, 2.5], [2.0, 0.5, 3.0]), 1.0
        fn, breaks = f, (1.0, 2.5)
    else:
        r, f, y0 = sectan.SignedPowerLaw(0.5, 2.0), forcing.PiecewiseLinear([0.0, 2.0, 4.0], [1.0, -1.0, 2.0]), 0.5
        fn, breaks = f, (2.0,)
    sol = sectan.solve(r, f, 0.0, y0, 4.0, opt)
    model = sol.takagi_sugeno()
    ts, z = rk4(model.resistance, fn, 0.0, y0, 4.0, 1500, breaks)
    lo, hi = sol.lower(ts), sol.upper(ts)
    excess = model.containment(float(lo.min()), float(hi.max()))
    assert excess > 0  # the condition fails: documented
    visited = [b for b in model.bands if b["hi"] > lo.min() and b["lo"] < hi.max()]
    a_min = min(abs(b["a"]) for b in visited)
    slack = excess / max(a_min, 1.0 / 4.0) + 1e-9  # the horizon (4 s) caps 1/a; 1e-9: RK4's error
    outside = np.maximum(lo - z, z - hi)
    assert outside.max() <= slack
    if case == "quadratic":
        assert outside.max() <= 1e-9


def test_membership_is_a_partition_of_unity():
    sol = sectan.solve(sectan.PowerLaw(1.0, 2.0), 2.0, 0.0, 0.0, 4.0, sectan.Options(width_tol=1e-2))
    ts_model = sol.takagi_sugeno()
    k = len(ts_model.bands)
    for y in np.linspace(-0.5, 2.0, 101):
        mus = [ts_model.membership(i, float(y)) for i in range(k)]
        assert sum(mus) == pytest.approx(1.0) and min(mus) >= 0
