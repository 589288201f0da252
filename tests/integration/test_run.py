"""End-to-end runs of the `slosh` command on the compiled core: output layout, divergence, Ctrl-C."""

from __future__ import annotations

import json
import math
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from helpers import CASES, MINIMAL_CASE, run_slosh

RUN_KEYS = {
    "status", "version", "core_version", "case_file", "case", "phases", "particles", "models", "params", "frame",
    "pressure", "diagnostic", "steps", "simulated_s", "wall_s", "cg_iterations_mean", "cg_iterations_max",
    "phase_seconds", "neighbour_rebuilds", "reference", "snapshots", "wrong_side", "motion", "resumed_from_s", "pre_run",
    "drift", "fixed_step_check", "motion_table", "eta_s", "escaped",
}  # fmt: skip
TANK_UNITS = {"tank_x_m": "m", "tank_y_m": "m", "tank_theta_rad": "rad"}
SNAPSHOT_COLUMNS = ["t_s", "particle_id", "x_m", "y_m", "u_m_s", "v_m_s", "p_pa", "phase", "kind", "free_surface"]


def test_run_writes_the_output_layout(write_case, tmp_path):
    case = write_case(MINIMAL_CASE.replace("time: {end_s: 0.05}", "time: {end_s: 0.06, snapshot_interval_s: 0.02}"))
    result = run_slosh("run", str(case), "--out", "out", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    out = tmp_path / "out"
    assert sorted(p.name for p in out.iterdir()) == [
        "checkpoint.npz", "checkpoint.prev.npz", "diagnostics.parquet", "probes.parquet", "run.json", "snapshots",
    ]  # fmt: skip
    assert sorted(p.name for p in (out / "snapshots").iterdir()) == [f"{k:06d}.parquet" for k in range(4)]

    probes = pq.read_table(out / "probes.parquet")
    assert probes.column_names == ["t_s", "P", "FS", *TANK_UNITS]
    assert probes.column("t_s").to_pylist() == pytest.approx([0.01 * k for k in range(7)], abs=1e-12)
    assert json.loads(probes.schema.metadata[b"units"]) == {"t_s": "s", "P": "Pa", "FS": "m"} | TANK_UNITS
    assert b"small tank" in probes.schema.metadata[b"case"]
    # The row at t = 0 precedes the first pressure solve: its pressure is NaN (as a load's is), not
    # the initial 0 Pa; null stays the mark of a probe not due. The metadata says so.
    first, second = probes.slice(0, 1).to_pylist()[0], probes.slice(1, 1).to_pylist()[0]
    assert math.isnan(first["P"]) and probes.column("P").null_count == 0
    assert first["FS"] == pytest.approx(0.0, abs=0.01) and second["P"] > 0
    assert b"NaN" in probes.schema.metadata[b"before_first_solve"]

    health = pq.read_table(out / "diagnostics.parquet").to_pydict()
    assert list(health) == [
        "t_s", "cg_iterations_mean", "cg_iterations_max", "outside_tank", "number_density_drift", "wrong_side_water",
    ]  # fmt: skip
    assert health["t_s"] == probes.column("t_s").to_pylist()
    assert all(n == 0 for n in health["outside_tank"]) and all(n == 0 for n in health["wrong_side_water"])
    assert all(m >= 1 for m in health["cg_iterations_max"][1:])
    # Water settling from the lattice compresses by well under 1% (the mixed source's gamma term).
    assert max(abs(d) for d in health["number_density_drift"]) < 0.01, health["number_density_drift"]

    record = json.loads((out / "run.json").read_text())
    assert set(record) == RUN_KEYS
    assert record["status"] == "completed" and record["diagnostic"] is None and record["motion"] is None
    assert record["phases"] == ["water"]
    particles = record["particles"]
    assert particles["by_phase"] == {"water": 200} and particles["by_kind"]["fluid"] == 200
    assert sum(particles["by_kind"].values()) == particles["total"]
    assert record["simulated_s"] == pytest.approx(0.06) and record["steps"] > 0
    assert record["cg_iterations_max"] >= record["cg_iterations_mean"] > 0
    assert record["phase_seconds"] and record["snapshots"] == 4
    assert 0 <= record["neighbour_rebuilds"] <= 4 * record["steps"]
    assert record["models"]["viscosity"]["enabled"] and "auto" in record["models"]["viscosity"]["why"]
    assert record["wrong_side"] == {"water": 0}
    # The settings by the case's keys, and the key earlier versions wrote beside the present one.
    assert record["params"]["ppe_tolerance"] == record["params"]["ppe_rel_tolerance"] == 1e-7

    frames = [pq.read_table(out / "snapshots" / f"{k:06d}.parquet") for k in range(4)]
    assert all(f.column_names == SNAPSHOT_COLUMNS for f in frames)
    assert [f.column("t_s")[0].as_py() for f in frames] == pytest.approx([0.0, 0.02, 0.04, 0.06], abs=1e-12)
    assert frames[0].num_rows == particles["total"]


def test_divergence_exits_3_and_keeps_the_outputs(write_case, tmp_path):
    # The per-step scheme's gamma / dt^2 blows up on 50 ms steps; the defaults hold this still tank
    # on any step (their projection at the step's start is a symplectic step of the hydrostatic state).
    case = write_case(MINIMAL_CASE.replace("end_s: 0.05", "end_s: 1.0"))
    result = run_slosh("run", str(case), "--out", "out", "--set", "solver.time_step.rule=fixed",
                       "--set", "solver.time_step.dt_s=0.05", "--set", "physics.stabilisation=per_step",
                       cwd=tmp_path)  # fmt: skip
    assert result.returncode == 3, result.stderr
    assert "diverged at step" in result.stderr and "[reason: " in result.stderr and "Traceback" not in result.stderr
    out = tmp_path / "out"
    record = json.loads((out / "run.json").read_text())
    assert record["status"] == "diverged"
    assert set(record["diagnostic"]) >= {"reason", "step", "time_s", "particle_id"}
    assert record["diagnostic"]["reason"] in {"non_finite", "left_domain", "pressure_solve"}
    assert (out / "probes.parquet").exists() and not (out / "probes.parts").exists()
    assert (out / "snapshots" / "000000.parquet").exists()


def test_ctrl_c_exits_130_and_keeps_the_outputs(write_case, tmp_path):
    case = write_case(MINIMAL_CASE.replace("end_s: 0.05", "end_s: 100.0"))
    # A suite started as a background job of a script inherits SIGINT ignored, and so would the run:
    # the run gets Ctrl-C's default, as from a terminal.
    proc = subprocess.Popen([sys.executable, "-m", "slosh", "run", str(case), "--out", "out"], cwd=tmp_path,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))  # fmt: skip
    parts = tmp_path / "out" / "probes.parts"
    deadline = time.monotonic() + 60
    while not any(parts.glob("part-*.parquet")) and time.monotonic() < deadline:
        time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    record = json.loads((tmp_path / "out" / "run.json").read_text())
    assert record["status"] == "interrupted" and 0 < record["simulated_s"] < 100
    assert pq.read_table(tmp_path / "out" / "probes.parquet").num_rows > 1
    assert not parts.exists()


@pytest.mark.parametrize("case", [*sorted(CASES.glob("*.yaml")), None], ids=lambda c: c.stem if c else "default")
def test_every_case_runs(tmp_path, case: Path | None):
    args = ["run", "--out", "out", "--end-time", "0.02"] + ([str(case)] if case else [])
    result = run_slosh(*args, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert json.loads((tmp_path / "out" / "run.json").read_text())["status"] == "completed"


def test_every_error_slosh_raises_derives_from_slosherror():
    # Issue 17's one error tree: the front-end's errors and the core's, all exported from slosh.
    import slosh
    from slosh.errors import ClusterError, UsageError
    from slosh.validation.spec import MeasurementError

    for error in (
        slosh.CaseError,
        slosh.OutputError,
        slosh.InputError,
        slosh.DivergedError,
        ClusterError,
        UsageError,
        MeasurementError,
    ):
        assert issubclass(error, slosh.SloshError), error
    from slosh import _core

    with pytest.raises(slosh.SloshError, match="spacing_m must be > 0"):
        _core.build_tank(1.0, 1.0, -0.01, 1, [], [])


def test_off_a_terminal_the_run_prints_a_progress_line_every_interval(write_case, tmp_path):
    # stderr is a pipe here, as in a batch job's log: no bar, a plain line after every stop at interval 0.
    result = run_slosh("run", str(write_case(MINIMAL_CASE)), "--out", "out", "--progress-interval", "0", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    lines = [line for line in result.stderr.splitlines() if line.startswith("t = ")]
    # One per probe sample (every 0.01 s to 0.05 s): simulated t, steps, steps/s and the ETA.
    assert [line.split(" (")[0] for line in lines] == [f"t = {0.01 * k:.3f}/0.050 s" for k in range(1, 6)]
    steps = json.loads((tmp_path / "out" / "run.json").read_text())["steps"]
    assert re.fullmatch(rf"t = 0\.050/0\.050 s \(100%\), {steps} steps, \d+ steps/s, ETA 00:00", lines[-1]), lines
    assert "\r" not in result.stderr  # no bar was drawn


def test_a_progress_interval_that_is_no_number_of_seconds_exits_2(write_case, tmp_path):
    for bad in ("-1", "soon", "inf"):
        result = run_slosh("run", str(write_case(MINIMAL_CASE)), "--progress-interval", bad, cwd=tmp_path)
        assert result.returncode == 2 and "--progress-interval" in result.stderr, result.stderr
        assert "expected a number of seconds >= 0" in result.stderr
    assert not (tmp_path / "runs").exists()


def test_run_json_says_how_far_a_running_run_has_got(tmp_path, monkeypatch):
    import copy

    from slosh import run
    from slosh.case import parse_case
    from slosh.run import runner

    written = []

    def write_run_json(out_dir, record):
        written.append(copy.deepcopy(record))
        write_run_json_as_before(out_dir, record)

    write_run_json_as_before = runner.write_run_json
    monkeypatch.setattr(runner, "write_run_json", write_run_json)
    text = MINIMAL_CASE.replace("time: {end_s: 0.05}", "time: {end_s: 0.03, snapshot_interval_s: 0.01}")
    result = run(parse_case(text, "case.yaml", tmp_path), tmp_path / "out", progress=False)
    assert result.status == "completed"
    # Before the first snapshot, at each of the four (t = 0, 0.01, 0.02, 0.03 s), and at the end.
    first, *running, final = written
    assert len(running) == 4
    assert first["status"] == "running" and first["steps"] == 0 and first["simulated_s"] == 0.0
    assert first["eta_s"] is None and first["snapshots"] == 0
    assert all(r["status"] == "running" for r in running)
    assert [r["simulated_s"] for r in running] == pytest.approx([0.0, 0.01, 0.02, 0.03], abs=1e-12)
    assert [r["snapshots"] for r in running] == [1, 2, 3, 4]
    steps = [r["steps"] for r in running]
    assert steps[0] == 0 and steps == sorted(steps) and steps[-1] == final["steps"] > 0
    assert all(r["wall_s"] >= 0 for r in running)
    # No ETA before any simulated time has passed; a positive one on the way; none left at the end.
    assert running[0]["eta_s"] is None and all(r["eta_s"] > 0 for r in running[1:3]) and running[3]["eta_s"] == 0
    assert final["status"] == "completed" and final["eta_s"] is None
    assert set(final) == RUN_KEYS
