"""The redesign's bitwise check (`benchmarks/compare_builds.py`, issue 17) finds a one-bit change in
any output and nothing else: run times and the installation's name are not behaviour."""

from __future__ import annotations

import importlib.util
import json
import shutil
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "compare_builds.py"
spec = importlib.util.spec_from_file_location("compare_builds", SCRIPT)
compare_builds = importlib.util.module_from_spec(spec)
spec.loader.exec_module(compare_builds)


def fake_run(folder: Path, pressure: np.ndarray, wall_s: float) -> None:
    """A run folder of the layout `slosh run` writes, with one probe column."""
    (folder / "snapshots").mkdir(parents=True)
    table = pa.table({"t_s": [0.0, 0.1], "P_bottom": pressure})
    pq.write_table(table, folder / "probes.parquet")
    pq.write_table(table, folder / "snapshots" / "000000.parquet")
    np.savez(folder / "checkpoint.npz", pressure=pressure, wall_s=np.array(wall_s))
    (folder / "run.json").write_text(json.dumps({"status": "completed", "steps": 2, "wall_s": wall_s}))


def test_identical_runs_pass_whatever_their_wall_time(tmp_path):
    fake_run(tmp_path / "before" / "case", np.array([100.0, np.nan]), 1.0)
    fake_run(tmp_path / "after" / "case", np.array([100.0, np.nan]), 2.5)
    assert compare_builds.compare(tmp_path / "before", tmp_path / "after") == 0


def test_one_bit_in_a_probe_is_a_difference(tmp_path):
    p = np.array([100.0, 200.0])
    fake_run(tmp_path / "before" / "case", p, 1.0)
    fake_run(tmp_path / "after" / "case", np.nextafter(p, np.inf), 1.0)
    found = compare_builds.case_differences(tmp_path / "before" / "case", tmp_path / "after" / "case")
    assert "probes.parquet: P_bottom" in found and "checkpoint.npz: pressure" in found


def test_a_missing_snapshot_or_a_changed_step_count_is_a_difference(tmp_path):
    fake_run(tmp_path / "before" / "case", np.array([1.0, 2.0]), 1.0)
    shutil.copytree(tmp_path / "before", tmp_path / "after")
    (tmp_path / "after" / "case" / "snapshots" / "000000.parquet").unlink()
    run_json = tmp_path / "after" / "case" / "run.json"
    run_json.write_text(json.dumps(json.loads(run_json.read_text()) | {"steps": 3}))
    found = compare_builds.case_differences(tmp_path / "before" / "case", tmp_path / "after" / "case")
    assert "run.json: steps" in found and any("000000.parquet" in f for f in found)
