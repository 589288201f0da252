"""`slosh validate`: a light form of the quick set, its results files, chart and report."""

from __future__ import annotations

import json
import math

import pyarrow.parquet as pq
import pytest
from conftest import run_slosh
from slosh.validation.checks import CHECKS
from slosh.validation.execute import STATUSES
from slosh.validation.results import COLUMNS
from slosh.validation.suite import plan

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
    assert {r["check"] for r in rows} == set(SELECTION.split(","))
    assert {r["sweep"] for r in rows} == {"spacing", "ppe_tolerance", "gamma", "time_step"}
    assert len(rows) == len(plan(True, SELECTION.split(",")))


def test_each_run_has_a_finite_error_and_a_wall_time(quick):
    for r in pq.read_table(quick / "results.parquet").to_pylist():
        assert r["status"] in STATUSES
        assert r["status"] == "ok", f"{r['check']} {r['resolution']} {r['overrides']}: {r['diagnostic']}"
        assert math.isfinite(r["error"]) and r["abs_error"] == abs(r["error"]) and r["wall_s"] > 0


def test_hydrostatic_error_within_its_tolerance(quick):
    hydrostatic = [r for r in pq.read_table(quick / "results.parquet").to_pylist() if r["check"] == "hydrostatic"]
    assert len(hydrostatic) >= 2
    for r in hydrostatic:
        assert r["abs_error"] < CHECKS["hydrostatic"].tolerance, f"{r['resolution']}: {r['error']:+.2%}"


def test_a_diverged_run_is_a_recorded_result(tmp_path):
    from slosh.validation.dam_break import CHECK
    from slosh.validation.execute import execute
    from slosh.validation.spec import Run

    run = Run("dam_break", 0.0146, "a/10", 0.25, "time_step", ("solver.time_step.rule=fixed", "solver.time_step.dt_s=0.05"))
    row = execute(CHECK, run, tmp_path)
    assert row["status"] == "diverged" and "reason" in row["diagnostic"], row
    assert "error" not in row and row["wall_s"] >= 0 and row["dt_s"] == 0.05 and not any(tmp_path.iterdir())


def test_unknown_check_exits_2(tmp_path):
    result = run_slosh("validate", "--only", "hydrostatic,sloshing", cwd=tmp_path)
    assert result.returncode == 2 and "unknown check sloshing" in result.stderr
