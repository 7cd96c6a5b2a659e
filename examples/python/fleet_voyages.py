"""A fleet study on Dask: N synthetic voyages (default 100), each with a withheld effect, diagnosed
by sectan.fleet.diagnose_voyages; the verdicts as one table, every report as JSON.

    python examples/python/fleet_voyages.py                          # LocalCluster, one worker per core
    python examples/python/fleet_voyages.py --compare                # and the same with 2 plain processes
    python examples/python/fleet_voyages.py --scheduler tcp://head:8786   # a multi-node cluster

On a cluster every worker needs `pip install "sectan[fleet]"`; the voyages are DataFrames here, so
they travel with the tasks (no shared file system needed), and the reports come back to this process.
"""
import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor

from sectan import diagnosis, fleet

EFFECTS = ["added_mass:k=0.3", "current:c=0.3", "resistance_scale:s=0.15", "thrust_scale:eta=0.9",
           "engine_lag:tau=20", "sensor_bias:b=0.2", "wind_drag:k=300", "hump:amplitude=40000,speed=8,width=1"]


def voyages(n):
    """n synthetic voyages of sectan-synth's default ship: (DataFrame, model, name)."""
    out = []
    for i in range(n):
        eff = EFFECTS[i % len(EFFECTS)]
        df = diagnosis.synth(effects=[eff], seed=i + 1, runs=2, samples=600)
        out.append((df, diagnosis.DEFAULT_MODEL, f"voyage{i:03d}-{eff.split(':')[0]}"))
    return out


def _one(item):
    return fleet.diagnose_one(item[2], item[0], item[1])


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--voyages", type=int, default=100)
    p.add_argument("--out", default="fleet_reports")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address (default: a LocalCluster)")
    p.add_argument("--compare", action="store_true", help="also time 2 plain processes (ProcessPoolExecutor)")
    args = p.parse_args()

    start = time.perf_counter()
    items = voyages(args.voyages)
    print(f"{len(items)} voyages synthesised in {time.perf_counter() - start:.1f} s")

    if args.compare:  # first, so neither run has the machine warmer than the other
        start = time.perf_counter()
        with ProcessPoolExecutor(2) as pool:
            rows = [row for row, _ in pool.map(_one, items)]
        plain_s = time.perf_counter() - start
        print(f"2 plain processes: {len(items)} voyages in {plain_s:.1f} s")

    start = time.perf_counter()
    if args.scheduler is None:  # the LocalCluster diagnose_voyages would start, timed on its own
        from dask.distributed import Client, LocalCluster

        cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        cluster, client = None, args.scheduler
    started_s = time.perf_counter() - start
    start = time.perf_counter()
    res = fleet.diagnose_voyages(items, client=client, out_dir=args.out, progress=False)
    dask_s = time.perf_counter() - start
    if cluster is not None:
        client.close()
        cluster.close()
    os.makedirs(args.out, exist_ok=True)
    res.to_csv(os.path.join(args.out, "verdicts.csv"), index=False)
    print(res[["voyage", "status", "best", "shrink"]].to_string(index=False, max_rows=12))
    print(fleet.summarise(res))
    print(f"dask: {len(items)} voyages in {dask_s:.1f} s (+ {started_s:.1f} s to start the cluster)")
    if args.compare:
        same = [r["status"] for r in rows] == res["status"].tolist()
        print(f"dask / plain = {dask_s / plain_s:.2f} ({(dask_s + started_s) / plain_s:.2f} with the start); "
              f"same verdicts: {same}")


if __name__ == "__main__":
    main()
