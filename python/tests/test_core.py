"""The core API from Python: values against the C++ library (bit for bit), array and scalar
paths, stepper and fleet, errors, pickling of the values (test_pickle.py: the stateful objects)."""
import copy
import math
import pickle
import shutil
import subprocess

import numpy as np
import pytest

import sectan
from sectan import forcing


def ulps(a, b):
    """|a - b| in units of the last place of the larger (elementwise)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.abs(a - b) / np.spacing(np.maximum(np.abs(a), np.abs(b)))


OPT = sectan.Options(width_tol=1e-3)
TS = [0.0 + 4.0 * i / 40 for i in range(41)]
CASES = {
    "quickstart": lambda: sectan.solve(sectan.PowerLaw(1.0, 2.0), lambda t: t * t + 1, 0.0, 4.0, 4.0, options=OPT),
    "polynomial": lambda: sectan.solve(sectan.PowerLaw(1.0, 2.0), forcing.Polynomial([1.0, 0.0, 1.0]), 0.0, 4.0, 4.0, OPT),
    "pwconst": lambda: sectan.solve(sectan.PowerLaw(0.5, 2.0), forcing.PiecewiseConstant([0.0, 1.0, 2.5], [2.0, 0.5, 3.0]),
                                    0.0, 1.0, 4.0, OPT),
    "pwlinear": lambda: sectan.solve(sectan.SignedPowerLaw(0.5, 2.0), forcing.PiecewiseLinear([0.0, 2.0, 4.0], [1.0, -1.0, 2.0]),
                                     0.0, 0.5, 4.0, OPT),
    "powersum": lambda: sectan.solve(sectan.PowerSum([(0.1, 1.0), (0.5, 2.0)]), forcing.Constant(2.0), 0.0, 0.0, 4.0, OPT),
}


@pytest.fixture(scope="session")
def reference(root, tmp_path_factory):
    """python/tests/reference.cpp compiled and run: {name: [values]}."""
    cxx = shutil.which("c++") or shutil.which("g++")
    if cxx is None or not (root / "include" / "sectan").is_dir():
        pytest.skip("needs a C++ compiler and the repository's include/")
    exe = tmp_path_factory.mktemp("ref") / "reference"
    subprocess.run([cxx, "-std=c++20", "-O2", "-I", str(root / "include"), "-I", "/usr/include/eigen3",
                    str(root / "python" / "tests" / "reference.cpp"), "-o", str(exe)], check=True)
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    return {line.split()[0]: [float.fromhex(x) for x in line.split()[1:]] for line in out.splitlines()}


@pytest.mark.parametrize("name", sorted(CASES))
def test_solve_equals_cpp_bit_for_bit(reference, name):
    sol = CASES[name]()
    lo = [sol.lower(t) for t in TS] + [sol.max_width]
    hi = [sol.upper(t) for t in TS]
    assert lo == reference[name + ".lower"]
    assert hi == reference[name + ".upper"][: len(TS)]


def test_stepper_equals_cpp_bit_for_bit(reference):
    st = sectan.Stepper(sectan.PowerLaw(0.05, 2.0), 1.0, OPT)
    forces = np.array([0.3 + 0.2 * ((i // 50) % 2) for i in range(200)])
    r = st.run(0.1, forces)
    assert r.shape == (200, 2)
    assert r[:, 0].tolist() == reference["stepper.lower"]
    assert r[:, 1].tolist() == reference["stepper.upper"]


def test_quickstart_numbers():
    # What examples/quickstart.cpp prints (the C++ build, same options; since the cells are sized to
    # 0.9 of width_tol, docs/method.md, the adaptive cells).
    sol = CASES["quickstart"]()
    assert f"{sol.lower(0.5):.6f} {sol.upper(0.5):.6f}" == "1.594415 1.595188"
    assert sol.max_width <= 1e-3


@pytest.mark.parametrize("name", sorted(CASES))
def test_array_and_scalar_paths(name):
    sol = CASES[name]()
    ts = np.linspace(0.0, 4.0, 3601)
    for b in ("lower", "upper"):
        arr = getattr(sol, b)(ts)
        scal = np.array([getattr(sol, b)(float(t)) for t in ts])
        if name in ("pwconst", "powersum"):  # PiecewiseConstant, Constant
            # Piecewise-constant forcing: the array path takes Eigen's vectorised exp, within the
            # segment's rounding allowance of the scalar path: a few ulps apart (1 or 2 measured,
            # depending on the build), the bound tested.
            assert ulps(arr, scal).max() <= 2
        else:
            assert arr.tolist() == scal.tolist()
    assert np.all(sol.lower(ts) <= sol.upper(ts))
    np.testing.assert_array_equal(sol.width(ts), sol.upper(ts) - sol.lower(ts))


def test_array_shapes_and_bounds():
    sol = CASES["quickstart"]()
    ts = np.linspace(0, 4, 12).reshape(3, 4)
    assert sol.lower(ts).shape == (3, 4)
    assert sol.upper([0.0, 1.0]).shape == (2,)
    b = sol.bounds(np.linspace(0, 4, 5))
    assert b.shape == (5, 2)
    assert b[:, 0].tolist() == sol.lower(np.linspace(0, 4, 5)).tolist()
    assert isinstance(sol.lower(1.0), float)
    assert sol.t0 == 0.0 and sol.t_end == 4.0
    assert sol.segments[0] > 0 and sol.switches >= 0


def test_mid_and_width():
    sol = CASES["polynomial"]()
    ts = np.linspace(0, 4, 9)
    np.testing.assert_array_equal(sol.mid(ts), (sol.lower(ts) + sol.upper(ts)) / 2)
    np.testing.assert_array_equal(sol.width(ts), sol.upper(ts) - sol.lower(ts))
    assert sol.mid(1.0) == (sol.lower(1.0) + sol.upper(1.0)) / 2
    assert sol.width(ts).max() <= sol.max_width


def test_stepper_run_equals_steps():
    forces = np.sin(np.arange(300) * 0.05) + 0.5
    a = sectan.Stepper(sectan.PowerLaw(0.05, 2.0), 1.0, OPT)
    b = a.copy()
    r = a.run(0.1, forces)
    for i, f in enumerate(forces):
        b.step(0.1, float(f))
        assert (b.lower, b.upper) == tuple(r[i])
    assert a.time == pytest.approx(30.0)
    b.step(0.1, 0.2, 0.4)
    assert b.lower <= b.upper


def test_fleet_equals_steppers():
    y0 = np.array([1.0, 1.5, 2.0, 0.5])
    opt = sectan.Options(width_tol=1e-3, anchor=1.0)
    fl = sectan.Fleet(sectan.PowerLaw(0.05, 2.0), y0, opt)
    sts = [sectan.Stepper(sectan.PowerLaw(0.05, 2.0), float(y), opt) for y in y0]
    rng = np.random.default_rng(1)
    forces = rng.uniform(0.0, 0.4, size=(50, len(y0)))
    out = fl.run(0.1, forces)
    assert out.shape == (50, 2, 4)
    for k in range(50):
        for i, st in enumerate(sts):
            st.step(0.1, float(forces[k, i]))
            assert (st.lower, st.upper) == (out[k, 0, i], out[k, 1, i])
    assert fl.lower.tolist() == out[-1, 0].tolist() and len(fl) == 4
    fl.step(0.1, np.full(4, 0.1))
    assert np.all(fl.width >= 0)


def test_errors_map_to_python():
    with pytest.raises(ValueError, match="power_law.d = 0"):
        sectan.solve(sectan.PowerLaw(0.0, 2.0), 1.0, 0.0, 1.0, 1.0)
    with pytest.raises(sectan.InvalidArgument):
        CASES["quickstart"]().lower(10.0)
    with pytest.raises(RuntimeError):  # ForcingError
        sectan.solve(sectan.PowerLaw(1.0, 2.0), lambda t: math.nan, 0.0, 1.0, 1.0)
    with pytest.raises(sectan.ForcingError):
        sectan.solve(sectan.PowerLaw(1.0, 2.0), lambda t: math.nan, 0.0, 1.0, 1.0)
    with pytest.raises(ZeroDivisionError):  # the callable's own error comes through
        sectan.solve(sectan.PowerLaw(1.0, 2.0), lambda t: 1 / 0, 0.0, 1.0, 1.0)
    with pytest.raises(TypeError):
        sectan.solve("not a resistance", 1.0, 0.0, 1.0, 1.0)
    st = sectan.Stepper(sectan.PowerLaw(0.05, 2.0), 1.0, OPT)
    with pytest.raises(ValueError):
        st.step(-1.0, 0.3)
    assert issubclass(sectan.BlowUpError, RuntimeError) and issubclass(sectan.CurvatureError, ValueError)


@pytest.mark.parametrize("obj", [
    sectan.PowerLaw(0.05, 2.0), sectan.SignedPowerLaw(1.0, 1.5), sectan.PowerSum([(0.1, 1.0), (0.5, 2.0)]),
    sectan.Options(width_tol=1e-3, anchor=2.0), forcing.Constant(2.0), forcing.Polynomial([1.0, 2.0], 0.5),
    forcing.PiecewiseConstant([0.0, 1.0], [1.0, 2.0]), forcing.PiecewiseLinear([0.0, 1.0], [1.0, 2.0]),
    forcing.Sinusoid(1.0, 2.0, 0.1),
])
def test_values_pickle(obj):
    for protocol in range(pickle.HIGHEST_PROTOCOL + 1):
        back = pickle.loads(pickle.dumps(obj, protocol=protocol))
        assert type(back) is type(obj)
        assert back.__getstate__() == obj.__getstate__()
    assert copy.deepcopy(obj).__getstate__() == obj.__getstate__()


def test_pickled_models_solve_the_same():
    r, f = sectan.PowerLaw(0.5, 2.0), forcing.PiecewiseConstant([0.0, 1.0], [2.0, 0.5])
    a = sectan.solve(r, f, 0.0, 1.0, 3.0, OPT)
    b = sectan.solve(*pickle.loads(pickle.dumps((r, f))), 0.0, 1.0, 3.0, pickle.loads(pickle.dumps(OPT)))
    assert a.lower(np.linspace(0, 3, 31)).tolist() == b.lower(np.linspace(0, 3, 31)).tolist()


def test_riccati_order_brackets_with_fewer_segments():
    # Quadratic bounds (Options.order) for piecewise-constant forcing: within width_tol, far
    # fewer segments than the lines, and overlapping the linear bracket everywhere (both hold y).
    f = forcing.PiecewiseConstant([0.0, 1.0, 2.5], [4.0, 1.0, 2.0])
    ts = np.linspace(0.0, 4.0, 4001)
    lin = sectan.solve(sectan.PowerLaw(1.0, 2.2), f, 0.0, 0.5, 4.0, sectan.Options(width_tol=1e-6))
    ric = sectan.solve(sectan.PowerLaw(1.0, 2.2), f, 0.0, 0.5, 4.0,
                       sectan.Options(width_tol=1e-6, order=sectan.BracketOrder.riccati))
    assert ric.max_width <= 1e-6
    assert sum(ric.segments) * 5 < sum(lin.segments)
    assert np.all(np.maximum(lin.lower(ts), ric.lower(ts)) <= np.minimum(lin.upper(ts), ric.upper(ts)))
    o = sectan.Options(width_tol=1e-4, order=sectan.BracketOrder.automatic)
    assert pickle.loads(pickle.dumps(o)).order == sectan.BracketOrder.automatic


def test_corrected_order_brackets_smooth_forcing_with_fewer_steps():
    # The defect-corrected order (smooth forcing): within width_tol, overlapping the linear bracket
    # everywhere (both hold y); its segments are only the coarse linear bracket it is intersected
    # with, far fewer than the lines need for 1e-6, so the width came from the corrected steps.
    f = forcing.Sinusoid(2.0, 3.0, 0.5)
    ts = np.linspace(0.0, 4.0, 4001)
    r = sectan.PowerSum([(0.1, 1.0), (0.5, 2.0)])
    lin = sectan.solve(r, f, 0.0, 0.0, 4.0, sectan.Options(width_tol=1e-6))
    cor = sectan.solve(r, f, 0.0, 0.0, 4.0, sectan.Options(width_tol=1e-6, order=sectan.BracketOrder.corrected))
    assert cor.max_width <= 1e-6
    assert np.all(np.maximum(lin.lower(ts), cor.lower(ts)) <= np.minimum(lin.upper(ts), cor.upper(ts)))
    assert np.all(cor.upper(ts) - cor.lower(ts) <= 1e-6)
    assert sum(cor.segments) * 5 < sum(lin.segments)
