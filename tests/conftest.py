"""Shared fixtures: small case files written on demand, a killed run and a swaying run (the helpers
they use, and the tests import, are in helpers.py)."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest
from helpers import SWAYING_CASE, run_case_text, slow_case


@pytest.fixture
def write_case(tmp_path: Path):
    """Write YAML text to tmp_path/<name> and return its path."""

    def write(text: str, name: str = "case.yaml") -> Path:
        path = tmp_path / name
        path.write_text(text)
        return path

    return write


@pytest.fixture(scope="session")
def killed_run(tmp_path_factory) -> Path:
    """The output directory of `slosh run --vtk` killed (SIGKILL) once it had written probe parts and
    a few snapshots and listed three frames in its ParaView series (each .vtu follows its snapshot, so
    waiting for snapshots alone can kill it between the two): no probes.parquet, run.json still says running."""
    tmp_path = tmp_path_factory.mktemp("killed")
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "slosh", "run", str(slow_case(tmp_path)), "--out", "out", "--vtk"],
        cwd=tmp_path, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    series = out / "vtk" / "particles.pvd"  # rewritten whole after each frame's .vtu, so never half-read
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (
        any((out / "probes.parts").glob("part-*.parquet"))
        and len(list((out / "snapshots").glob("*.parquet"))) >= 3
        and series.exists()
        and series.read_text().count("<DataSet") >= 3
    ):
        time.sleep(0.1)
    proc.kill()
    proc.wait(timeout=60)
    return out


@pytest.fixture(scope="session")
def swaying_run(tmp_path_factory) -> Path:
    """The output directory of SWAYING_CASE, run by `slosh run` (about 10 s)."""
    return run_case_text(tmp_path_factory.mktemp("swaying"), SWAYING_CASE)
