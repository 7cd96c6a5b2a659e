#!/usr/bin/env python3
"""Turns a sectan_bench JSON run into CSV, gnuplot data, ratios and the tables of docs/benchmarks.md.

    analyze.py RESULTS.json [MORE.json ...] OUTDIR [--doc docs/benchmarks.md] [--command "..."]

Writes OUTDIR/results.csv (one row per benchmark: the median over repetitions when there are
several), OUTDIR/summary.json (the target ratios), OUTDIR/tables.md and OUTDIR/plot/*.dat for
bench/plots.gp. With --doc, the text between "<!-- results:begin -->" and "<!-- results:end -->"
in that file is replaced by tables.md, so every number in the doc comes from this run.

Times are CPU time per solve (the process is single-threaded, and CPU time is less disturbed
than wall time when other jobs share the cores); wall time is in the CSV too. The "cost of an
accuracy eps" of a method is read off its Pareto front (runs that no other run beats in both
error and time), interpolated linearly in log-log between front points; for sectan the error is
its certified half-width, for CVODE its actual max error against the reference.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

COUNTERS = ["width_tol", "rtol", "atol", "half_width", "error", "segments", "switches", "intervals",
            "outputs", "steps", "rhs_evals", "pieces", "edges", "evaluations"]
ACCURACY_GROUPS = ["example1", "ship", "tanker22", "sampled"]
TARGET_BAND = [1e-2, 3e-3, 1e-3, 3e-4, 1e-4]
TARGET_TIGHT = 1e-6
# Issue 15's side-by-side table: the ratio to CVODE at these eps, per workload, with its targets.
ISSUE15_EPS = [1e-2, 1e-3, 1e-4, 1e-6]
ISSUE15_TARGETS = {"example1/sectan_lambda": [10, 5, 3, 1], "tanker22/sectan": [10, 10, 10, 3]}
WORKLOAD_LABEL = {"example1/sectan": "paper Example 1, [0,4], 40 outputs, closed-form polynomial forcing",
                  "example1/sectan_lambda": "paper Example 1, [0,4], 40 outputs, forcing as a plain lambda",
                  "ship/sectan": "tanker hour, l = 2, six engine orders, 3600 outputs",
                  "tanker22/sectan": "tanker hour, l = 2.2, six engine orders, 3600 outputs",
                  "sampled/sectan": "tanker hour (l = 2), 3600 thrust samples, piecewise linear"}
# The default bracket order (bench/cases.hpp bracket_orders(): its variants carry no suffix).
DEFAULT_ORDER = "secant_tangent"


def parse_name(name):
    """group/variant/key:value[/iterations:...] -> (group, variant, key, value)."""
    parts = [p for p in name.split("/") if not re.match(r"^(iterations|repeats|min_time|real_time)", p)]
    group = parts[0]
    variant = parts[1] if len(parts) > 1 else ""
    key, value = "", ""
    if len(parts) > 2 and ":" in parts[2]:
        key, value = parts[2].split(":", 1)
    elif len(parts) > 2:
        value = parts[2]
    return group, variant, key, value


def to_us(value, unit):
    return value * {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[unit]


def load(paths):
    data = {"context": {}, "benchmarks": []}
    for path in paths:
        with open(path) as f:
            d = json.load(f)
        data["context"] = data["context"] or d.get("context", {})
        data["benchmarks"] += d["benchmarks"]
    rows, cvs = {}, {}
    has_median = any(b.get("aggregate_name") == "median" for b in data["benchmarks"])
    for b in data["benchmarks"]:
        run_type = b.get("run_type", "iteration")
        base = b.get("run_name", b["name"])
        if run_type == "aggregate":
            if b.get("aggregate_name") == "cv":
                cvs[base] = b.get("cpu_time", float("nan"))
            if b.get("aggregate_name") != "median":
                continue
        elif has_median and b.get("repetitions", 1) > 1:
            continue
        group, variant, key, value = parse_name(base)
        row = {"name": base, "group": group, "variant": variant, "param": key, "value": value,
               "cpu_us": to_us(b["cpu_time"], b["time_unit"]), "real_us": to_us(b["real_time"], b["time_unit"]),
               "iterations": b.get("iterations", 0), "failed": bool(b.get("error_occurred", False)),
               "error_message": b.get("error_message", "")}
        for c in COUNTERS:
            if c in b:
                row[c] = b[c]
        # Counters of suites this script has no dedicated table for (e.g. the stepper's).
        standard = {"family_index", "per_family_instance_index", "repetitions", "repetition_index", "threads",
                    "iterations", "real_time", "cpu_time"}
        row["extra"] = {k: v for k, v in b.items() if isinstance(v, (int, float)) and not isinstance(v, bool)
                        and k not in standard and k not in COUNTERS}
        rows[base] = row
    for base, cv in cvs.items():
        if base in rows:
            rows[base]["cv_cpu"] = cv
    return data.get("context", {}), list(rows.values())


def series(rows, group, variant):
    return [r for r in rows if r["group"] == group and r["variant"] == variant and not r["failed"]]


def accuracy_of(r):
    """What the comparison calls eps: sectan's certified half-width, CVODE's actual error."""
    return r["half_width"] if "half_width" in r else r.get("error", float("nan"))


def pareto(points):
    """(eps, time) points no other point beats in both, sorted by eps."""
    pts = sorted((e, t) for e, t in points if e > 0 and math.isfinite(e) and t > 0)
    front, best = [], float("inf")
    for e, t in pts:
        if t < best:
            front.append((e, t))
            best = t
    return front


def cost_at(front, eps):
    """(time, exact) to reach eps; exact False when only a bound (eps beyond the cheapest run)."""
    if not front or eps < front[0][0]:
        return None, False
    if eps >= front[-1][0]:
        return front[-1][1], False
    for (e1, t1), (e2, t2) in zip(front, front[1:]):
        if e1 <= eps <= e2:
            if e2 == e1:
                return min(t1, t2), True
            w = (math.log(eps) - math.log(e1)) / (math.log(e2) - math.log(e1))
            return math.exp(math.log(t1) + w * (math.log(t2) - math.log(t1))), True
    return None, False


def loglog_slope(xs, ys):
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else float("nan")


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    return str(v)


def sort_key(r):
    try:
        return float(r["value"])
    except ValueError:
        return 0.0


def write_dat(path, header, lines):
    with open(path, "w") as f:
        f.write("# " + " ".join(header) + "\n")
        for line in lines:
            f.write(" ".join(fmt(v, 6) for v in line) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json", nargs="+", help="sectan_bench JSON output(s); several are merged")
    ap.add_argument("outdir")
    ap.add_argument("--doc", help="markdown file whose results block is replaced")
    ap.add_argument("--command", default="bench/run.sh", help="the command that produced the run (for the doc)")
    ap.add_argument("--machine", default="", help="machine description (lscpu model, cores)")
    ap.add_argument("--revision", default="", help="source revision the benchmark was built from")
    args = ap.parse_args()

    context, rows = load(args.json)
    if not rows:
        sys.exit(f"analyze.py: no benchmarks in {' '.join(args.json)}")
    os.makedirs(os.path.join(args.outdir, "plot"), exist_ok=True)

    # ---- CSV
    cols = ["name", "group", "variant", "param", "value", "cpu_us", "real_us", "cv_cpu", "iterations"] + COUNTERS + ["failed", "error_message"]
    with open(os.path.join(args.outdir, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)

    md = []
    summary = {"context": {k: context.get(k) for k in ("date", "host_name", "num_cpus", "mhz_per_cpu", "library_build_type")},
               "targets": {}}
    failed = [r for r in rows if r["failed"]]
    if failed:
        md.append(f"**{len(failed)} benchmark(s) produced wrong results:** " +
                  "; ".join(f"`{r['name']}`: {r['error_message']}" for r in failed) + "\n")

    # ---- accuracy sweeps: tables, plot data, ratios
    for group in ACCURACY_GROUPS:
        variants = sorted({r["variant"] for r in rows if r["group"] == group})
        if not variants:
            continue
        md.append(f"\n### {group}: time per solve against accuracy\n")
        for v in variants:
            s = sorted(series(rows, group, v), key=sort_key, reverse=True)
            write_dat(os.path.join(args.outdir, "plot", f"{group}_{v}.dat"),
                      ["eps(certified half-width or actual error)", "cpu_us", "achieved_error", "segments", "real_us"],
                      [(accuracy_of(r), r["cpu_us"], r.get("error", float("nan")), r.get("segments", float("nan")), r["real_us"]) for r in s])
        sect = [v for v in variants if v.startswith("sectan")]
        cv = [v for v in variants if v.startswith("cvode")]
        if sect:
            md.append("| variant | width_tol | certified half-width | achieved error | segments | switches | CPU us/solve | wall us | cv |")
            md.append("|---|---|---|---|---|---|---|---|---|")
            for v in sect:
                for r in sorted(series(rows, group, v), key=sort_key, reverse=True):
                    md.append(f"| {v} | {r['value']} | {fmt(r.get('half_width'))} | {fmt(r.get('error'))} | {fmt(r.get('segments'))} | "
                              f"{fmt(r.get('switches'))} | {fmt(r['cpu_us'])} | {fmt(r['real_us'])} | {fmt(r.get('cv_cpu'), 2)} |")
            md.append("")
        if cv:
            md.append("| variant | rtol | actual error | steps | rhs evals | CPU us/solve | wall us | cv |")
            md.append("|---|---|---|---|---|---|---|---|")
            for v in cv:
                for r in sorted(series(rows, group, v), key=sort_key, reverse=True):
                    md.append(f"| {v} | {r['value']} | {fmt(r.get('error'))} | {fmt(r.get('steps'))} | {fmt(r.get('rhs_evals'))} | "
                              f"{fmt(r['cpu_us'])} | {fmt(r['real_us'])} | {fmt(r.get('cv_cpu'), 2)} |")
            md.append("")
        for sv in (sect if cv else []):
            sf = pareto([(accuracy_of(r), r["cpu_us"]) for r in series(rows, group, sv)])
            cfs = {v: pareto([(accuracy_of(r), r["cpu_us"]) for r in series(rows, group, v)]) for v in cv}
            side = []
            for eps in ISSUE15_EPS:
                ts, _ = cost_at(sf, eps)
                known = [t for t in (cost_at(cfs[v], eps)[0] for v in cv) if t is not None]
                side.append(min(known) / ts if known and ts is not None else None)
            summary.setdefault("issue15", {})[f"{group}/{sv}"] = dict(zip([str(e) for e in ISSUE15_EPS], side))
            if sv != "sectan":
                md.append(f"**Ratios ({group}, {sv})** at 1e-2, 1e-3, 1e-4, 1e-6: " + ", ".join(fmt(x) for x in side) + ".\n")
                continue
            md.append(f"**Ratios ({group})**: CPU time of the faster CVODE method at actual error eps, divided by sectan's "
                      "at certified half-width eps (> 1: sectan faster). Target: >= 10 on [1e-4, 1e-2], >= 1 at 1e-6.\n")
            md.append("| eps | sectan us | " + " | ".join(f"{v} us" for v in cv) + " | ratio | target | met | sectan segments | budget ns/segment |")
            md.append("|---|---|" + "---|" * len(cv) + "---|---|---|---|---|")
            tgt = []
            for eps in TARGET_BAND + [TARGET_TIGHT]:
                ts, ts_exact = cost_at(sf, eps)
                tc = {v: cost_at(cfs[v], eps) for v in cv}
                known = [t for t, _ in tc.values() if t is not None]
                best = min(known) if known else None
                ratio = best / ts if best is not None and ts is not None else None
                need = 10.0 if eps in TARGET_BAND else 1.0
                met = None if ratio is None else ratio >= need
                note = "" if ts_exact else " (sectan: cheapest run)"
                # The run that certifies eps (largest half-width <= eps) and the cost per segment the
                # target allows it: (faster CVODE time / target ratio) / segments.
                runs = [r for r in series(rows, group, sv) if r["half_width"] <= eps]
                segs = max(runs, key=lambda r: r["half_width"])["segments"] if runs else None
                budget = best / need / segs * 1e3 if best is not None and segs else None
                tgt.append({"eps": eps, "sectan_us": ts, "cvode_us": {v: t for v, (t, _) in tc.items()}, "ratio": ratio,
                            "target": need, "met": met, "sectan_segments": segs, "budget_ns_per_segment": budget})
                md.append(f"| {eps:g} | {fmt(ts)}{note} | " + " | ".join(fmt(tc[v][0]) for v in cv) +
                          f" | {fmt(ratio)} | >= {need:g} | {'yes' if met else ('no' if met is not None else 'n/a')} |"
                          f" {fmt(segs)} | {fmt(budget)} |")
            md.append("")
            # How cost grows as eps shrinks (log-log slope of the front below 1e-3): sectan's segments
            # grow like eps^-1/2 (second-order lines), a high-order CVODE far more slowly.
            exps = []
            for v in ["sectan"] + cv:
                fr = [(e, t) for e, t in (sf if v == "sectan" else cfs[v]) if e <= 1e-3]
                slope = loglog_slope([e for e, _ in fr], [t for _, t in fr])
                summary.setdefault("cost_exponent", {})[f"{group}/{v}"] = slope
                exps.append(f"{v} {fmt(slope, 2)}")
            md.append("Cost exponent (log-log slope of time against eps, eps <= 1e-3): " + ", ".join(exps) + ".\n")
            summary["targets"][group] = tgt

    # ---- issue 15: the ratio to CVODE per workload, and the cost exponent of each bracket order
    if summary.get("issue15"):
        md.append("\n### Ratio to CVODE at 1e-2, 1e-3, 1e-4, 1e-6 (issue 15)\n")
        md.append("CPU time of the faster CVODE method (BDF or Adams) at actual max error eps over sectan's at certified "
                  "half-width eps, in the same run (> 1: sectan faster); target in brackets where issue 15 sets one.\n")
        md.append("| workload | variant | 1e-2 | 1e-3 | 1e-4 | 1e-6 |")
        md.append("|---|---|---|---|---|---|")
        for key, rat in summary["issue15"].items():
            # A workload's target holds for each of its variants (every order, outputs either way).
            tg = next((t for k, t in ISSUE15_TARGETS.items() if key == k or key.startswith(k + "_")), None)
            cells = []
            for k, eps in enumerate(ISSUE15_EPS):
                x = rat[str(eps)]
                cells.append(f"{fmt(x)}x" + (f" (>= {tg[k]}: {'yes' if x is not None and x >= tg[k] else 'no'})" if tg else ""))
            md.append(f"| {WORKLOAD_LABEL.get(key, key)} | `{key}` | " + " | ".join(cells) + " |")
        md.append("")
    orders = []
    for group in ACCURACY_GROUPS:
        for v in sorted({r["variant"] for r in rows if r["group"] == group and r["variant"].startswith("sectan")}):
            s = [r for r in series(rows, group, v) if 0 < r.get("half_width", 0) <= 1e-3 and r.get("segments", 0) > 0]
            if len(s) < 2:
                continue
            base = next((b for b in ("sectan_lambda", "sectan_evenly", "sectan") if v == b or v.startswith(b + "_")), v)
            order = v[len(base) + 1:] if v != base else DEFAULT_ORDER
            hw = [r["half_width"] for r in s]
            seg_slope = loglog_slope(hw, [r["segments"] for r in s])
            time_slope = loglog_slope(hw, [r["cpu_us"] for r in s])
            summary.setdefault("order_exponent", {})[f"{group}/{v}"] = {"order": order, "segments": seg_slope, "time": time_slope}
            orders.append(f"| {order} | {group} ({base}) | {len(s)} | {fmt(seg_slope, 2)} | {fmt(time_slope, 2)} |")
    if orders:
        md.append("\n### Cost exponent of each bracket order (issue 15)\n")
        md.append("Least-squares log-log slopes of segments and CPU time against the certified half-width, over the runs "
                  "certifying <= 1e-3 (an order-p bracket has segments ~ eps^(-1/p)).\n")
        md.append("| order | workload | runs | segments exponent | time exponent |")
        md.append("|---|---|---|---|---|")
        md.extend(orders)
        md.append("")

    # ---- cost against segments
    md.append("\n### Cost against segments\n")
    md.append("| sweep | points | log-log slope of CPU time vs segments | us per segment (min .. max) |")
    md.append("|---|---|---|---|")
    seg_sweeps = [(g, "sectan") for g in ACCURACY_GROUPS] + [("example1", "sectan_lambda"), ("scaling_segments", "sectan_edges")]
    for g, v in seg_sweeps:
        s = [r for r in series(rows, g, v) if r.get("segments", 0) > 0]
        if not s:
            continue
        s.sort(key=lambda r: r["segments"])
        write_dat(os.path.join(args.outdir, "plot", f"segments_{g}_{v}.dat"), ["segments", "cpu_us"], [(r["segments"], r["cpu_us"]) for r in s])
        per = [r["cpu_us"] / r["segments"] for r in s]
        # Only the upper half of the sweep: below ~100 segments fixed costs dominate.
        big = s[len(s) // 2:]
        slope = loglog_slope([r["segments"] for r in big], [r["cpu_us"] for r in big])
        summary.setdefault("segments", {})[f"{g}/{v}"] = {"slope_upper_half": slope, "us_per_segment": [min(per), max(per)]}
        md.append(f"| {g}/{v} | {len(s)} | {fmt(slope)} (upper half of the sweep) | {fmt(min(per))} .. {fmt(max(per))} |")
    md.append("")

    # ---- horizon and outputs
    for g, label in (("scaling_horizon", "hours"), ("scaling_outputs", "outputs")):
        vs = sorted({r["variant"] for r in rows if r["group"] == g})
        if not vs:
            continue
        md.append(f"\n### Cost against {label} (sectan width_tol 1e-4, CVODE rtol 1e-6)\n")
        md.append(f"| {label} | " + " | ".join(f"{v} CPU us (error)" for v in vs) + " |")
        md.append("|---|" + "---|" * len(vs))
        values = sorted({r["value"] for r in rows if r["group"] == g}, key=float)
        for val in values:
            cells = []
            for v in vs:
                r = next((x for x in series(rows, g, v) if x["value"] == val), None)
                cells.append(f"{fmt(r['cpu_us'])} ({fmt(r.get('error'), 2)})" if r else "n/a")
            md.append(f"| {val} | " + " | ".join(cells) + " |")
        if g == "scaling_outputs":
            # Least-squares line time = fixed + per_output * n: what one output costs each method.
            fits = []
            for v in vs:
                pts = [(float(r["value"]), r["cpu_us"]) for r in series(rows, g, v)]
                if len(pts) >= 2:
                    mx = sum(x for x, _ in pts) / len(pts)
                    my = sum(y for _, y in pts) / len(pts)
                    sxx = sum((x - mx) ** 2 for x, _ in pts)
                    b = sum((x - mx) * (y - my) for x, y in pts) / sxx
                    summary.setdefault("per_output", {})[v] = {"ns_per_output": b * 1e3, "fixed_us": my - b * mx}
                    fits.append(f"{v} {b * 1e3:.0f} ns per output + {my - b * mx:.0f} us")
            md.append("\nLinear fit of CPU time against outputs: " + "; ".join(fits) + ".")
        for v in vs:
            s = sorted(series(rows, g, v), key=sort_key)
            write_dat(os.path.join(args.outdir, "plot", f"{g}_{v}.dat"), [label, "cpu_us", "error"], [(float(r["value"]), r["cpu_us"], r.get("error", float("nan"))) for r in s])
        md.append("")

    # ---- evaluation
    ev = [r for r in rows if r["group"] == "evaluation" and not r["failed"]]
    if ev:
        md.append("\n### Evaluating a solved bracket (width_tol 1e-6, 1e6 random times)\n")
        md.append("| workload | call | segments | ns per call | target |")
        md.append("|---|---|---|---|---|")
        for r in sorted(ev, key=lambda r: (r["variant"], r["value"])):
            ns = r["cpu_us"] * 1e3 / r.get("evaluations", 1e6)
            summary.setdefault("evaluation", {})[f"{r['variant']}/{r['value']}"] = ns
            md.append(f"| {r['variant']} | {r['value']} | {fmt(r.get('segments'))} | {ns:.1f} | < 30 ns: {'yes' if ns < 30 else 'no'} |")
        md.append("\n(`mid` evaluates both bounds; `lower_array_sorted` is the Eigen-array overload over sorted times.)\n")

    # ---- stepper and fleet (issue 5): ship-steps per second against the explicit-Euler floor
    st = [r for r in rows if r["group"] == "stepper" and not r["failed"] and "items_per_second" in r["extra"]]
    if st:
        md.append("\n### Stepper and fleet: ship-steps per second (issue 5)\n")
        md.append("| scenario | form | ship-steps/s | ns per ship-step | x Euler floor | >= 5e7/s | within 4x Euler |")
        md.append("|---|---|---|---|---|---|---|")
        for sc in sorted({r["value"] for r in st}):
            in_sc = [r for r in st if r["value"] == sc]
            euler = next((r for r in in_sc if r["variant"] == "euler"), None)
            for r in sorted(in_sc, key=lambda r: r["variant"]):
                ips = r["extra"]["items_per_second"]
                slower = euler["extra"]["items_per_second"] / ips if euler else None
                summary.setdefault("stepper", {})[f"{sc}/{r['variant']}"] = {"ship_steps_per_second": ips, "x_euler": slower}
                md.append(f"| {sc} | {r['variant']} | {fmt(ips)} | {1e9 / ips:.1f} | {fmt(slower)} | "
                          f"{'yes' if ips >= 5e7 else 'no'} | {'n/a' if r['variant'] == 'euler' or slower is None else ('yes' if slower <= 4 else 'no')} |")
        md.append("")
    mixed = {f"{r['variant']}/{r['value']}": r["extra"]["items_per_second"] for r in st
             if r["value"] in ("mixed", "steady_mixed") or (r["value"] == "steady" and r["variant"] in ("fleet", "euler"))}
    if mixed:
        md.append("\nMixed hulls (issue 15, bench/bench_mixed.cpp): 10,000 ships, each its own d_i u^2, forcing changing every "
                  "500 steps of 0.1 s, width_tol 1e-3; Euler over the same ships in the same run.\n")
        md.append("| form | ship-steps/s | ns per ship-step | x Euler | target |")
        md.append("|---|---|---|---|---|")
        yn = lambda b: "yes" if b else "no"
        rows_m = [("10,000 steppers, each its own hull", "single/mixed", "euler/mixed",
                   lambda x, e: f">= 5e7/s: {yn(x >= 5e7)}; <= 8x Euler: {yn(e <= 8)}", ""),
                  ("mixed_fleet (one normalised partition)", "fleet_mixed/mixed", "euler/mixed", None, ""),
                  ("fleet of one hull, same forcing", "fleet/steady_mixed", "euler/steady_mixed", None, ""),
                  ("fleet of one hull, `stepper/fleet/steady` (issue 5)", "fleet/steady", "euler/steady", lambda x, e: f">= 5e8/s: {yn(x >= 5e8)}", ""),
                  ("Euler, each its own d_i", "euler/mixed", None, None, ""),
                  ("Euler, one d", "euler/steady_mixed", None, None, "")]
        for label, key, ref, ok, target in rows_m:
            if key not in mixed:
                continue
            ips = mixed[key]
            x = mixed[ref] / ips if ref in mixed else None
            summary.setdefault("mixed", {})[key] = {"ship_steps_per_second": ips, "x_euler": x}
            verdict = ok(ips, x) if ok and x is not None else target
            md.append(f"| {label} | {fmt(ips)} | {1e9 / ips:.2f} | {fmt(x)} | {verdict} |")
        if "fleet_mixed/mixed" in mixed and "fleet/steady_mixed" in mixed:
            md.append(f"\nThe mixed fleet takes {mixed['fleet/steady_mixed'] / mixed['fleet_mixed/mixed']:.2f}x the time of the one-hull fleet"
                      + (f"; it makes {mixed['fleet_mixed/mixed'] / mixed['single/mixed']:.1f}x the steppers' ship-steps/s" if "single/mixed" in mixed else "") + ".")
        md.append("")
    paired = [r for r in rows if r["group"] == "stepper" and r["variant"] == "paired" and not r["failed"] and "x_euler" in r["extra"]]
    if paired:
        md.append("\nPaired rounds (`stepper/paired/*`: a fleet step and an Euler sweep over the same ships timed in every "
                  "iteration; the fastest round of each, so noise hits both alike):\n")
        md.append("| scenario | fleet ns per ship-step | Euler ns | x Euler (fastest rounds) | x Euler (total times) | within 4x Euler |")
        md.append("|---|---|---|---|---|---|")
        for r in sorted(paired, key=lambda r: r["value"]):
            x = r["extra"]
            summary.setdefault("stepper", {})[f"{r['value']}/paired"] = {"x_euler": x["x_euler"], "x_euler_mean": x.get("x_euler_mean")}
            md.append(f"| {r['value']} | {x['fleet_ns']:.2f} | {x['euler_ns']:.2f} | {x['x_euler']:.2f} | {fmt(x.get('x_euler_mean'))} | "
                      f"{'yes' if x['x_euler'] <= 4 else 'no'} |")
        md.append("")

    # ---- anything else: a generic table with every counter
    known = set(ACCURACY_GROUPS) | {"scaling_segments", "scaling_horizon", "scaling_outputs", "evaluation", "stepper"}
    for g in sorted({r["group"] for r in rows} - known):
        md.append(f"\n### {g}\n")
        s = [r for r in rows if r["group"] == g]
        cs = [c for c in COUNTERS if any(c in r for r in s)]
        xs = sorted({k for r in s for k in r["extra"]})
        md.append("| benchmark | CPU us | wall us | " + " | ".join(cs + xs) + " |")
        md.append("|---|---|---|" + "---|" * len(cs + xs))
        for r in s:
            md.append(f"| {r['name']} | {fmt(r['cpu_us'])} | {fmt(r['real_us'])} | " + " | ".join(
                [fmt(r.get(c)) for c in cs] + [fmt(r["extra"].get(x)) for x in xs]) + " |")
        md.append("")

    ctx = summary["context"]
    head = [f"Run: {ctx.get('date')} on {args.machine or ctx.get('host_name')} "
            f"({ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz as Google Benchmark reports them); "
            f"command `{args.command}`" + (f", sources {args.revision}" if args.revision else "") + ". Times are medians of the repetitions; `cv` is the coefficient of variation "
            f"of the CPU time over them (noise)."]
    tables = "\n".join(head + md) + "\n"
    with open(os.path.join(args.outdir, "tables.md"), "w") as f:
        f.write(tables)
    with open(os.path.join(args.outdir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1, default=lambda o: None)

    if args.doc:
        with open(args.doc) as f:
            doc = f.read()
        begin, end = "<!-- results:begin -->", "<!-- results:end -->"
        if begin not in doc or end not in doc:
            sys.exit(f"analyze.py: {args.doc} has no {begin} ... {end} block")
        pre, rest = doc.split(begin, 1)
        _, post = rest.split(end, 1)
        with open(args.doc, "w") as f:
            f.write(pre + begin + "\n" + tables + end + post)
    print(f"analyze.py: {len(rows)} benchmarks, {len(failed)} failed; wrote {args.outdir}/results.csv, tables.md, summary.json")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
