"""Shared helpers: running the `slosh` command in a subprocess, writing small case files."""

from __future__ import annotations

import subprocess
import sys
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
