"""Per-probe sampling: each probe at its own interval_s, one probes.parquet at the union of the
sample times, null where a probe is not due; the diagnostics stay at time.probe_interval_s."""

from __future__ import annotations

import json
import math

import pyarrow.parquet as pq
import pytest
from helpers import MINIMAL_CASE, run_case_text, run_slosh

END_S = 0.2
# FS at the case-wide 0.01 s; the same gauge again at 0.05 s; a pressure probe at 0.025 s.
CASE = MINIMAL_CASE.replace("time: {end_s: 0.05}", f"time: {{end_s: {END_S}, snapshot_interval_s: 0.1}}") + (
    "  - {name: FS_coarse, kind: elevation, x_m: 0.1, interval_s: 0.05}\n"
    "  - {name: P_025, kind: pressure, x_m: 0.1, y_m: 0.02, interval_s: 0.025}\n"
)


def multiples(dt: float) -> set[float]:
    """k dt for k = 0, 1, ... up to END_S, rounded to compare times."""
    return {round(k * dt, 9) for k in range(round(END_S / dt) + 1)}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """The output directory of a run of CASE."""
    return run_case_text(tmp_path_factory.mktemp("intervals"), CASE)


@pytest.fixture(scope="module")
def logs(run_dir):
    """(probes, diagnostics) tables of the run."""
    return pq.read_table(run_dir / "probes.parquet"), pq.read_table(run_dir / "diagnostics.parquet")


def test_rows_are_the_union_of_the_sample_times(logs):
    probes, health = logs
    assert probes.column_names == ["t_s", "P", "FS", "FS_coarse", "P_025", "tank_x_m", "tank_y_m", "tank_theta_rad"]
    times = [round(t, 9) for t in probes.column("t_s").to_pylist()]
    assert times == sorted(multiples(0.01) | multiples(0.05) | multiples(0.025))
    for name, dt in (("P", 0.01), ("FS", 0.01), ("FS_coarse", 0.05), ("P_025", 0.025)):
        sampled = [t for t, v in zip(times, probes.column(name).to_pylist(), strict=True) if v is not None]
        assert sampled == sorted(multiples(dt)), name
    assert probes.column("tank_x_m").null_count == 0
    assert [round(t, 9) for t in health.column("t_s").to_pylist()] == sorted(multiples(0.01))


def test_a_coarse_probe_reads_what_the_fine_one_reads(logs):
    probes, _ = logs
    rows = probes.to_pylist()
    shared = [row for row in rows if row["FS_coarse"] is not None]
    assert len(shared) == len(multiples(0.05))
    assert all(row["FS_coarse"] == row["FS"] for row in shared)
    both = [row for row in rows if row["P_025"] is not None and row["P"] is not None]
    # At t = 0, before the first pressure solve, both read NaN (not null: they were due).
    assert math.isnan(both[0]["P_025"]) and math.isnan(both[0]["P"]) and both[0]["t_s"] == 0.0
    assert all(row["P_025"] == row["P"] for row in both[1:])


def test_the_metadata_says_when_each_probe_samples(logs):
    probes, _ = logs
    meta = probes.schema.metadata
    assert b"null" in meta[b"sampling"] and b"interval_s" in meta[b"sampling"]
    described = json.loads(meta[b"probes"])
    assert described["FS_coarse"]["interval_s"] == 0.05 and described["FS"]["interval_s"] == 0.01


def test_plot_draws_a_log_with_unsampled_rows(run_dir):
    done = run_slosh("plot", str(run_dir), cwd=run_dir.parent)
    assert done.returncode == 0, done.stderr
    assert (run_dir / "plots" / "elevations.png").exists() and (run_dir / "plots" / "pressures.png").exists()
