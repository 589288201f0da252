"""Output writers: probe parts merged into probes.parquet with units and metadata, snapshots, run.json."""

from __future__ import annotations

import json

import numpy as np
import pyarrow.parquet as pq
import pytest
from slosh.run import output
from slosh.run.output import ProbeLog, read_parquet, write_run_json, write_snapshot
from slosh.run.owned import OWNED, claim_output, remove_owned
from slosh.run.probes import ProbeColumn
from slosh.run.rundir import snapshot_pose
from slosh.scene.motion import TankPose

COLUMNS = [ProbeColumn("FS", "m", {"kind": "elevation"}), ProbeColumn("P", "Pa", {"kind": "pressure"})]


def test_parts_are_complete_files_and_merge_into_one(tmp_path):
    log = ProbeLog(tmp_path, COLUMNS, "name: x\n", flush_every_s=0.0)  # a part per sample
    for k in range(3):
        log.add(0.1 * k, [0.001 * k, 100.0 * k])
    parts = sorted((tmp_path / "probes.parts").glob("*.parquet"))
    assert [p.name for p in parts] == ["part-0000.parquet", "part-0001.parquet", "part-0002.parquet"]
    assert pq.read_table(parts[1]).column("P").to_pylist() == [100.0]
    log.add(0.3, [float("nan"), 300.0])
    path = log.merge()
    assert not (tmp_path / "probes.parts").exists()
    table = pq.read_table(path)
    assert table.column_names == ["t_s", "FS", "P"]
    assert table.column("t_s").to_pylist() == [0.0, 0.1, 0.2, 0.3]
    assert np.isnan(table.column("FS").to_pylist()[3])
    meta = table.schema.metadata
    assert json.loads(meta[b"units"]) == {"t_s": "s", "FS": "m", "P": "Pa"}
    assert json.loads(meta[b"probes"])["P"] == {"kind": "pressure"}
    assert meta[b"case"] == b"name: x\n" and b"tank-fixed" in meta[b"frame"]
    assert table.schema.field("P").metadata == {b"unit": b"Pa"}


@pytest.mark.parametrize("stem", ["probes", "diagnostics"])
def test_the_merged_file_appears_whole_in_one_rename(tmp_path, monkeypatch, stem):
    """A reader in the instant a run ends sees the earlier file or the merged one, never half of it:
    the merge writes a partial file and renames it over the merged one (`sync_replace`)."""
    log = ProbeLog(tmp_path, COLUMNS, "", stem=stem)
    log.add(0.0, [0.0, 1.0])
    log.add(0.1, [0.001, 2.0])
    merged = tmp_path / f"{stem}.parquet"
    merged.write_bytes(b"an earlier merge")
    renames = []

    def watched(partial, path):
        # At the rename: the partial file is complete, the merged one still the earlier.
        renames.append((partial.name, path.name, read_parquet(partial).num_rows, path.read_bytes()))
        real_sync_replace(partial, path)

    real_sync_replace = output.sync_replace
    monkeypatch.setattr(output, "sync_replace", watched)
    assert log.merge() == merged
    assert renames == [(f"{stem}.parquet.partial", f"{stem}.parquet", 2, b"an earlier merge")]
    assert read_parquet(merged).column("P").to_pylist() == [1.0, 2.0]
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"{stem}.parquet"]
    # One a killed merge leaves is the run's: replacing the run removes it.
    (tmp_path / f"{stem}.parquet.partial").write_bytes(b"half")
    remove_owned(tmp_path, OWNED)
    assert not any(tmp_path.iterdir())


def test_merge_without_samples_writes_an_empty_table(tmp_path):
    table = pq.read_table(ProbeLog(tmp_path, COLUMNS, "").merge())
    assert table.num_rows == 0 and table.column_names == ["t_s", "FS", "P"]


def test_snapshot_columns_and_types(tmp_path):
    (tmp_path / "snapshots").mkdir()
    n = 5
    fields = {
        "particle_id": np.arange(n, dtype=np.uint64), "position": np.random.rand(n, 2),
        "velocity": np.random.rand(n, 2), "pressure": np.random.rand(n),
        "phase": np.zeros(n, dtype=np.uint32), "kind": np.array([0, 0, 0, 1, 2], dtype=np.uint8),
        "free_surface": np.array([0, 1, 0, 0, 0], dtype=np.uint8),
    }  # fmt: skip
    path = write_snapshot(tmp_path, 12, 0.25, fields, TankPose(0.01, -0.002, 0.05, (0.2, 0.1)))
    assert path == tmp_path / "snapshots" / "000012.parquet"
    assert snapshot_pose(path) == TankPose(0.01, -0.002, 0.05, (0.2, 0.1))
    table = pq.read_table(path)
    assert table.column_names == [
        "t_s", "particle_id", "x_m", "y_m", "u_m_s", "v_m_s", "p_pa", "phase", "kind", "free_surface",
    ]  # fmt: skip
    assert str(table.schema.field("kind").type) == "uint8" and str(table.schema.field("free_surface").type) == "uint8"
    assert table.column("free_surface").to_pylist() == [0, 1, 0, 0, 0]
    assert list((tmp_path / "snapshots").iterdir()) == [path]  # no partial file left behind
    assert table.column("y_m").to_pylist() == fields["position"][:, 1].tolist()


def test_run_json_is_strict_json(tmp_path):
    write_run_json(tmp_path, {"status": "running", "x": float("nan"), "nested": [float("inf"), 1.0]})
    assert json.loads((tmp_path / "run.json").read_text()) == {"status": "running", "x": None, "nested": [None, 1.0]}


def test_replacing_a_run_removes_only_the_files_slosh_wrote(tmp_path):
    write_run_json(tmp_path, {"version": "0.1.0", "status": "completed", "case": {}})
    (tmp_path / "snapshots").mkdir()
    (tmp_path / "snapshots" / "000099.parquet").write_text("old")
    for derived, old in (("vtk", "000001.vtu"), ("vtk/walls", "000001.vtu"), ("vtk", "walls.pvd"),
                         ("plots", "pressures.png"), ("csv", "probes.csv"), ("csv/snapshots", "000001.csv")):  # fmt: skip
        (tmp_path / derived).mkdir(exist_ok=True)
        (tmp_path / derived / old).write_text("old")
    (tmp_path / "plots" / "mine.txt").write_text("mine")
    (tmp_path / "notes.txt").write_text("mine")
    assert claim_output(tmp_path, overwrite=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt", "plots"]
    assert [p.name for p in (tmp_path / "plots").iterdir()] == ["mine.txt"]
