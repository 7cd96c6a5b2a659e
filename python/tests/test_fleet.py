"""sectan.fleet on Dask: a small LocalCluster study, one row per voyage, reports written."""
import json

import pytest

import sectan

pytest.importorskip("pandas")
pytest.importorskip("dask.distributed")
if not sectan.has_diagnosis():
    pytest.skip("sectan was built without sectan.diagnosis (Ceres)", allow_module_level=True)
from dask.distributed import Client, LocalCluster  # noqa: E402

from sectan import diagnosis, fleet  # noqa: E402

MODEL = {"mass": 1e7, "d": 15625.0, "l": 2.0, "thrust_factor": 1.0}


def test_diagnose_voyages(tmp_path):
    df = diagnosis.synth(effects=["added_mass:k=0.3"], seed=1, runs=2, samples=600)
    path = tmp_path / "second.csv"
    diagnosis.synth(effects=["current:c=0.3"], seed=2, runs=2, samples=600, path=path)
    voyages = [(df, MODEL), (str(path), MODEL), {"name": "broken", "data": tmp_path / "missing.csv", "model": MODEL}]
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        res = fleet.diagnose_voyages(voyages, client=client, out_dir=tmp_path / "reports", progress=False,
                                     effects=["added_mass", "current"])
    assert res["voyage"].tolist() == ["voyage0000", "second", "broken"]
    assert res.loc[0, "status"] == "explained" and res.loc[0, "best"] == "added_mass"
    assert res.loc[1, "best"] == "current"
    assert res.loc[2, "status"] == "error" and "missing.csv" in res.loc[2, "error"]
    rep = json.loads((tmp_path / "reports" / "voyage0000.json").read_text())
    direct = diagnosis.diagnose(df, MODEL, effects=["added_mass", "current"])
    assert rep["verdict"] == direct["verdict"]  # the same report as a local call
    assert not (tmp_path / "reports" / "broken.json").exists()
    assert fleet.summarise(res)["status"]["explained"] == 2


def test_names_must_be_unique():
    with pytest.raises(ValueError, match="unique"):
        fleet.diagnose_voyages([("a.csv", MODEL), ("a.csv", MODEL)], client=object())
