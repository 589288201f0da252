"""Helpers the tests import by name (`from helpers import ...`; pyproject.toml puts tests/ on the
path): running the `slosh` command in a subprocess, small case files and the paths of the repository."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
CASES = REPO / "cases"


def run_slosh(*args: str, cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess[str]:
    """`python -m slosh ARGS` in `cwd`, capturing text output."""
    return subprocess.run(
        [sys.executable, "-m", "slosh", *args], cwd=cwd, capture_output=True, text=True, timeout=timeout
    )


def run_case_text(folder: Path, text: str) -> Path:
    """`slosh run` of the case `text`, written as `folder`/case.yaml, into `folder`/out, which it returns."""
    (folder / "case.yaml").write_text(text)
    done = run_slosh("run", "case.yaml", "--out", "out", cwd=folder)
    assert done.returncode == 0, done.stderr
    return folder / "out"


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


def slow_case(tmp_path: Path) -> Path:
    """MINIMAL_CASE run for a long time: to be stopped before it ends."""
    path = tmp_path / "slow.yaml"
    path.write_text(MINIMAL_CASE.replace("end_s: 0.05", "end_s: 100.0, snapshot_interval_s: 0.01"))
    return path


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
  - {name: L, kind: load}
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
