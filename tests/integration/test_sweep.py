"""`slosh sweep`: a local-cluster sweep equals serial runs, a sweep on a separately started
scheduler survives a killed worker and resumes, the results carry the linear theory of
`slosh modes`, `slosh plot` draws the RAO, and a bad --vary is refused."""

from __future__ import annotations

import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from helpers import run_slosh
from PIL import Image
from slosh.analysis.analyze import analyze_run
from slosh.sweep.cluster import available_cores
from slosh.sweep.dataset import load_theory_columns, probe_columns

OMEGA = "motion.0.omega_rad_s"
# Three coarse 6 cm layers (764 particles), about 4 s of wall time per point on one core. The
# liquids are as viscous as syrup so that the transient dies within the ramp and the probes are
# steady from t = 0.9 to 1.4 s: the first harmonics have three periods. Steady to 10%, not the
# analysis's default 5%: four particles across a layer read the free surface in steps that
# scatter the one-period amplitudes at the wall by about 6%.
STEADY = ("--steady-tolerance", "0.1")
TINY_SWAY = """\
name: tiny three-layer sway
tank: {length_m: 0.4, height_m: 0.3}
fluids:
  light: {density_kg_m3: 800.0, viscosity_pa_s: 10.0, surface_tension_n_m: 0.0}
  middle: {density_kg_m3: 1000.0, viscosity_pa_s: 10.0, surface_tension_n_m: 0.0}
  heavy: {density_kg_m3: 1300.0, viscosity_pa_s: 10.0, surface_tension_n_m: 0.0}
layers:
  - {fluid: heavy, depth_m: 0.06}
  - {fluid: middle, depth_m: 0.06}
  - {fluid: light, depth_m: 0.06}
motion:
  - {dof: sway, amplitude_m: 0.005, omega_rad_s: 14.0}
ramp: {periods: 1}
resolution: {spacing_m: 0.015}
time: {end_s: 3.0, probe_interval_s: 0.01, snapshot_interval_s: 0.5}
probes:
  - {name: FS_left, kind: elevation, x_m: 0.01, interface: free_surface}
  - {name: ML_left, kind: elevation, x_m: 0.01, interface: light/middle}
  - {name: P_bottom, kind: pressure, x_m: 0.01, y_m: 0.02}
  - {name: L, kind: load}
"""
OMEGAS = ("13.0", "14.0", "15.0")


def same_table(a: pa.Table, b: pa.Table) -> bool:
    """Equal schemas (metadata included) and columns, NaN equal to NaN (a load reads NaN at t = 0)."""
    columns = all(np.array_equal(a[c].to_numpy(), b[c].to_numpy(), equal_nan=True) for c in a.column_names)
    return a.schema.equals(b.schema, check_metadata=True) and columns


def rows_by_omega(sweep: Path) -> dict[float, dict]:
    return {row[OMEGA]: row for row in pq.read_table(sweep / "results.parquet").to_pylist()}


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory) -> Path:
    """A 3-point sweep of TINY_SWAY on a local cluster of two single-threaded workers."""
    tmp_path = tmp_path_factory.mktemp("local")
    (tmp_path / "case.yaml").write_text(TINY_SWAY)
    result = run_slosh(
        "sweep", "case.yaml", "--vary", f"{OMEGA}={','.join(OMEGAS)}", "--workers", "2", "--out", "sweep", *STEADY,
        cwd=tmp_path, timeout=300,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "3 completed" in result.stderr
    return tmp_path / "sweep"


@pytest.mark.slow
def test_local_cluster_points_equal_serial_runs(local_sweep):
    rows = rows_by_omega(local_sweep)
    assert sorted(rows) == [float(w) for w in OMEGAS]
    for omega in OMEGAS:
        row = rows[float(omega)]
        # Two workers share the cores: half each (one on two cores).
        assert row["status"] == "completed" and row["threads"] == max(1, available_cores() // 2)
        serial = local_sweep.parent / f"serial-{omega}"
        result = run_slosh(
            "run", "case.yaml", "--set", f"{OMEGA}={omega}", "--threads", str(row["threads"]), "--out", serial.name,
            cwd=local_sweep.parent,
        )  # fmt: skip
        assert result.returncode == 0, result.stderr
        point = local_sweep / "points" / row["point_id"]
        assert same_table(pq.read_table(point / "probes.parquet"), pq.read_table(serial / "probes.parquet"))
        expected = analyze_run(serial, steady_tolerance=float(STEADY[1]))
        loads = [f"L_{c}{frame}" for frame in ("", "_earth") for c in ("fx_n_per_m", "fy_n_per_m", "mz_nm_per_m")]
        assert sorted(expected["probes"]) == sorted(["FS_left", "ML_left", "P_bottom", *loads])
        for name, probe in expected["probes"].items():
            harmonic = probe["first_harmonic"]
            amplitude = probe_columns(name, probe["unit"])["amplitude"]
            if harmonic is None:  # a load column the sway does not drive at its frequency (fy)
                assert name.startswith("L_") and row[amplitude] is None
                continue
            assert harmonic["amplitude"] > 0
            assert row[amplitude] == pytest.approx(harmonic["amplitude"], rel=1e-12, abs=0)
            assert row[f"{name}_phase_rad"] == pytest.approx(harmonic["phase_rad"], rel=1e-12, abs=1e-12)
        assert all(expected["probes"][f"L_{c}"]["first_harmonic"] for c in ("fx_n_per_m", "mz_nm_per_m"))
        assert row["excitation_omega_rad_s"] == float(omega)


@pytest.mark.slow
def test_results_carry_the_linear_theory_of_slosh_modes(local_sweep):
    rows = rows_by_omega(local_sweep)
    for omega in OMEGAS[::2]:
        result = run_slosh("modes", "case.yaml", "--set", f"{OMEGA}={omega}", "--json", cwd=local_sweep.parent)
        assert result.returncode == 0, result.stderr
        report = json.loads(result.stdout)
        row = rows[float(omega)]
        for response in report["response"]:
            name = response["probe"]
            assert row["theory_damping"] == response["damping"] == 0.01
            if name == "L":  # the load probe's row: its force and moment
                for load in ("force_x_n_per_m", "moment_nm_per_m"):
                    amplitude, phase = load_theory_columns(name, load)
                    assert row[amplitude] == pytest.approx(response[load]["amplitude"], rel=1e-12)
                    assert row[phase] == pytest.approx(math.radians(response[load]["phase_deg"]), rel=1e-12)
                continue
            assert row[f"{name}_theory_amplitude_m"] == pytest.approx(response["amplitude_m"], rel=1e-12)
            assert row[f"{name}_theory_phase_rad"] == pytest.approx(math.radians(response["phase_deg"]), rel=1e-12)
        assert {r["probe"] for r in report["response"]} == {"FS_left", "ML_left", "L"}
        for mode in report["modes"]:
            assert row[f"omega_n{mode['n']}_b{mode['branch']}_rad_s"] == pytest.approx(mode["omega_rad_s"], rel=1e-12)
    schema = pq.read_schema(local_sweep / "results.parquet")
    assert schema.field("FS_left_amplitude_m").metadata[b"unit"] == b"m"
    assert schema.field("P_bottom_amplitude_pa").metadata[b"unit"] == b"Pa"
    assert schema.field("L_mz_nm_per_m_amplitude_nm_per_m").metadata[b"unit"] == b"N m/m"
    assert schema.field("L_theory_force_x_n_per_m").metadata[b"unit"] == b"N/m"


@pytest.mark.slow
def test_rao_plot_of_the_sweep(local_sweep):
    result = run_slosh("plot", str(local_sweep), cwd=local_sweep.parent)
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in (local_sweep / "plots").iterdir()) == ["rao.png"]
    with Image.open(local_sweep / "plots" / "rao.png") as image:
        assert image.format == "PNG" and image.width >= 600 and image.height >= 400
        colours = np.unique(np.asarray(image.convert("RGB")).reshape(-1, 3), axis=0)
    assert len(colours) > 50
    refused = run_slosh("plot", str(local_sweep), "--movie", "gif", cwd=local_sweep.parent)
    assert refused.returncode == 2 and "sweep" in refused.stderr


@pytest.mark.slow
def test_rerun_skips_finished_points(local_sweep):
    markers = {p: p.stat().st_mtime_ns for p in (local_sweep / "points").glob("*/point.json")}
    result = run_slosh(
        "sweep", "case.yaml", "--vary", f"{OMEGA}={','.join(OMEGAS)}", "--out", "sweep", cwd=local_sweep.parent
    )
    assert result.returncode == 0, result.stderr
    assert "(3 finished before)" in result.stderr
    assert {p: p.stat().st_mtime_ns for p in markers} == markers


@pytest.mark.parametrize(
    ("vary", "words"),
    [
        ("motion.0.omega=1.0,2.0", "motion.0.omega"),  # unknown key
        ("layers.7.depth_m=0.1", "3 items"),  # no such list item
        (f"{OMEGA}=1.0:2.0", "not a range"),  # a range without its count
        (f"{OMEGA}=1.0:2.0:1", "not a range"),
        (f"{OMEGA}=-1.0,2.0", "greater than 0"),  # a value the case refuses
        (OMEGA, "KEY=SPEC"),
    ],
)
def test_bad_vary_is_one_paragraph_and_exit_2(write_case, tmp_path, vary, words):
    case = write_case(TINY_SWAY)
    result = run_slosh("sweep", str(case), "--vary", vary, "--out", "sweep", cwd=tmp_path)
    assert result.returncode == 2
    assert words in result.stderr and "--vary" in result.stderr
    assert "Traceback" not in result.stderr and "\n\n" not in result.stderr.strip()
    assert not (tmp_path / "sweep").exists()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def dask_cluster(tmp_path):
    """A Dask scheduler and two single-threaded workers without nannies (a killed worker stays
    dead) on loopback, as separate processes started in a folder of their own, not the sweep's
    (issue 19: a relative --out lost every point to the workers' working folder); yields
    (address, workers). The scheduler gives up on a task at the first worker lost with it, so a
    killed point fails instead of being rerun."""
    address = f"tcp://127.0.0.1:{free_port()}"
    env = os.environ | {"DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES": "0"}
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    quiet = {"cwd": elsewhere, "env": env, "stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    processes = [
        subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
             "--port", address.rsplit(":", 1)[1], "--no-dashboard"], **quiet,
        )
    ]  # fmt: skip
    try:
        for _ in range(2):
            processes.append(
                subprocess.Popen(
                    [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                     "--no-nanny", "--no-dashboard", "--host", "127.0.0.1"], **quiet,
                )
            )  # fmt: skip
        yield address, processes[1:]
    finally:
        for process in processes:
            process.kill()
        for process in processes:
            process.wait(timeout=30)


def points_by_state(points: Path) -> tuple[list[Path], list[Path]]:
    """The run directories of the finished points (with point.json) and of the started ones without it."""
    runs = [p for p in points.glob("*") if (p / "run.json").is_file()]
    finished = [p for p in runs if (p / "point.json").is_file()]
    return finished, [p for p in runs if p not in finished]


@pytest.mark.slow
def test_killed_worker_loses_no_finished_point_and_the_sweep_resumes(dask_cluster, write_case, tmp_path):
    address, workers = dask_cluster
    case = write_case(TINY_SWAY.replace("end_s: 3.0", "end_s: 2.0"))  # no steady state needed here
    points = tmp_path / "sweep" / "points"
    argv = [sys.executable, "-m", "slosh", "sweep", str(case), "--vary", f"{OMEGA}=12.0,13.0,14.0,15.0",
            "--scheduler", address, "--out", "sweep"]  # fmt: skip
    sweep = subprocess.Popen([*argv, "--workers", "2"], cwd=tmp_path, stderr=subprocess.PIPE, text=True)
    try:
        # Kill a worker once a point has finished and both workers are inside a point.
        deadline = time.monotonic() + 120
        while not (len(points_by_state(points)[0]) >= 1 and len(points_by_state(points)[1]) == 2):
            assert time.monotonic() < deadline and sweep.poll() is None, "never one point finished and two running"
            time.sleep(0.05)
        finished, running = points_by_state(points)
        markers = {p: (p / "point.json").read_bytes() for p in finished}
        os.kill(workers[0].pid, signal.SIGKILL)
        _, stderr = sweep.communicate(timeout=120)
    finally:
        sweep.kill()
    assert sweep.returncode == 3, stderr
    statuses = [row["status"] for row in pq.read_table(tmp_path / "sweep" / "results.parquet").to_pylist()]
    assert "failed" in statuses and statuses.count("completed") >= len(finished)
    assert all((p / "point.json").read_bytes() == data for p, data in markers.items())
    killed = [p for p in running if not (p / "point.json").is_file()]
    assert killed  # the point of the killed worker is not marked finished
    # Killed mid-run its run reads "running"; killed in the short stretch after the run's end and
    # before point.json, "completed". Either way the point is not finished, and the resume redoes it.
    assert json.loads((killed[0] / "run.json").read_text())["status"] in {"running", "completed"}

    resumed = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert resumed.returncode == 0, resumed.stderr
    rows = pq.read_table(tmp_path / "sweep" / "results.parquet").to_pylist()
    assert [row["status"] for row in rows] == ["completed"] * 4
    assert all((p / "point.json").read_bytes() == data for p, data in markers.items())
    assert all(json.loads((p / "run.json").read_text())["status"] == "completed" for p in killed)
    assert not any((tmp_path / "elsewhere").iterdir())  # nothing landed in the workers' own folder


class FarWorkers:
    """A client whose one worker writes into a folder of its own: it does not share the sweep's."""

    def __init__(self, far: Path):
        self.far = far

    def scheduler_info(self, n_workers: int) -> dict:
        return {"workers": {"tcp://far:1": {}}}

    def run(self, function, folder, name, workers):
        return {workers[0]: function(str(self.far), name)}


def test_workers_that_do_not_see_the_sweep_folder_are_named(tmp_path):
    from slosh.errors import ClusterError
    from slosh.sweep.cluster import check_shared_folder

    (tmp_path / "far").mkdir()
    with pytest.raises(ClusterError, match=r"tcp://far:1: wrote the file where this machine does not see it"):
        check_shared_folder(FarWorkers(tmp_path / "far"), tmp_path)
    check_shared_folder(FarWorkers(tmp_path), tmp_path)  # the same folder: seen
    assert not list(tmp_path.glob(".worker-check-*"))
