"""Nothing a run wrote is lost: a killed run's probe log stays readable, and `--resume`
continues it bitwise identically to a run never stopped (same threads)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import MINIMAL_CASE, run_slosh

# FS_slow samples at its own interval: its column is null between its times, and must resume so.
LONG_CASE = MINIMAL_CASE.replace("time: {end_s: 0.05}", "time: {end_s: 4.0, snapshot_interval_s: 0.2}") + (
    "  - {name: FS_slow, kind: elevation, x_m: 0.1, interval_s: 0.03}\n"
    "motion:\n  - {dof: sway, amplitude_m: 0.005, omega_rad_s: 6.0}\nramp: {periods: 1}\n"
)


def kill_when(out: Path, case: Path, cwd: Path, ready) -> None:
    """Start `slosh run`, kill -9 it once `ready(out)` holds, and check it was still running."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "slosh", "run", str(case), "--out", str(out), "--threads", "2"],
        cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    deadline = time.monotonic() + 300
    while not ready(out) and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    assert proc.poll() is None, "the run ended before it could be killed"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()


# The pressure-gradient surface head reads the previous step's pressure, which the checkpoint holds;
# the per_unit_time step reads the pressure's acceleration at the present positions (20 s: its
# long steps would finish 4 s before it could be killed).
@pytest.mark.slow
@pytest.mark.parametrize(
    "physics",
    ["", "physics: {free_surface_head: pressure_gradient}\n", "physics: {stabilisation: per_unit_time}\n"],
    ids=["defaults", "gradient_head", "per_unit_time"],
)
def test_killed_run_keeps_its_probe_log_and_resumes_bitwise(write_case, tmp_path, physics):
    text = LONG_CASE if "per_unit_time" not in physics else LONG_CASE.replace("end_s: 4.0", "end_s: 20.0")
    case = write_case(text + physics)
    reference = tmp_path / "reference"
    assert run_slosh("run", str(case), "--out", str(reference), "--threads", "2", cwd=tmp_path).returncode == 0

    killed = tmp_path / "killed"
    # Killed at its sixth snapshot, well inside the 2 s of wall time between flushes by time.
    kill_when(killed, case, tmp_path, lambda out: len(list((out / "snapshots").glob("*.parquet"))) >= 6)

    # Every closed part reads back, in time order, up to the last flush, and that reaches the
    # last checkpoint: the logs flush before each one.
    logged = [pq.read_table(p).to_pydict() for p in sorted((killed / "probes.parts").glob("part-*.parquet"))]
    times = np.concatenate([part["t_s"] for part in logged])
    assert times.size > 0 and np.all(np.diff(times) > 0)
    assert not (killed / "probes.parquet").exists()
    with np.load(killed / "checkpoint.npz") as checkpoint:
        assert times[-1] >= float(checkpoint["time_s"])

    result = run_slosh("run", "--resume", str(killed), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    for name in ("probes.parquet", *(f"snapshots/{p.name}" for p in sorted((reference / "snapshots").glob("*")))):
        expected, got = pq.read_table(reference / name), pq.read_table(killed / name)
        assert got.column_names == expected.column_names, name
        for column in expected.column_names:
            want, have = expected.column(column), got.column(column)
            assert have.is_null().to_pylist() == want.is_null().to_pylist(), (name, column)
            # NaN equals NaN: the nulls are compared above, and a pressure reads NaN at t = 0.
            assert np.array_equal(have.to_numpy(), want.to_numpy(), equal_nan=True), (name, column)


def test_resume_refuses_a_directory_without_a_checkpoint(write_case, tmp_path):
    result = run_slosh("run", "--resume", str(tmp_path / "nowhere"), cwd=tmp_path)
    assert result.returncode == 2 and "--resume" in result.stderr and "Traceback" not in result.stderr
    case = write_case(MINIMAL_CASE)
    result = run_slosh("run", str(case), "--resume", str(tmp_path), cwd=tmp_path)
    assert result.returncode == 2 and "drop CASE" in result.stderr
