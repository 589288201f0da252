"""Every script in examples/ runs on a real run directory and gives what it says: a CSV with units, a
PNG of the elevations, RAO points equal to `analyze_run`'s; the tutorial notebook, kept without
outputs, runs top to bottom as a script and leaves the case, the run and the figures it promises."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import slosh
from helpers import REPO, SWAYING_STEADY_TOLERANCE
from PIL import Image
from slosh.analysis.analyze import analyze_run
from slosh.theory import modes

EXAMPLES = REPO / "examples"
TUTORIAL = EXAMPLES / "tutorial.ipynb"


def run_example(name: str, *args: str) -> subprocess.CompletedProcess[str]:
    result = subprocess.run([sys.executable, str(EXAMPLES / name), *args], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    return result


def assert_drawn_png(path: Path) -> None:
    """`path` is a PNG at least 600 pixels wide with something drawn on it."""
    with Image.open(path) as image:
        assert image.format == "PNG" and image.width >= 600
        rgb = np.asarray(image.convert("RGB"))
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 20  # not blank


def tutorial_cells() -> list[dict]:
    notebook = json.loads(TUTORIAL.read_text(encoding="utf-8"))
    assert notebook["nbformat"] == 4
    return notebook["cells"]


def test_every_example_is_tested():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == ["plot_elevations.py", "rao_point.py", "read_probes.py"]
    assert sorted(p.name for p in EXAMPLES.glob("*.ipynb")) == ["tutorial.ipynb"]


def test_read_probes_writes_a_csv_with_units(swaying_run):
    run_example("read_probes.py", str(swaying_run))
    csv = pd.read_csv(swaying_run / "probes.csv")
    probes = pd.read_parquet(swaying_run / "probes.parquet")
    assert list(csv.columns[:3]) == ["t_s [s]", "P [Pa]", "FS [m]"]
    assert len(csv) == len(probes)
    assert csv["FS [m]"].to_numpy() == pytest.approx(probes["FS"].to_numpy())


def test_plot_elevations_writes_a_png(swaying_run, tmp_path):
    out = tmp_path / "fs.png"
    run_example("plot_elevations.py", str(swaying_run), str(out))
    assert_drawn_png(out)


def test_rao_point_is_analyze_runs(swaying_run):
    printed = run_example("rao_point.py", str(swaying_run), str(SWAYING_STEADY_TOLERANCE)).stdout
    report = analyze_run(swaying_run, steady_tolerance=SWAYING_STEADY_TOLERANCE)
    for name in ("P", "FS"):
        rao = float(re.search(rf"^{name}: RAO (\S+)", printed, re.MULTILINE).group(1))
        expected = report["probes"][name]["first_harmonic"]["amplitude"] / report["excitation"]["amplitude"]
        assert rao == pytest.approx(expected, rel=1e-8)


def test_tutorial_stores_no_outputs():
    cells = tutorial_cells()
    code = [c for c in cells if c["cell_type"] == "code"]
    assert code and all(c["outputs"] == [] and c["execution_count"] is None for c in code)
    assert all("outputs" not in c and "attachments" not in c for c in cells if c["cell_type"] == "markdown")


def test_tutorial_runs_as_a_script(tmp_path):
    """The code cells in order, in a fresh interpreter in an empty folder, with matplotlib drawing to
    files only (about 10 s: the case is coarse and 3 s long)."""
    script = tmp_path / "tutorial.py"
    script.write_text("\n\n".join("".join(c["source"]) for c in tutorial_cells() if c["cell_type"] == "code"))
    result = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, env=os.environ | {"MPLBACKEND": "Agg"},
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    work = tmp_path / "tutorial_outputs"
    run = slosh.RunResult.open(work / "run")
    assert run.status == "completed"
    case = slosh.load_case(work / "case.yaml")
    assert case.resolved() == run.run_info["case"]  # the YAML it saves is the case it ran
    probes = pd.read_parquet(work / "run" / "probes.parquet")
    assert {"FS_left", "DW_left", "P_bottom"} <= set(probes.columns)
    assert probes["t_s"].iloc[-1] == pytest.approx(case.time.end_s)
    assert run.snapshots()
    first = modes.natural_modes(modes.stack(case), 1)
    assert all(f"{m.omega_rad_s:.3f}" in result.stdout for m in first)  # the natural frequencies it prints
    for figure in ("elevations.png", "snapshot.png"):
        assert_drawn_png(work / figure)
