import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def pytest_report_header(config):
    import sectan

    return f"sectan {sectan.__version__} from {os.path.dirname(sectan.__file__)}; diagnosis: {sectan.has_diagnosis()}"


@pytest.fixture(scope="session")
def root():
    return ROOT
