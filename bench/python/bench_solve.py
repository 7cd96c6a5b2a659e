"""solve + 3,600 evaluations of both bounds from Python vs the same call in C++ (median of N per round, fastest of 5 alternating rounds).

    python bench/python/bench_solve.py [reps]     # needs the installed package and a C++ compiler

Timing only (a benchmark, not a test): prints both medians and their ratio per case.
"""
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

import sectan
from sectan import forcing

ROOT = pathlib.Path(__file__).resolve().parents[2]
ROUNDS = 5


def median_us(fn, reps):
    fn()
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e6)
    return float(np.median(times))


def main():
    reps = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    opt = sectan.Options(width_tol=1e-3)
    ts = np.linspace(0.0, 4.0, 3600)
    orders = forcing.PiecewiseConstant([0.0, 1.0, 2.5], [2.0, 0.5, 3.0])
    poly = forcing.Polynomial([1.0, 0.0, 1.0])

    def polynomial():
        sol = sectan.solve(sectan.PowerLaw(1.0, 2.0), poly, 0.0, 4.0, 4.0, opt)
        return sol.lower(ts).sum() + sol.upper(ts).sum()

    def engine_orders():
        sol = sectan.solve(sectan.PowerLaw(0.5, 2.0), orders, 0.0, 1.0, 4.0, opt)
        return sol.lower(ts).sum() + sol.upper(ts).sum()

    cxx = shutil.which("c++") or shutil.which("g++")
    with tempfile.TemporaryDirectory() as d:
        exe = pathlib.Path(d) / "bench_solve"
        subprocess.run([cxx, "-std=c++20", "-O3", "-DNDEBUG", "-I", str(ROOT / "include"), "-I", "/usr/include/eigen3",
                        str(ROOT / "bench" / "python" / "bench_solve.cpp"), "-o", str(exe)], check=True)
        # Rounds alternate Python and C++ so that a load burst on this shared machine hits both
        # alike; each side's fastest round is compared (and the spread of per-round ratios shown).
        rounds = {"polynomial": [], "engine_orders": []}
        for _ in range(ROUNDS):
            py = {"polynomial": median_us(polynomial, reps), "engine_orders": median_us(engine_orders, reps)}
            out = subprocess.run([str(exe), str(reps)], check=True, capture_output=True, text=True).stdout
            c = {line.split()[0]: float(line.split()[1]) for line in out.splitlines()}
            for k in rounds:
                rounds[k].append((py[k], c[k]))
    for k, r in rounds.items():
        p, c = min(x for x, _ in r), min(y for _, y in r)
        ratios = sorted(x / y for x, y in r)
        print(f"{k:14s} python {p:9.1f} us   C++ {c:9.1f} us   ratio {p / c:.3f}"
              f"   (per round {ratios[0]:.2f}..{ratios[-1]:.2f}, {ROUNDS} rounds)")


if __name__ == "__main__":
    main()
