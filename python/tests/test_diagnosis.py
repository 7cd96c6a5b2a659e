"""sectan.diagnosis from Python: the pinned calls, DataFrame and file inputs give the same report."""
import json

import pytest

import sectan

pd = pytest.importorskip("pandas")
if not sectan.has_diagnosis():
    pytest.skip("sectan was built without sectan.diagnosis (Ceres)", allow_module_level=True)
from sectan import diagnosis  # noqa: E402

MODEL = {"mass": 1e7, "d": 15625.0, "l": 2.0, "thrust_factor": 1.0}


@pytest.fixture(scope="module")
def data():
    return diagnosis.synth(effects=["added_mass:k=0.3"], seed=1, runs=2, samples=600)


def test_synth_is_a_dataframe(data, tmp_path):
    assert list(data.columns[:4]) == ["run", "t", "thrust", "speed"]
    assert len(data) == 1200 and data["run"].nunique() == 2
    again = diagnosis.synth(effects=[("added_mass", {"k": 0.3})], seed=1, runs=2, samples=600, path=tmp_path / "d.csv")
    pd.testing.assert_frame_equal(data, again)
    assert (tmp_path / "d.csv").exists()


def test_diagnose_finds_the_added_mass(data):
    rep = diagnosis.diagnose(data, MODEL)
    assert rep["schema"] == "sectan.diagnosis/1"
    assert rep["verdict"]["status"] == "explained" and rep.status == "explained"
    assert rep.verdict["effects"] == ["added_mass"]
    assert rep.verdict["params"]["added_mass.k"] == pytest.approx(0.3, abs=0.03)
    c = rep.candidates
    assert c.loc[0, "effects"] == "added_mass" and c["rank"].tolist()[:2] == [1, 2]
    assert "verdict: explained by added_mass" in rep.summary


def test_files_give_the_same_report(data, tmp_path):
    data.to_csv(tmp_path / "trial.csv", index=False)
    (tmp_path / "model.json").write_text(json.dumps(MODEL))
    a = diagnosis.diagnose(data, MODEL, effects=["added_mass", "current"])
    b = diagnosis.diagnose(tmp_path / "trial.csv", tmp_path / "model.json", effects=["added_mass", "current"],
                           out=tmp_path / "rep.json")
    for k in ("verdict", "candidates", "noise", "nominal"):
        assert a[k] == b[k]
    assert json.loads((tmp_path / "rep.json").read_text())["verdict"] == b["verdict"]


def test_progress_and_errors(data):
    seen = []
    diagnosis.diagnose(data, MODEL, effects=["added_mass"], progress=lambda d, t: seen.append((d, t)))
    assert seen and seen[-1][0] == seen[-1][1]
    with pytest.raises(RuntimeError, match="missing field 'l'"):
        diagnosis.diagnose(data, {"mass": 1e7, "d": 1.0, "thrust_factor": 1.0})
    with pytest.raises(sectan.InputError, match="unknown effect id 'no_such_effect'"):
        diagnosis.diagnose(data, MODEL, effects=["no_such_effect"])
    with pytest.raises(sectan.InputError):
        diagnosis.diagnose(data.iloc[:5], MODEL)
    assert "added_mass" in diagnosis.catalogue()
