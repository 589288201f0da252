"""`slosh validate`: a light form of the quick set, its results files, chart and report."""

from __future__ import annotations

import json
import math
import os

import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import run_slosh
from slosh.validation import dam_break
from slosh.validation.checks import CHECKS
from slosh.validation.execute import STATUSES
from slosh.validation.results import COLUMNS
from slosh.validation.suite import plan

pytestmark = pytest.mark.slow

SELECTION = "hydrostatic,dam_break"
"""The cheapest checks (about a minute together), one of them with the knob sweeps."""


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("validate")
    result = run_slosh("validate", "--quick", "--only", SELECTION, "--out", "out", cwd=tmp, timeout=300)
    assert result.returncode == 0, result.stderr
    return tmp / "out"


def test_quick_set_writes_results_chart_and_report(quick):
    rows = pq.read_table(quick / "results.parquet").to_pylist()
    assert pq.read_schema(quick / "results.parquet").names == COLUMNS.names
    data = json.loads((quick / "results.json").read_text())
    assert data["runs"] == rows and data["quick"] is True
    assert (quick / "chart.png").stat().st_size > 10_000
    report = (quick / "validation.md").read_text()
    assert "![error against wall time](chart.png)" in report and "## Where the method fails" in report
    assert "Arrival lag on each of Martin & Moyce's lines" in report and "| a/10 | " in report
    assert {r["check"] for r in rows} == set(SELECTION.split(","))
    assert {r["sweep"] for r in rows} == {"spacing", "ppe_tolerance", "gamma", "time_step"}
    assert len(rows) == len(plan(True, SELECTION.split(",")))


def test_each_run_has_a_finite_error_and_a_wall_time(quick):
    for r in pq.read_table(quick / "results.parquet").to_pylist():
        assert r["status"] in STATUSES
        assert r["status"] == "ok", f"{r['check']} {r['resolution']} {r['overrides']}: {r['diagnostic']}"
        assert math.isfinite(r["error"]) and r["abs_error"] == abs(r["error"]) and r["wall_s"] > 0
        # The cost in core-seconds per simulated second: every core the solver ran on, over the run.
        assert r["threads"] == (os.cpu_count() or 1)
        assert r["core_s_per_simulated_s"] == pytest.approx(r["wall_s"] * r["threads"] / r["end_s"])


def test_hydrostatic_error_within_its_tolerance(quick):
    """The stratified-rest requirement of the multiphase issue: the bottom pressure within 2% of
    sum rho_i g h_i and the pressure at each interface within 3%, at every spacing of the set."""
    hydrostatic = [r for r in pq.read_table(quick / "results.parquet").to_pylist() if r["check"] == "hydrostatic"]
    assert len(hydrostatic) >= 2
    for r in hydrostatic:
        probes = {name: v for name, v in json.loads(r["detail"]).items() if isinstance(v, dict)}
        assert "P_bottom" in probes and len(probes) >= 2
        for name, probe in probes.items():
            limit = CHECKS["hydrostatic"].tolerance if name == "P_bottom" else 0.03
            assert abs(probe["error"]) < limit, f"{r['resolution']} {name}: {probe['error']:+.2%}"


def test_a_diverged_run_is_a_recorded_result(tmp_path):
    from slosh.validation.dam_break import CHECK
    from slosh.validation.execute import execute
    from slosh.validation.spec import Run

    # The per-step scheme's gamma / dt^2 blows up on a 50 ms step (tests/integration/test_run.py).
    step = ("solver.time_step.rule=fixed", "solver.time_step.dt_s=0.05", "physics.stabilisation=per_step")
    run = Run("dam_break", 0.0146, "a/10", 0.25, "time_step", step)
    row = execute(CHECK, run, tmp_path)
    assert row["status"] == "diverged" and "reason" in row["diagnostic"], row
    assert "error" not in row and row["wall_s"] >= 0 and row["dt_s"] == 0.05 and not any(tmp_path.iterdir())


def test_unknown_check_exits_2(tmp_path):
    result = run_slosh("validate", "--only", "hydrostatic,sloshing", cwd=tmp_path)
    assert result.returncode == 2 and "unknown check sloshing" in result.stderr


def synthetic(check: str, sweep: str, resolution: str, error: float | None, status: str = "ok", **more) -> dict:
    """A results row with only what the report reads."""
    return {"check": check, "sweep": sweep, "resolution": resolution, "spacing_m": 0.05 / int(resolution.split("/")[0]),
            "error": error, "abs_error": None if error is None else abs(error), "wall_s": 1.0, "steps": 10,
            "measured": 1.0, "theory": 1.0, "status": status, "diagnostic": None if status == "ok" else "why"} | more  # fmt: skip


def test_report_states_the_limits_found(tmp_path):
    from slosh.validation.report import write_report

    rows = [
        synthetic("internal_decay", "spacing", "4/layer", None, "unmeasured"),
        synthetic("internal_decay", "spacing", "6/layer", 0.08),
        synthetic("internal_decay", "spacing", "8/layer", 0.03),
        synthetic("internal_decay", "spacing", "10/layer", -0.01),
        synthetic("density_ratio", "density_ratio", "8/layer", 0.01, density_ratio=2.0, density_smoothing=False),
        synthetic("density_ratio", "density_ratio", "8/layer", 0.2, density_ratio=5.0, density_smoothing=False),
        synthetic(
            "density_ratio", "density_ratio", "8/layer", None, "diverged", density_ratio=10.0, density_smoothing=False
        ),
        synthetic("density_ratio", "density_ratio", "8/layer", 0.01, density_ratio=10.0, density_smoothing=True),
    ]
    about = {"quick": False, "command": "slosh validate", "slosh_version": "0", "core_version": "0",
             "cpu_count": 2, "total_wall_s": 60.0, "core_defaults": {"gamma": 0.01}}  # fmt: skip
    checks = {name: CHECKS[name] for name in ("internal_decay", "density_ratio")}
    text = write_report(rows, about, checks, tmp_path / "chart.png", tmp_path / "report.md").read_text()
    assert "exceeds 5% at 6 particles per layer depth and below" in text
    assert "4: unmeasured, 6: +8.00%, 8: +3.00%, 10: -1.00%" in text
    assert "Without density smoothing the first ratio that breaks is 5 (pressure off by +20.00%)" in text
    assert "With density smoothing every ratio run holds, up to 10." in text
    assert "internal_decay 4/layer: unmeasured: why" in text and "The core's defaults: gamma 0.01." in text


def test_report_sets_the_internal_damping_beside_laminar_and_the_halved_step_beside_its_limits(tmp_path):
    from slosh.validation.report import write_report

    laminar = {"detail": json.dumps({"laminar_damping_ratio": 0.005})}
    rows = [
        synthetic("internal_damping", "spacing", "8/layer", -0.1, damping_ratio=0.01, **laminar),
        synthetic("internal_damping", "spacing", "16/layer", -0.05, damping_ratio=0.012, **laminar),
        synthetic(
            "internal_step_halving",
            "spacing",
            "8/layer, dt 2.5 ms",
            -0.02,
            damping_ratio=0.02,
            measured=3.5,
            dt_s=0.0025,
        ),
        synthetic(
            "internal_step_halving",
            "spacing",
            "8/layer, dt 1.25 ms",
            -0.01,
            damping_ratio=0.03,
            measured=3.514,
            dt_s=0.00125,
        ),
    ]
    about = {"quick": False, "command": "slosh validate", "slosh_version": "0", "core_version": "0",
             "cpu_count": 2, "total_wall_s": 60.0, "core_defaults": {}}  # fmt: skip
    checks = {name: CHECKS[name] for name in ("internal_damping", "internal_step_halving")}
    text = write_report(rows, about, checks, tmp_path / "chart.png", tmp_path / "report.md").read_text()
    assert ("8/layer 0.0100 (2.0 times laminar, limit 0.02: within); 16/layer 0.0120 (2.4 times laminar, "
            "limit 0.01: outside)") in text  # fmt: skip
    assert (
        "from 2.5 ms to 1.25 ms moves the frequency by +0.40% (within 1%) and the damping ratio by +50% (outside 20%)"
        in text
    )


def test_a_sweep_run_whose_case_failed_to_load_is_reported_by_its_overrides(tmp_path):
    from slosh.validation.chart import draw_chart
    from slosh.validation.report import write_report

    settings = {"ppe_tolerance": 1e-7, "gamma": 0.0, "time_step": "adaptive", "courant": 0.15, "dt_max_s": 0.02,
                "acceleration_number": 0.25, "end_s": 1.0}  # fmt: skip
    overrides = "solver.time_step.acceleration_number=2"
    rows = [
        synthetic("dam_break", "spacing", "20/column", 0.1, **settings),
        synthetic("dam_break", "time_step", "20/column", None, "failed", overrides=overrides),
    ]
    about = {"quick": False, "command": "slosh validate", "slosh_version": "0", "core_version": "0",
             "cpu_count": 2, "total_wall_s": 60.0, "core_defaults": {}}  # fmt: skip
    checks = {"dam_break": CHECKS["dam_break"]}
    chart = draw_chart(rows, checks, tmp_path / "chart.png")
    text = write_report(rows, about, checks, chart, tmp_path / "report.md").read_text()
    assert f"dam_break 20/column, {overrides}: failed: why" in text


def test_arrival_lags_read_a_shifted_start_on_every_line():
    """A front that runs Martin & Moyce's curve 0.2 earlier in T crosses each of their lines 0.2 early."""
    a, g, shift = dam_break.COLUMN_M, 9.81, 0.2
    T = np.linspace(0.0, 3.0, 3001)
    front_m = a * np.interp(T + shift, dam_break.MARTIN_MOYCE_T, dam_break.MARTIN_MOYCE_Z)
    lags = dam_break.arrival_lags(T / math.sqrt(2 * g / a), front_m, a, g)
    reached = [z for t, z in zip(dam_break.MARTIN_MOYCE_T, dam_break.MARTIN_MOYCE_Z, strict=True) if t - shift <= 3.0]
    assert list(lags["Z"]) == reached
    # the first line is crossed before the record starts (the curve is clamped there): the lag reads its T
    assert lags["lag_T"][0] == pytest.approx(dam_break.MARTIN_MOYCE_T[0])
    assert np.allclose(lags["lag_T"][1:], shift, atol=1e-3)
