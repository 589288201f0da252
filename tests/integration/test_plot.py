"""`slosh plot`: probe, motion and snapshot figures of a finished run, of a killed one, and refusals."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from helpers import MINIMAL_CASE, run_slosh
from PIL import Image

ROLLING_CASE = (
    MINIMAL_CASE.replace("time: {end_s: 0.05}", "time: {end_s: 0.06, snapshot_interval_s: 0.02}")
    + """\
motion:
  - {dof: roll, amplitude_deg: 1.0, omega_rad_s: 20.0, center_m: [0.1, 0.0]}
"""
)
WATER_BLUE = (0x1F, 0x77, 0xB4)  # the first colour of matplotlib's tab10: phase 0


@pytest.fixture(scope="module")
def rolling_run(tmp_path_factory) -> Path:
    tmp_path = tmp_path_factory.mktemp("rolling")
    (tmp_path / "case.yaml").write_text(ROLLING_CASE)
    result = run_slosh("run", "case.yaml", "--out", "out", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    return tmp_path / "out"


def pixels(path: Path) -> np.ndarray:
    """The image's RGB pixels, after checking it is a real PNG of a useful size."""
    with Image.open(path) as image:
        assert image.format == "PNG" and image.width >= 300 and image.height >= 200
        rgb = np.asarray(image.convert("RGB"))
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 20, f"{path.name} is nearly blank"
    return rgb


@pytest.mark.slow
def test_plot_writes_histories_and_snapshot_images(rolling_run):
    result = run_slosh("plot", str(rolling_run), cwd=rolling_run.parent)
    assert result.returncode == 0, result.stderr
    plots = rolling_run / "plots"
    assert sorted(p.name for p in plots.glob("*.png")) == ["elevations.png", "motion.png", "pressures.png"]
    for figure in plots.glob("*.png"):
        pixels(figure)
    images = sorted(p.name for p in (plots / "snapshots").iterdir())
    assert images == [f"{k:06d}.png" for k in range(4)]
    water = np.all(pixels(plots / "snapshots" / "000003.png") == WATER_BLUE, axis=-1)
    assert water.mean() > 0.05  # the fluid is drawn in its phase's colour


@pytest.mark.slow
def test_every_and_a_gif_movie(rolling_run):
    result = run_slosh("plot", str(rolling_run), "--every", "2", "--movie", "gif", cwd=rolling_run.parent)
    assert result.returncode == 0, result.stderr
    plots = rolling_run / "plots"
    assert sorted(p.name for p in (plots / "snapshots").iterdir()) == ["000000.png", "000002.png"]
    with Image.open(plots / "snapshots.gif") as movie:
        assert movie.format == "GIF" and movie.n_frames == 2


def test_mp4_needs_ffmpeg(rolling_run):
    result = run_slosh("plot", str(rolling_run), "--movie", "mp4", cwd=rolling_run.parent)
    if shutil.which("ffmpeg"):
        assert result.returncode == 0, result.stderr
        assert (rolling_run / "plots" / "snapshots.mp4").stat().st_size > 1000
    else:
        assert result.returncode == 2 and "ffmpeg" in result.stderr and "Traceback" not in result.stderr


@pytest.mark.slow
def test_plot_of_a_killed_run_reads_the_probe_parts(killed_run):
    assert not (killed_run / "probes.parquet").exists()
    result = run_slosh("plot", str(killed_run), cwd=killed_run.parent)
    assert result.returncode == 0, result.stderr
    plots = killed_run / "plots"
    # The tank is at rest: no motion figure.
    assert sorted(p.name for p in plots.glob("*.png")) == ["elevations.png", "pressures.png"]
    pixels(plots / "pressures.png")
    snapshots = sorted(p.stem for p in (killed_run / "snapshots").glob("*.parquet"))
    assert sorted(p.stem for p in (plots / "snapshots").iterdir()) == snapshots


@pytest.mark.parametrize("command", ["plot", "vtk"])
def test_a_directory_that_is_not_a_run_exits_2(tmp_path, command):
    (tmp_path / "empty").mkdir()
    for target in ("empty", "missing"):
        result = run_slosh(command, target, cwd=tmp_path)
        assert result.returncode == 2
        assert f"{target} is not a slosh run directory: it has no run.json" in result.stderr
        assert "Traceback" not in result.stderr


def test_every_must_be_positive(rolling_run):
    result = run_slosh("plot", str(rolling_run), "--every", "0", cwd=rolling_run.parent)
    assert result.returncode == 2 and "--every" in result.stderr
