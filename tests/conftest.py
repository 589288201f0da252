"""Shared helpers: running the `slosh` command in a subprocess, writing small case files."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
CASES = REPO / "cases"


def run_slosh(*args: str, cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess[str]:
    """`python -m slosh ARGS` in `cwd`, capturing text output."""
    return subprocess.run(
        [sys.executable, "-m", "slosh", *args], cwd=cwd, capture_output=True, text=True, timeout=timeout
    )


MINIMAL_CASE = """\
name: small tank
tank: {length_m: 0.2, height_m: 0.2}
layers:
  - {fluid: water, depth_m: 0.1}
resolution: {spacing_m: 0.01}
time: {end_s: 0.05}
probes:
  - {name: P, kind: pressure, x_m: 0.1, y_m: 0.02}
  - {name: FS, kind: elevation, x_m: 0.1}
"""


@pytest.fixture
def write_case(tmp_path: Path):
    """Write YAML text to tmp_path/<name> and return its path."""

    def write(text: str, name: str = "case.yaml") -> Path:
        path = tmp_path / name
        path.write_text(text)
        return path

    return write


def slow_case(tmp_path: Path) -> Path:
    """MINIMAL_CASE run for a long time: to be stopped before it ends."""
    path = tmp_path / "slow.yaml"
    path.write_text(MINIMAL_CASE.replace("end_s: 0.05", "end_s: 100.0, snapshot_interval_s: 0.01"))
    return path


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


SWAYING_CASE = """\
name: swaying tank
tank: {length_m: 0.2, height_m: 0.2}
fluids:
  glycerol solution: {density_kg_m3: 1150, viscosity_pa_s: 0.3, surface_tension_n_m: 0.065}
layers:
  - {fluid: glycerol solution, depth_m: 0.1}
resolution: {spacing_m: 0.01}
time: {end_s: 15.0}
probes:
  - {name: P, kind: pressure, x_m: 0.02, y_m: 0.03}
  - {name: FS, kind: elevation, x_m: 0.02}
motion:
  - {dof: sway, amplitude_m: 0.01, omega_rad_s: 8.0, phase_rad: 0.3}
ramp: {periods: 2}
"""
"""19 periods of sway below the first mode (11.9 rad/s), ten particles deep, in a liquid viscous
enough (about 85% glycerol) that the free transient the ramp starts dies within the run: in water,
whose laminar damping ratio is a few thousandths here, it still swings the one-period first
harmonics between 0.7 and 1.8 times the last one at 15 s (measured), and no steady state is found."""
SWAYING_STEADY_TOLERANCE = 0.2
"""The steady tolerance of `slosh analyze` for SWAYING_CASE: at ten particles deep, one-period
first harmonics scatter by up to 12%."""


@pytest.fixture(scope="session")
def swaying_run(tmp_path_factory) -> Path:
    """The output directory of SWAYING_CASE, run by `slosh run` (about 10 s)."""
    tmp_path = tmp_path_factory.mktemp("swaying")
    (tmp_path / "case.yaml").write_text(SWAYING_CASE)
    result = run_slosh("run", "case.yaml", "--out", "out", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    return tmp_path / "out"
