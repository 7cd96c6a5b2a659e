"""Fleet studies: the diagnosis of many voyages on a Dask distributed cluster.

    from sectan import fleet
    res = fleet.diagnose_voyages([(df, model), ("voyage2.csv", "ship.json"), ...],
                                 client=None, out_dir="reports")     # one row per voyage

Each voyage is one task (sectan.diagnosis.diagnose in a worker); the rows are gathered into one
DataFrame and, with out_dir, every report is written as <out_dir>/<voyage>.json by the caller
(workers need no shared file system for the reports; voyages given as paths must be readable
where the workers run). client=None starts a LocalCluster with one single-threaded worker
process per core and closes it afterwards; pass a dask.distributed.Client, or a scheduler address
("tcp://host:8786"), to run on a cluster of many machines. On one machine this buys nothing over
plain processes (docs/python.md measures it); it pays off once a cluster has more cores than one
machine. Needs the `fleet` extra: pip install "sectan[fleet]".
"""
from __future__ import annotations

import math
import os
import time
from typing import Any, Iterable, Mapping, Optional, Sequence, Union

from . import diagnosis

#: the columns of diagnose_voyages' result, in order
COLUMNS = ["voyage", "status", "best", "shrink", "heldout_gap", "nominal_gap", "noise_sigma", "runs", "samples",
           "spans", "reason", "seconds", "error"]


def _name_of(data, i: int) -> str:
    if isinstance(data, (str, os.PathLike)):
        return os.path.splitext(os.path.basename(os.fspath(data)))[0]
    return f"voyage{i:04d}"


def _normalise(voyages: Iterable, model) -> list[tuple[str, Any, Any]]:
    """(name, data, model) for every voyage: (data, model) pairs, {"name", "data", "model"} dicts,
    or bare data (then `model` is used)."""
    out = []
    for i, v in enumerate(voyages):
        if isinstance(v, Mapping):
            data, m = v["data"], v.get("model", model)
            name = v.get("name") or _name_of(data, i)
        elif isinstance(v, tuple):
            data, m = v[0], v[1] if len(v) > 1 else model
            name = v[2] if len(v) > 2 else _name_of(data, i)
        else:
            data, m, name = v, model, _name_of(v, i)
        if m is None:
            raise ValueError(f"voyage {name}: no model (give (data, model) pairs or model=)")
        out.append((str(name), data, m))
    names = [n for n, _, _ in out]
    if len(set(names)) != len(names):
        raise ValueError("voyage names must be unique (their reports are <out_dir>/<name>.json)")
    return out


def diagnose_one(name: str, data, model, options: Optional[Mapping[str, Any]] = None) -> tuple[dict, Optional[dict]]:
    """One voyage: (its result row, its report dict or None on error). What every task runs;
    an error is recorded in the row, not raised, so one bad voyage does not stop a study."""
    start = time.perf_counter()
    row: dict[str, Any] = {c: None for c in COLUMNS}
    row["voyage"] = name
    try:
        rep = diagnosis.diagnose(data, model, **dict(options or {}))
    except Exception as e:  # recorded per voyage
        row.update(status="error", error=f"{type(e).__name__}: {e}", seconds=time.perf_counter() - start)
        return row, None
    v = rep["verdict"]
    row.update(
        status=v["status"],
        best="+".join(v.get("effects") or []) or None,
        shrink=v.get("shrink"),
        heldout_gap=rep["candidates"][0]["heldout_gap"] if rep["candidates"] else None,
        nominal_gap=rep["nominal"]["gap"],
        noise_sigma=rep["noise_sigma"],
        runs=rep["runs"] if isinstance(rep["runs"], int) else len(rep["runs"]),
        samples=rep["samples"],
        spans=len(rep["spans"]),
        reason=v.get("reason"),
        seconds=time.perf_counter() - start,
    )
    return row, dict(rep)


def _client_of(client):
    """(client, close): a given Client, one connected to an address, or a new LocalCluster."""
    from dask.distributed import Client, LocalCluster

    if client is None:
        cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        c = Client(cluster)

        def close():
            c.close()
            cluster.close()

        return c, close
    if isinstance(client, str):
        c = Client(client)
        return c, c.close
    return client, lambda: None


def _wait(futures, progress):
    """Waits for every future, showing a progress bar (tqdm, or Dask's own)."""
    from dask.distributed import as_completed

    if progress in (False, None):
        return
    if progress == "dask":
        from dask.distributed import progress as dask_progress

        dask_progress(futures)
        return
    try:
        from tqdm.auto import tqdm
    except ImportError:
        from dask.distributed import progress as dask_progress

        dask_progress(futures)
        return
    with tqdm(total=len(futures), desc="voyages", unit="voyage") as bar:
        for _ in as_completed(futures):
            bar.update(1)


def diagnose_voyages(
    voyages: Iterable,
    client=None,
    *,
    model=None,
    out_dir: Optional[Union[str, "os.PathLike[str]"]] = None,
    effects: Optional[Sequence[str]] = None,
    jobs: int = 1,
    progress: Union[bool, str] = True,
):
    """Diagnoses every voyage on Dask and returns one DataFrame row per voyage (COLUMNS).

    voyages: (data, model[, name]) tuples, {"name", "data", "model"} dicts, or bare data with
    model=; data is a DataFrame or a trial CSV path, model a dict or a model JSON path.
    client: a dask.distributed.Client, a scheduler address, or None (a LocalCluster, one worker
    process per core, closed afterwards). out_dir: write <out_dir>/<voyage>.json (the full
    reports). effects, jobs: as for sectan.diagnosis.diagnose (jobs threads inside each task).
    progress: True (tqdm if installed, else Dask's bar), "dask", or False.
    """
    import json

    import pandas as pd

    items = _normalise(voyages, model)
    options = {"effects": list(effects) if effects else None, "jobs": int(jobs)}
    c, close = _client_of(client)
    try:
        futures = [c.submit(diagnose_one, name, data, m, options, key=f"sectan-voyage-{k}-{name}", pure=False)
                   for k, (name, data, m) in enumerate(items)]
        _wait(futures, progress)
        results = c.gather(futures)
    finally:
        close()
    if out_dir is not None:
        os.makedirs(out_dir, exist_ok=True)
        for row, rep in results:
            if rep is not None:
                with open(os.path.join(out_dir, f"{row['voyage']}.json"), "w") as f:
                    json.dump(rep, f, indent=2)
                    f.write("\n")
    frame = pd.DataFrame([row for row, _ in results], columns=COLUMNS)
    return frame


def summarise(result) -> dict:
    """Counts of the verdicts and of the best effects over a diagnose_voyages result."""
    return {
        "voyages": int(len(result)),
        "status": {k: int(v) for k, v in result["status"].value_counts().items()},
        "best": {k: int(v) for k, v in result["best"].dropna().value_counts().items()},
        "seconds_per_voyage": float(result["seconds"].mean()) if len(result) else math.nan,
    }


__all__ = ["COLUMNS", "diagnose_one", "diagnose_voyages", "summarise"]
