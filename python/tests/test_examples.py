"""The notebook-style examples in examples/python run as they are (in a temporary directory)."""
import runpy

import pytest


def test_bracket_example(root, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(root / "examples" / "python" / "bracket.py"), run_name="__main__")


def test_fleet_example_small(root, tmp_path, monkeypatch):
    pytest.importorskip("dask.distributed")
    import sectan

    if not sectan.has_diagnosis():
        pytest.skip("built without sectan.diagnosis")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr("sys.argv", ["fleet_voyages.py", "--voyages", "4", "--out", str(tmp_path / "out")])
    runpy.run_path(str(root / "examples" / "python" / "fleet_voyages.py"), run_name="__main__")
    assert (tmp_path / "out" / "verdicts.csv").exists()
