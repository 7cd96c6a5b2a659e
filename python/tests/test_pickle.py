"""Pickling and copying Solution, Stepper and Fleet (their exact state, nothing solved again):
every protocol, copy.deepcopy, pickling mid-run then stepping both on, another process
(a subprocess, and a spawned process pool as Dask's workers get them); and the stepper's
try_step, checkpoint/restore and set_resistance."""
import concurrent.futures
import copy
import multiprocessing
import pickle
import subprocess
import sys

import numpy as np
import pytest

import sectan
from sectan import forcing
from test_core import CASES, OPT

PROTOCOLS = range(pickle.HIGHEST_PROTOCOL + 1)
TS = np.linspace(0.0, 4.0, 3601)
# test_core's five cases (a Python callable, resampled, among them) and two more forcings.
SOLUTIONS = dict(
    CASES,
    sinusoid=lambda: sectan.solve(sectan.PowerSum([(0.1, 1.0), (0.5, 2.0)]), forcing.Sinusoid(2.0, 3.0, 0.5), 0.0, 0.0, 4.0, OPT),
    number=lambda: sectan.solve(sectan.PowerLaw(1.0, 2.0), 2.0, 0.0, 0.5, 4.0, sectan.Options(edges=[0.0, 0.5, 1.0, 1.5])),
    riccati=lambda: sectan.solve(sectan.PowerLaw(1.0, 2.2), forcing.PiecewiseConstant([0.0, 1.0, 2.5], [4.0, 1.0, 2.0]), 0.0, 0.5,
                                 4.0, sectan.Options(width_tol=1e-6, order=sectan.BracketOrder.riccati)),
    corrected=lambda: sectan.solve(sectan.PowerSum([(0.1, 1.0), (0.5, 2.0)]), forcing.Sinusoid(2.0, 3.0, 0.5), 0.0, 0.0, 4.0,
                                   sectan.Options(width_tol=1e-6, order=sectan.BracketOrder.corrected)),
)


def same_solution(a, b):
    for name in ("lower", "upper", "mid", "width"):
        assert getattr(a, name)(TS).tolist() == getattr(b, name)(TS).tolist(), name
        assert [getattr(a, name)(float(t)) for t in TS[::37]] == [getattr(b, name)(float(t)) for t in TS[::37]], name
    assert (a.max_width, a.segments, a.switches, a.t0, a.t_end) == (b.max_width, b.segments, b.switches, b.t0, b.t_end)
    assert a.local_models() == b.local_models()


@pytest.mark.parametrize("name", sorted(SOLUTIONS))
@pytest.mark.parametrize("protocol", PROTOCOLS)
def test_solution_pickles_bit_for_bit(name, protocol):
    sol = SOLUTIONS[name]()
    same_solution(sol, pickle.loads(pickle.dumps(sol, protocol=protocol)))


def test_takagi_sugeno_pickles():
    fz = SOLUTIONS["polynomial"]().takagi_sugeno()
    ys = np.linspace(1.0, 4.0, 301)
    for back in [pickle.loads(pickle.dumps(fz, protocol=p)) for p in PROTOCOLS] + [copy.deepcopy(fz)]:
        assert back.bands == fz.bands and back.to_json() == fz.to_json()
        assert back.resistance(ys).tolist() == fz.resistance(ys).tolist()


@pytest.mark.parametrize("name", sorted(SOLUTIONS))
def test_solution_deepcopy_and_copy(name):
    sol = SOLUTIONS[name]()
    same_solution(sol, copy.deepcopy(sol))
    same_solution(sol, copy.copy(sol))


def forces_at(k, n=None, offset=0.35):
    """Thrust that accelerates, coasts down and changes every 60 steps (edge crossings both ways);
    offset 0 reverses it (astern)."""
    k = np.arange(k, k + (n or 1))
    f = offset + 0.3 * np.sin(0.004 * k) + 0.05 * np.sign(np.sin(0.05 * k))
    return f if n else float(f[0])


STEPPERS = {
    "adaptive": lambda: sectan.Stepper(sectan.PowerLaw(0.05, 2.0), 1.0, OPT),
    "astern": lambda: sectan.Stepper(sectan.SignedPowerLaw(0.05, 2.0), 0.5, OPT, t0=3.0),
    "powersum": lambda: sectan.Stepper(sectan.PowerSum([(0.02, 1.0), (0.05, 2.0)]), 2.0, sectan.Options(width_tol=1e-4)),
    # Explicit edges and the thrust held between two cells' lines: bounds hold on edges.
    "edges": lambda: sectan.Stepper(sectan.PowerLaw(0.05, 2.0), 1.6, sectan.Options(edges=[0.0, 1.0, 2.0, 3.0])),
    # The Riccati order: the pickled partition carries it.
    "riccati": lambda: sectan.Stepper(sectan.PowerLaw(0.05, 2.2), 1.0, sectan.Options(width_tol=1e-5, order=sectan.BracketOrder.riccati)),
}


def run_stepper(st, k0, n):
    out = []
    offset = 0.0 if isinstance(st.resistance, sectan.SignedPowerLaw) else 0.35
    for k in range(k0, k0 + n):
        if k % 3 == 2:
            st.step(0.1, forces_at(k, offset=offset), forces_at(k + 1, offset=offset))
        else:
            st.step(0.1, forces_at(k, offset=offset))
        out.append((st.time, st.lower, st.upper))
    return out


@pytest.mark.parametrize("name", sorted(STEPPERS))
def test_stepper_pickled_mid_run_continues_bit_for_bit(name):
    st = STEPPERS[name]()
    run_stepper(st, 0, 700)
    for protocol in PROTOCOLS:
        back = pickle.loads(pickle.dumps(st, protocol=protocol))
        assert (back.time, back.lower, back.upper, back.intervals) == (st.time, st.lower, st.upper, st.intervals)
        assert back.resistance.__getstate__() == st.resistance.__getstate__()
        assert back.options.__getstate__() == st.options.__getstate__()
    twin, deep = pickle.loads(pickle.dumps(st)), copy.deepcopy(st)
    straight = run_stepper(st, 700, 3000)
    assert run_stepper(twin, 700, 3000) == straight
    assert run_stepper(deep, 700, 3000) == straight
    r = deep.run(0.1, forces_at(3700, 500))
    assert r.tolist() == st.run(0.1, forces_at(3700, 500)).tolist()
    assert st.intervals > 3 and deep.intervals == st.intervals


def holding(st):
    """(lower, upper) holding flags, from the pickled state (t, y, cell, hold_lo, hold_hi, holding, domain_hold)."""
    _, _, _, lo, hi = st.__getstate__()
    return lo[5], hi[5]


def test_stepper_holds_pickle():
    # A bound held on an edge (sliding mode: the thrust between the two cells' lines at the
    # switching level, a window a few 1e-12 wide, found by a scan) and one held on the domain's
    # floor (at rest without thrust): the held states pickle and the holds end alike in both.
    r, o = sectan.PowerLaw(0.05, 2.0), sectan.Options(edges=[0.0, 1.0, 2.0, 3.0])
    for e in 10.0 ** np.arange(-12.0, -10.5, 0.05):
        st = sectan.Stepper(r, 1.6, o)
        st.run(0.1, np.full(3000, 0.2 + e))
        if holding(st)[0]:
            break
    assert holding(st) == (True, False), "no thrust found that holds the lower bound on the edge at 2"
    floor = sectan.Stepper(sectan.PowerLaw(0.05, 2.5), 0.0, OPT)
    floor.run(0.1, np.zeros(50))
    assert holding(floor)[0] and floor.__getstate__()[3][6]  # the lower bound: domain_hold
    for held, f in ((st, 0.2 + e), (floor, 0.0)):
        back = pickle.loads(pickle.dumps(held))
        assert holding(back) == holding(held)
        fs = np.concatenate([np.full(300, f), np.full(300, 0.05), np.full(300, 0.4)])
        assert back.run(0.1, fs).tolist() == held.run(0.1, fs).tolist()


def test_stepper_after_set_resistance_pickles():
    st = STEPPERS["adaptive"]()
    run_stepper(st, 0, 300)
    st.set_resistance(sectan.PowerLaw(0.08, 2.2))  # a sea-state change: a new partition, seated at lower
    run_stepper(st, 300, 300)
    back = pickle.loads(pickle.dumps(st))
    assert back.resistance.__getstate__() == (0.08, 2.2)
    assert run_stepper(back, 600, 2000) == run_stepper(st, 600, 2000)


FLEETS = {
    "per_ship": lambda: sectan.Fleet(sectan.PowerLaw(0.05, 2.0), np.linspace(0.2, 3.0, 300), OPT,
                                     layout=sectan.FleetLayout.per_ship),
    "per_cell": lambda: sectan.Fleet(sectan.PowerLaw(0.05, 2.0), np.linspace(0.2, 3.0, 300), OPT, t0=5.0,
                                     layout=sectan.FleetLayout.per_cell),
    "astern": lambda: sectan.Fleet(sectan.SignedPowerLaw(0.05, 2.0), np.linspace(-1.0, 1.0, 130),
                                   sectan.Options(width_tol=1e-3, anchor=0.0)),
    "riccati": lambda: sectan.Fleet(sectan.PowerLaw(0.05, 2.2), np.linspace(0.2, 3.0, 300),
                                    sectan.Options(width_tol=1e-5, order=sectan.BracketOrder.riccati)),
}


def fleet_forces(k0, steps, n, offset=0.35):
    k = np.arange(k0, k0 + steps)[:, None]
    i = np.arange(n)[None, :]
    return offset + 0.3 * np.sin(0.003 * k + 0.2 * i) + 0.05 * np.sign(np.sin(0.04 * k + i))


@pytest.mark.parametrize("name", sorted(FLEETS))
def test_fleet_pickled_mid_run_continues_bit_for_bit(name):
    fl = FLEETS[name]()
    n = len(fl)
    offset = 0.0 if name == "astern" else 0.35
    fl.run(0.1, fleet_forces(0, 800, n, offset))
    for protocol in PROTOCOLS:
        back = pickle.loads(pickle.dumps(fl, protocol=protocol))
        assert back.lower.tolist() == fl.lower.tolist() and back.upper.tolist() == fl.upper.tolist()
        assert (back.time, back.layout, back.intervals, len(back)) == (fl.time, fl.layout, fl.intervals, n)
    twin, deep = pickle.loads(pickle.dumps(fl)), copy.deepcopy(fl)
    fs = fleet_forces(800, 2000, n, offset)
    straight = fl.run(0.1, fs)
    assert twin.run(0.1, fs).tolist() == straight.tolist()
    assert deep.run(0.1, fs).tolist() == straight.tolist()
    # Another dt after the restore (the fleet's step factors are rebuilt for it).
    twin.step(0.05, fs[0])
    fl.step(0.05, fs[0])
    assert twin.lower.tolist() == fl.lower.tolist() and twin.upper.tolist() == fl.upper.tolist()
    assert fl.slow_last_step >= 0 and fl.scalar_last_step <= n


def continue_in_child(payload):
    """Runs in another process: unpickle, step on, return the results as hex floats."""
    sol, st, fl = pickle.loads(payload)
    st_out = [(x.hex(), y.hex()) for x, y in st.run(0.1, forces_at(700, 1000)).tolist()]
    fl_out = fl.run(0.1, fleet_forces(800, 300, len(fl)))[-1].ravel().tolist()
    return [x.hex() for x in sol.lower(TS).tolist() + sol.upper(TS).tolist()], st_out, [x.hex() for x in fl_out]


def states_mid_run():
    st = STEPPERS["adaptive"]()
    run_stepper(st, 0, 700)
    fl = FLEETS["per_cell"]()
    fl.run(0.1, fleet_forces(0, 800, len(fl)))
    return SOLUTIONS["quickstart"](), st, fl


def test_pickle_in_a_subprocess():
    sol, st, fl = states_mid_run()
    payload = pickle.dumps((sol, st, fl))
    code = ("import pickle, sys; from test_pickle import continue_in_child; "
            "pickle.dump(continue_in_child(sys.stdin.buffer.read()), sys.stdout.buffer)")
    done = subprocess.run([sys.executable, "-c", code], input=payload, capture_output=True, check=True,
                          cwd=str(__import__("pathlib").Path(__file__).parent))
    assert pickle.loads(done.stdout) == continue_in_child(payload)


def test_pickle_through_a_spawned_process_pool():
    # What Dask and ProcessPoolExecutor do: the objects travel pickled to a fresh interpreter.
    sol, st, fl = states_mid_run()
    payloads = [pickle.dumps((sol, st, fl)), pickle.dumps((sol, st, fl), protocol=2)]
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        remote = list(pool.map(continue_in_child, payloads))
    local = continue_in_child(payloads[0])
    assert remote == [local, local]


def test_broken_states_are_refused():
    sol = SOLUTIONS["polynomial"]()
    state = list(sol.__getstate__())
    bad = sectan.Solution.__new__(sectan.Solution)
    with pytest.raises(ValueError, match="lower segments must be a float64 array of shape"):
        bad.__setstate__(tuple(state[:4] + [state[4][:, :5]] + state[5:]))
    seg = state[4].copy()
    seg[1, 0] += 1e-3
    with pytest.raises(sectan.InvalidArgument, match="lower segment 1"):
        bad.__setstate__(tuple(state[:4] + [seg] + state[5:]))
    with pytest.raises(ValueError, match="unknown forcing"):
        bad.__setstate__(tuple(["Nonsense"] + state[1:]))
    st = STEPPERS["adaptive"]()
    run_stepper(st, 0, 300)
    r, o, part, lo, hi = st.__getstate__()
    with pytest.raises(sectan.InvalidArgument, match="restore with the resistance and options"):
        sectan.Stepper.__new__(sectan.Stepper).__setstate__((r, sectan.Options(width_tol=1e-4), part, lo, hi))
    with pytest.raises(sectan.InvalidArgument, match="not one bracket"):
        sectan.Stepper.__new__(sectan.Stepper).__setstate__((r, o, part, hi, lo))
    with pytest.raises(TypeError):
        sectan.Stepper.__new__(sectan.Stepper).__setstate__(("no resistance", o, part, lo, hi))
    fl = FLEETS["per_ship"]()
    state = list(fl.__getstate__())
    upper = state[6].copy()
    upper[3, 2] = 0.5  # a cell index that is no integer
    with pytest.raises(ValueError, match="cell = 0.5 is not an integer"):
        sectan.Fleet.__new__(sectan.Fleet).__setstate__(tuple(state[:6] + [upper]))


def test_try_step_statuses():
    st = sectan.Stepper(sectan.PowerLaw(7.9e-5, 2.0), 1.0, OPT)
    assert st.try_step(0.1, 1e-3) == sectan.StepStatus.ok
    t = st.time
    assert st.try_step(-1.0, 1e-3) == sectan.StepStatus.invalid_argument
    assert st.try_step(0.1, float("nan")) == sectan.StepStatus.invalid_argument
    assert st.time == t
    rest = sectan.Stepper(sectan.PowerLaw(7.9e-5, 2.5), 0.0, OPT)
    assert rest.try_step(0.1, -1e-3) == sectan.StepStatus.domain_error
    runaway = sectan.Stepper(sectan.PowerLaw(-1.0, 2.0), 1.0, sectan.Options(width_tol=1e-3, max_intervals=200))
    assert runaway.try_step(10.0, 1.0) == sectan.StepStatus.blow_up
    busy = sectan.Stepper(sectan.PowerLaw(7.9e-5, 2.0), 0.5, sectan.Options(width_tol=1e-3, max_segments=1))
    assert busy.try_step(600.0, 5e-3) == sectan.StepStatus.failed
    with pytest.raises(sectan.SolverError):  # what step raises instead
        sectan.Stepper(sectan.PowerLaw(7.9e-5, 2.0), 0.5, sectan.Options(width_tol=1e-3, max_segments=1)).step(600.0, 5e-3)


def test_checkpoint_restore_and_set_resistance():
    st = STEPPERS["adaptive"]()
    run_stepper(st, 0, 500)
    cp = st.checkpoint()
    straight = run_stepper(st, 500, 2000)
    st.restore(cp)
    assert run_stepper(st, 500, 2000) == straight
    st.restore(cp)
    st.set_resistance(sectan.PowerLaw(0.1, 2.2))
    assert st.resistance.__getstate__() == (0.1, 2.2)
    rough = run_stepper(st, 500, 2000)
    assert rough != straight
    st.restore(cp)  # undoes set_resistance too
    assert st.resistance.__getstate__() == (0.05, 2.0)
    assert run_stepper(st, 500, 2000) == straight
    other = sectan.Stepper(sectan.PowerLaw(0.3, 2.0), 7.0, OPT)  # same kind of resistance: fine
    other.restore(cp)
    assert run_stepper(other, 500, 2000) == straight
    with pytest.raises(TypeError, match="another kind of resistance"):
        sectan.Stepper(sectan.SignedPowerLaw(0.05, 2.0), 1.0, OPT).restore(cp)
    with pytest.raises(TypeError, match="built with a .*PowerLaw, not a .*SignedPowerLaw"):
        st.set_resistance(sectan.SignedPowerLaw(0.05, 2.0))
    with pytest.raises(TypeError):  # a checkpoint shares the partition: in-process only
        pickle.dumps(cp)
    st.prebuild(0.0, 10.0)
    n = st.intervals
    assert n > 10 and pickle.loads(pickle.dumps(st)).intervals == n


def test_step_under_a_forcing_model_and_another_ship():
    # step(dt, model): the model in absolute time; stepping a piecewise-linear thrust step by step
    # gives what solve gives with it (as in C++, to 1e-12), and it pickles mid-run like the rest.
    r = sectan.PowerLaw(0.05, 2.0)
    ts = np.arange(0.0, 60.05, 0.1)
    f = forcing.PiecewiseLinear(ts.tolist(), (0.3 + 0.2 * np.sin(0.1 * ts)).tolist())
    st = sectan.Stepper(r, 1.0, OPT)
    for _ in range(300):
        st.step(0.1, f)
    twin = pickle.loads(pickle.dumps(st))
    for _ in range(300):
        st.step(0.1, f)
        twin.step(0.1, f)
    assert (twin.lower, twin.upper) == (st.lower, st.upper)
    sol = sectan.solve(r, f, 0.0, 1.0, st.time, OPT)
    assert abs(st.lower - sol.lower(st.time)) <= 1e-12 and abs(st.upper - sol.upper(st.time)) <= 1e-12
    with pytest.raises(TypeError, match="a number or a sectan.forcing model"):
        st.step(0.1, "thrust")
    a, b = st.copy(), st.copy()
    a.step(0.1, 1)  # an int, and a numpy scalar, are numbers
    b.step(0.1, np.float64(1.0))
    st.step(0.1, 1.0)
    assert (a.lower, a.upper) == (b.lower, b.upper) == (st.lower, st.upper)
    # another(y0): a ship of the same hull on this one's partition equals a Stepper anchored at
    # this one's seat (1.0), bit for bit.
    ship = st.another(2.5, t0=1.0)
    alone = sectan.Stepper(r, 2.5, sectan.Options(width_tol=1e-3, anchor=1.0), t0=1.0)
    fs = forces_at(0, 2000)
    assert ship.run(0.1, fs).tolist() == alone.run(0.1, fs).tolist()
