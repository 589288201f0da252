"""`slosh plot`: probe, motion and snapshot figures of a finished run, of a killed one, and refusals;
snapshots in the earth or the tank frame, coloured by phase or pressure; a sweep's RAO panels."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from helpers import MINIMAL_CASE, SWAYING_CASE, run_case_text, run_slosh
from matplotlib import colormaps
from matplotlib.colors import Normalize, to_rgba
from PIL import Image
from slosh import load_case
from slosh.plot import rao, snapshots
from slosh.plot.snapshots import PRESSURE_PERCENTILES, WALL_GREY, plot_snapshots
from slosh.run.rundir import open_run, snapshot_pose
from slosh.sweep.dataset import probe_columns
from slosh.sweep.grid import parse_vary
from slosh.sweep.store import sweep_record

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
    return run_case_text(tmp_path_factory.mktemp("rolling"), ROLLING_CASE)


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


ROLL_RAD, ROLL_OMEGA, ROLL_CENTRE = math.radians(1.0), 20.0, (0.1, 0.0)
"""ROLLING_CASE's motion: theta(t) = ROLL_RAD sin(ROLL_OMEGA t) about ROLL_CENTRE, no ramp."""


def test_snapshots_record_the_tanks_pose(rolling_run):
    probes = pq.read_table(rolling_run / "probes.parquet").to_pydict()
    rows = dict(zip(probes["t_s"], probes["tank_theta_rad"], strict=True))
    for path in sorted((rolling_run / "snapshots").glob("*.parquet")):
        t_s = pq.read_table(path).column("t_s")[0].as_py()
        pose = snapshot_pose(path)
        assert pose.theta_rad == pytest.approx(ROLL_RAD * math.sin(ROLL_OMEGA * t_s), rel=1e-12, abs=1e-15)
        assert pose.theta_rad == rows[t_s]  # the probe log's row at the snapshot's time
        assert (pose.x_m, pose.y_m, pose.center_m) == (0.0, 0.0, ROLL_CENTRE)
        assert pq.read_schema(path).metadata[b"frame"].startswith(b"tank-fixed")


def drawn(run_dir: Path, out_dir: Path, monkeypatch, **options) -> list[dict]:
    """What each snapshot image shows (title, axis labels, the points' places and colours, the colour
    bar's label and range), captured as plot_snapshots saves it."""
    frames = []

    def capture(figure, path):
        axes, *bar = figure.axes
        points = axes.collections[0]
        frames.append({
            "title": axes.get_title(), "xlabel": axes.get_xlabel(), "ylabel": axes.get_ylabel(),
            "offsets": np.array(points.get_offsets()), "colours": np.array(points.get_facecolors()),
            "bar": [(b.get_ylabel(), b.get_ylim()) for b in bar],
        })  # fmt: skip
        return path

    monkeypatch.setattr(snapshots, "save", capture)
    plot_snapshots(open_run(run_dir), out_dir, every=1, movie=None, **options)
    return frames


def test_snapshots_are_drawn_in_the_earth_frame_at_the_rolls_angle(rolling_run, tmp_path, monkeypatch):
    frames = drawn(rolling_run, tmp_path, monkeypatch)
    files = sorted((rolling_run / "snapshots").glob("*.parquet"))
    assert len(frames) == len(files) == 4
    for image, path in zip(frames, files, strict=True):
        table, pose = pq.read_table(path), snapshot_pose(path)
        x_e, y_e = pose.to_earth(table.column("x_m").to_numpy(), table.column("y_m").to_numpy())
        np.testing.assert_array_equal(image["offsets"], np.column_stack([x_e, y_e]))
        t_s = table.column("t_s")[0].as_py()
        assert image["title"] == f"small tank: t = {t_s:.3f} s, theta = {math.degrees(pose.theta_rad):.3f} deg"
        assert (image["xlabel"], image["ylabel"]) == ("x (m), earth frame", "y (m), earth frame")
    assert frames[-1]["title"].endswith("theta = 0.932 deg")  # 1 deg sin(1.2)
    # The bottom row of walls, level in the tank, rises at the tank's angle in the earth frame.
    table = pq.read_table(files[-1])
    bottom = table.column("y_m").to_numpy() == table.column("y_m").to_numpy().min()
    x_e, y_e = frames[-1]["offsets"][bottom].T
    slope = np.polyfit(x_e, y_e, 1)[0]
    assert slope == pytest.approx(math.tan(snapshot_pose(files[-1]).theta_rad), rel=1e-9)


def test_the_tank_frame_draws_the_snapshots_positions(rolling_run, tmp_path, monkeypatch):
    frames = drawn(rolling_run, tmp_path, monkeypatch, frame="tank")
    last = pq.read_table(sorted((rolling_run / "snapshots").glob("*.parquet"))[-1])
    np.testing.assert_array_equal(
        frames[-1]["offsets"], np.column_stack([last.column("x_m").to_numpy(), last.column("y_m").to_numpy()])
    )
    assert frames[-1]["xlabel"] == "x (m), tank frame" and frames[-1]["title"].endswith("theta = 0.932 deg")
    assert frames[-1]["bar"] == []  # coloured by phase: a legend, no colour bar


def test_pressure_colours_the_fluid_on_a_bar_in_pa(rolling_run, tmp_path, monkeypatch):
    frames = drawn(rolling_run, tmp_path, monkeypatch, colour="pressure")
    files = sorted((rolling_run / "snapshots").glob("*.parquet"))
    fluid_p = []
    for path in files:
        table = pq.read_table(path)
        fluid_p.append(table.column("p_pa").to_numpy()[table.column("kind").to_numpy() == 0])
    low = min(np.percentile(p, PRESSURE_PERCENTILES[0]) for p in fluid_p)
    high = max(np.percentile(p, PRESSURE_PERCENTILES[1]) for p in fluid_p)
    assert high > 500  # about rho g h at the bottom of the 0.1 m of water
    for image, path, p in zip(frames, files, fluid_p, strict=True):
        ((label, (vmin, vmax)),) = image["bar"]
        assert label == "gauge pressure (Pa)" and (vmin, vmax) == pytest.approx((low, high), rel=1e-12)
        fluid = pq.read_table(path).column("kind").to_numpy() == 0
        expected = colormaps["viridis"](Normalize(low, high)(p))
        np.testing.assert_allclose(image["colours"][fluid], expected, atol=1e-12)
        assert np.all(image["colours"][~fluid] == to_rgba(WALL_GREY))


def test_snapshots_without_a_pose_are_drawn_in_the_tank_frame(rolling_run, tmp_path, monkeypatch):
    older = tmp_path / "older"
    shutil.copytree(rolling_run, older, ignore=shutil.ignore_patterns("plots", "csv", "vtk"))
    for path in (older / "snapshots").glob("*.parquet"):  # as slosh wrote them before they held the pose
        pq.write_table(pq.read_table(path).replace_schema_metadata(None), path)
    frames = drawn(older, tmp_path, monkeypatch)
    assert frames[-1]["xlabel"] == "x (m), tank frame" and frames[-1]["title"] == "small tank: t = 0.060 s"


def test_frame_and_color_options(rolling_run, tmp_path):
    result = run_slosh("plot", str(rolling_run), "--frame", "tank", "--color", "pressure", cwd=rolling_run.parent)
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in (rolling_run / "plots" / "snapshots").iterdir()) == [f"{k:06d}.png" for k in range(4)]
    pixels(rolling_run / "plots" / "snapshots" / "000003.png")
    bad = run_slosh("plot", str(rolling_run), "--frame", "ship", cwd=rolling_run.parent)
    assert bad.returncode == 2 and "--frame" in bad.stderr and "'earth'" in bad.stderr
    (tmp_path / "sweep").mkdir()
    (tmp_path / "sweep" / "sweep.json").write_text("{}")
    refused = run_slosh("plot", "sweep", "--color", "pressure", cwd=tmp_path)
    assert refused.returncode == 2 and "is a sweep: --every, --movie, --frame and --color" in refused.stderr


@pytest.mark.filterwarnings("error")
def test_the_rao_draws_only_the_panels_with_data_and_warns_of_nothing(tmp_path, monkeypatch):
    # SWAYING_CASE's pressure probe P has no linear theory; with no steady first harmonic at any point
    # it has nothing to draw, and no panel: FS and the load's force and moment have theirs.
    (tmp_path / "case.yaml").write_text(SWAYING_CASE)
    key = "motion.0.omega_rad_s"
    record = sweep_record(load_case(tmp_path / "case.yaml"), [parse_vary(f"{key}=7.0,8.0,9.0", "case.yaml")])
    rows = [{key: omega, "status": "completed", probe_columns("FS", "m")["amplitude"]: 0.002 * omega,
             probe_columns("P", "Pa")["amplitude"]: None} for omega in (7.0, 8.0, 9.0)]  # fmt: skip
    figures = []
    monkeypatch.setattr(rao, "save", lambda figure, path: figures.append(figure) or path)
    assert rao.plot_rao(pa.Table.from_pylist(rows), record, "RAO", tmp_path) == [tmp_path / "rao.png"]
    ((figure,),) = [figures]
    titles = [axes.get_title() for axes in figure.axes]
    assert titles == ["FS (free_surface, x = 0.02 m)", "L force along x", "L moment about (0.1, 0.1) m"]
    simulated = [line for line in figure.axes[0].get_lines() if line.get_label().startswith("simulated")]
    np.testing.assert_allclose(simulated[0].get_ydata(), [0.2 * omega for omega in (7.0, 8.0, 9.0)])
