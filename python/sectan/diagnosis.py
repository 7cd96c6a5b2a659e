"""Sim-to-real diagnosis: why a simulation and the real ship disagree (sectan::diagnosis).

    from sectan import diagnosis
    df = diagnosis.synth(effects=["added_mass:k=0.3"], seed=1, runs=2, samples=600)
    rep = diagnosis.diagnose(df, {"mass": 1e7, "d": 15625.0, "l": 2.0, "thrust_factor": 1.0})
    rep["verdict"]["status"]          # "explained", "unexplained" or "none"
    rep.candidates                    # the ranked candidates as a DataFrame

The work is C++'s run_diagnosis (the pipeline of sectan-diagnose) and its JSON report
(schema "sectan.diagnosis/1"); this module only moves data in and out. Needs the package built
with Ceres (sectan.has_diagnosis()) and pandas.
"""
from __future__ import annotations

import json
import os
import tempfile
from typing import Any, Callable, Iterable, Mapping, Optional, Sequence, Union

try:
    from . import _diagnosis
except ImportError as e:  # built without Ceres / nlohmann-json / SUNDIALS
    raise ImportError(
        "sectan.diagnosis is not available: the package was built without sectan::diagnosis "
        "(Debian: libceres-dev nlohmann-json3-dev libsundials-dev, then reinstall)"
    ) from e

#: the ship of sectan-synth's default nominal model
DEFAULT_MODEL = {"mass": 1.0e7, "d": 15625.0, "l": 2.0, "thrust_factor": 1.0}

PathLike = Union[str, "os.PathLike[str]"]


class Report(dict):
    """The JSON report (schema "sectan.diagnosis/1") as a dict, with a few accessors."""

    summary: str = ""

    @property
    def verdict(self) -> dict:
        """The verdict: status ("explained", "unexplained", "none"), best effect, reason, ..."""
        return self["verdict"]

    @property
    def status(self) -> str:
        return self["verdict"]["status"]

    @property
    def candidates(self):
        """The ranked candidates as a pandas DataFrame (one row per candidate, best first)."""
        import pandas as pd

        rows = []
        for rank, c in enumerate(self["candidates"], start=1):
            row = {"rank": rank, "effects": "+".join(c["effects"])}
            row.update({k: v for k, v in c.items() if not isinstance(v, (list, dict))})
            for k, v in c["params"].items():
                row[f"param:{k}"] = v
            for k, v in c["stderr"].items():
                row[f"stderr:{k}"] = v
            rows.append(row)
        return pd.DataFrame(rows)

    def to_json(self, path: Optional[PathLike] = None, indent: int = 2) -> str:
        """The report as JSON text; also written to `path` when given."""
        text = json.dumps(dict(self), indent=indent)
        if path is not None:
            with open(path, "w") as f:
                f.write(text + "\n")
        return text


def _csv_of(data) -> tuple[str, str]:
    """(CSV text, source name) of a DataFrame or a CSV path."""
    if isinstance(data, (str, os.PathLike)):
        path = os.fspath(data)
        with open(path, newline="") as f:
            return f.read(), path
    to_csv = getattr(data, "to_csv", None)
    if to_csv is None:
        raise TypeError("data must be a pandas DataFrame or the path of a trial CSV")
    # Shortest round-trip numbers: the C++ reader gets the DataFrame's doubles exactly.
    return to_csv(index=False, float_format=None), "<DataFrame>"


def _model_of(model) -> tuple[str, str]:
    """(JSON text, source name) of a dict or a JSON path."""
    if isinstance(model, Mapping):
        return json.dumps(dict(model)), "<dict>"
    if isinstance(model, (str, os.PathLike)):
        path = os.fspath(model)
        with open(path) as f:
            return f.read(), path
    raise TypeError("model must be a dict {mass, d, l, thrust_factor} or the path of a model JSON")


def diagnose(
    data,
    model,
    *,
    effects: Optional[Sequence[str]] = None,
    channels: Optional[Sequence[str]] = None,
    jobs: int = 1,
    holdout=None,
    progress: Optional[Callable[[int, int], Any]] = None,
    html: Optional[PathLike] = None,
    out: Optional[PathLike] = None,
) -> Report:
    """Diagnoses trial `data` against the nominal `model` (sectan-diagnose's pipeline).

    data: a DataFrame with columns run, t, thrust, speed [, heading, wind, channels...] or a CSV
    path; model: {mass, d, l, thrust_factor} or a JSON path. effects: ids to try (default: the
    catalogue); channels: columns to build force terms from (default: every extra column);
    jobs: fit threads; holdout: trials (DataFrame or path) to validate on instead of
    leave-one-run-out; progress(done, total) is called as fits finish; html/out: also write the
    HTML report (needs gnuplot) / the JSON report there. Returns the report as a dict (Report).
    """
    csv, source = _csv_of(data)
    model_json, model_source = _model_of(model)
    holdout_csv = _csv_of(holdout)[0] if holdout is not None else None
    report_json, summary = _diagnosis.run(
        csv, source, model_json, model_source, list(effects or []), list(channels or []), int(jobs),
        holdout_csv, progress, os.fspath(html) if html is not None else None,
    )
    rep = Report(json.loads(report_json))
    rep.summary = summary
    if out is not None:
        rep.to_json(out)
    return rep


def _effect(e) -> tuple[str, dict]:
    """"id:name=value,..." (sectan-synth's --effect), (id, {name: value}) or {"id": ..., params}."""
    if isinstance(e, str):
        eid, _, rest = e.partition(":")
        params = {}
        for kv in filter(None, rest.split(",")):
            name, eq, value = kv.partition("=")
            if not eq:
                raise ValueError(f"effect '{e}': expected name=value, got '{kv}'")
            try:
                params[name] = float(value)
            except ValueError:
                raise ValueError(f"effect '{e}': '{value}' is not a number") from None
        return eid, params
    if isinstance(e, Mapping):
        d = dict(e)
        return d.pop("id"), {k: float(v) for k, v in d.get("params", d).items()}
    eid, params = e
    return eid, {k: float(v) for k, v in params.items()}


def synth(
    effects: Iterable = (),
    *,
    model=None,
    seed: int = 1,
    runs: int = 4,
    samples: int = 3600,
    dt: Optional[float] = None,
    jitter: Optional[float] = None,
    noise_white: Optional[float] = None,
    noise_ar1: Optional[float] = None,
    ar1_time: Optional[float] = None,
    wind: Optional[float] = None,
    path: Optional[PathLike] = None,
):
    """Blind-test trial data of a true ship with withheld `effects` (sectan-synth) as a DataFrame.

    effects: "id:name=value,..." strings (sectan-synth's --effect), or (id, {name: value}) pairs.
    model: the nominal ship (dict or JSON path; default DEFAULT_MODEL). The other arguments are
    sectan-synth's flags. The values are those of the CSV sectan-synth writes (same rounding);
    `path` keeps that CSV.
    """
    import pandas as pd

    model_json = _model_of(model)[0] if model is not None else None
    effs = [_effect(e) for e in effects]
    tmp = None
    if path is None:
        fd, tmp = tempfile.mkstemp(suffix=".csv", prefix="sectan-synth-")
        os.close(fd)
    target = os.fspath(path) if path is not None else tmp
    try:
        _diagnosis.synth(target, effs, model_json, int(seed), int(runs), int(samples), dt, jitter, noise_white,
                         noise_ar1, ar1_time, wind)
        # round trip: the same doubles the C++ reader parses from this file (pandas 3's default)
        precision = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
        return pd.read_csv(target, dtype={"run": str}, **precision)
    finally:
        if tmp is not None:
            os.unlink(tmp)


def catalogue() -> list[str]:
    """The ids of the catalogue's effects (what diagnose tries by default, besides channel terms)."""
    return list(_diagnosis.catalogue())


__all__ = ["DEFAULT_MODEL", "Report", "catalogue", "diagnose", "synth"]
