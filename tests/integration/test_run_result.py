"""`slosh.run`'s result, and `slosh.RunResult.open` on a run directory: the probe log, the snapshots
and run.json, read back for a finished run, a killed one and none at all."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pyarrow as pa
import pytest
import slosh
from helpers import MINIMAL_CASE
from slosh.case import parse_case
from slosh.run.output import write_run_json

CASE = MINIMAL_CASE.replace("time: {end_s: 0.05}", "time: {end_s: 0.04, snapshot_interval_s: 0.02}")


@pytest.fixture(scope="module")
def result(tmp_path_factory) -> slosh.RunResult:
    """A run of CASE: probe rows every 0.01 s to 0.04 s, snapshots at 0, 0.02 and 0.04 s."""
    tmp_path = tmp_path_factory.mktemp("result")
    return slosh.run(parse_case(CASE, "case.yaml", tmp_path), tmp_path / "out", progress=False)


def test_the_probe_log_is_a_table_with_its_units(result):
    probes = result.probes()
    assert isinstance(probes, pa.Table)
    assert probes.column_names == ["t_s", "P", "FS", "tank_x_m", "tank_y_m", "tank_theta_rad"]
    assert probes.column("t_s").to_pylist() == pytest.approx([0.0, 0.01, 0.02, 0.03, 0.04], abs=1e-12)
    assert json.loads(probes.schema.metadata[b"units"])["P"] == "Pa"


def test_the_probe_log_as_a_pandas_frame(result):
    frame = result.probes_frame()
    assert list(frame.columns) == result.probes().column_names and len(frame) == 5
    assert math.isnan(frame["P"].iloc[0]) and frame["P"].iloc[1] > 0  # t = 0 precedes the first solve


def test_without_pandas_the_frame_says_what_is_missing(result, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now raises ImportError
    with pytest.raises(ImportError, match=r"needs pandas, which slosh does not install.*RunResult\.probes\(\)"):
        result.probes_frame()


def test_snapshots_by_index_from_either_end(result):
    assert [p.name for p in result.snapshots()] == ["000000.parquet", "000001.parquet", "000002.parquet"]
    assert result.snapshot(0).column("t_s")[0].as_py() == 0.0
    assert result.snapshot(-1).column("t_s")[0].as_py() == pytest.approx(0.04)
    assert result.snapshot(1).equals(result.snapshot(-2))
    assert result.snapshot(0).num_rows == result.run_info["particles"]["total"]
    for outside in (3, -4):
        with pytest.raises(IndexError, match=rf"snapshot {outside}: .* has 3 snapshots: 0 to 2, or -3 to -1"):
            result.snapshot(outside)
    with pytest.raises(TypeError):
        result.snapshot(1.0)


def test_run_info_is_run_json(result):
    assert result.run_info is result.record
    assert result.run_info == json.loads((result.out_dir / "run.json").read_text())
    assert result.run_info["status"] == result.status == "completed" and result.run_info["snapshots"] == 3


def test_open_reads_a_finished_run_back(result):
    opened = slosh.RunResult.open(str(result.out_dir))
    assert (opened.status, opened.out_dir, opened.run_info) == (result.status, result.out_dir, result.run_info)
    again, probes = opened.probes(), result.probes()
    assert again.schema.equals(probes.schema, check_metadata=True) and opened.snapshots() == result.snapshots()
    assert all(np.array_equal(again[c].to_numpy(), probes[c].to_numpy(), equal_nan=True) for c in probes.column_names)


def test_open_reads_a_killed_run_from_its_probe_parts(killed_run):
    opened = slosh.RunResult.open(killed_run)
    assert opened.status == "running" and not (killed_run / "probes.parquet").exists()
    probes = opened.probes()
    assert probes.num_rows > 1 and probes.column_names[:3] == ["t_s", "P", "FS"]
    assert len(opened.snapshots()) >= 3
    assert opened.run_info["snapshots"] in (len(opened.snapshots()), len(opened.snapshots()) - 1)


def test_open_refuses_a_folder_that_holds_no_run(tmp_path):
    with pytest.raises(slosh.OutputError, match=r"is not a slosh run directory: it has no run\.json"):
        slosh.RunResult.open(tmp_path)
    (tmp_path / "run.json").write_text("[1, 2]")
    with pytest.raises(slosh.OutputError, match="not a slosh run record"):
        slosh.RunResult.open(tmp_path)


def test_a_run_without_samples_yet_has_no_probe_log_and_no_snapshot(tmp_path):
    write_run_json(tmp_path, {"version": slosh.__version__, "status": "running", "case": {}})
    opened = slosh.RunResult.open(tmp_path)
    with pytest.raises(slosh.OutputError, match="no probe samples written yet"):
        opened.probes()
    assert opened.snapshots() == []
    with pytest.raises(IndexError, match=r"snapshot 0: .* has 0 snapshots$"):
        opened.snapshot(0)
