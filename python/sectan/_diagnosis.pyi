"""
sectan diagnosis (C++): run_diagnosis and the blind-test generator; use sectan.diagnosis
"""

from collections.abc import Mapping, Sequence


def run(csv: str, source: str, model_json: str, model_source: str, effects: Sequence[str], channels: Sequence[str], jobs: int, holdout_csv: str | None = None, progress: object | None = None, html: str | None = None) -> tuple[str, str]: ...

def synth(path: str, effects: Sequence[tuple[str, Mapping[str, float]]], model_json: str | None = None, seed: int = 1, runs: int = 4, samples: int = 3600, dt: float | None = None, jitter: float | None = None, noise_white: float | None = None, noise_ar1: float | None = None, ar1_time: float | None = None, wind: float | None = None) -> str: ...

def catalogue() -> list[str]:
    """the ids of the catalogue's effects"""
