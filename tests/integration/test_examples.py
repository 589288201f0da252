"""Every script in examples/ runs on a real run directory and gives what it says: a CSV with units, a
PNG of the elevations, RAO points equal to `analyze_run`'s."""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from helpers import REPO, SWAYING_STEADY_TOLERANCE
from PIL import Image
from slosh.analysis.analyze import analyze_run

EXAMPLES = REPO / "examples"


def run_example(name: str, *args: str) -> subprocess.CompletedProcess[str]:
    result = subprocess.run([sys.executable, str(EXAMPLES / name), *args], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    return result


def test_every_example_is_tested():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == ["plot_elevations.py", "rao_point.py", "read_probes.py"]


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
    with Image.open(out) as image:
        assert image.format == "PNG" and image.width >= 600
        rgb = np.asarray(image.convert("RGB"))
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 20  # not blank


def test_rao_point_is_analyze_runs(swaying_run):
    printed = run_example("rao_point.py", str(swaying_run), str(SWAYING_STEADY_TOLERANCE)).stdout
    report = analyze_run(swaying_run, steady_tolerance=SWAYING_STEADY_TOLERANCE)
    for name in ("P", "FS"):
        rao = float(re.search(rf"^{name}: RAO (\S+)", printed, re.MULTILINE).group(1))
        expected = report["probes"][name]["first_harmonic"]["amplitude"] / report["excitation"]["amplitude"]
        assert rao == pytest.approx(expected, rel=1e-8)
