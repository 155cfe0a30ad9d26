"""Shared fixtures of the crashlab Python suite (ctest PythonTests runs it from the project
root with PYTHONPATH at the build's module: build/python)."""
import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "datasets" / "scenarios"
TBONE = SCENARIOS / "t-bone.yaml"


@pytest.fixture(autouse=True)
def at_root(monkeypatch):
    """Every test runs from the project root, as the docs' commands do."""
    monkeypatch.chdir(ROOT)


@pytest.fixture(scope="session")
def tbone():
    """The T-bone simulated once for the whole suite."""
    import crashlab

    return crashlab.simulate(TBONE)


def crashlab_bin():
    """The build's crashlab executable (ctest sets CRASHLAB_BIN), or None."""
    path = os.environ.get("CRASHLAB_BIN")
    return path if path and os.path.exists(path) else None
