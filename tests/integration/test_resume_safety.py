"""A checkpoint is not trusted (issue 19, items 3, 4 and 8): every field is checked against the scene
and the snapshots before a resume touches a file; a resume that fails leaves every file as it was and
exits 2 naming the file, the field and the reason; a checkpoint that cannot be read falls back to the
one before, which the run keeps."""

from __future__ import annotations

import json

import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import MINIMAL_CASE, run_slosh

CASE = MINIMAL_CASE.replace("time: {end_s: 0.05}", "time: {end_s: 0.05, snapshot_interval_s: 0.01}")


@pytest.fixture
def finished(write_case, tmp_path):
    """A completed run of CASE with six snapshots (t = 0 to 0.05 s)."""
    case = write_case(CASE)
    result = run_slosh("run", str(case), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    return tmp_path / "out"


def files(out):
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}


def rewrite(path, **changes):
    with np.load(path) as data:
        fields = {name: data[name] for name in data.files}
    for name, value in changes.items():
        if value is None:
            del fields[name]
        else:
            fields[name] = value(fields[name]) if callable(value) else value
    with path.open("wb") as f:
        np.savez(f, **fields)


def test_the_run_keeps_its_last_two_checkpoints(finished):
    with np.load(finished / "checkpoint.npz") as last, np.load(finished / "checkpoint.prev.npz") as before:
        assert int(last["frames"]) == 6 and int(before["frames"]) == 5
        assert float(before["time_s"]) < float(last["time_s"])


def test_a_checkpoint_is_never_absent_while_the_next_is_written(tmp_path, monkeypatch):
    """A run killed at any instant of writing a checkpoint leaves one (CI once killed a run in the
    moment the last was renamed aside)."""
    from slosh.run import checkpoint

    class State:
        position = velocity = np.zeros((3, 2))
        pressure = np.zeros(3)
        kind = np.zeros(3, dtype=np.uint8)
        time_s, step_count = 0.1, 7

    seen = []
    real = checkpoint.sync_replace

    def observed(partial, path):
        seen.append((path.exists(), (tmp_path / checkpoint.PREVIOUS_FILE).exists()))
        real(partial, path)

    monkeypatch.setattr(checkpoint, "sync_replace", observed)
    for frames in (1, 2, 3):
        checkpoint.write_checkpoint(tmp_path, State, frames, 1.0)
    assert seen == [(False, False), (True, True), (True, True)]
    with np.load(tmp_path / checkpoint.PREVIOUS_FILE) as before, np.load(tmp_path / "checkpoint.npz") as last:
        assert int(before["frames"]) == 2 and int(last["frames"]) == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == ["checkpoint.npz", "checkpoint.prev.npz"]


def moved_wall(position):
    moved = position.copy()
    moved[-1] = [1e6, 1e6]  # the last particle is a wall's
    return moved


BAD = [
    ("frames -1", {"frames": np.int64(-1)}, "frames"),
    ("frames past the snapshots", {"frames": np.int64(60)}, "frames"),
    ("an earlier time", {"time_s": lambda t: t - 0.02}, "time_s"),
    ("a wall moved far away", {"position": moved_wall}, "position"),
    (
        "a position not finite",
        {"position": lambda x: np.where(np.arange(x.size).reshape(x.shape) == 0, np.nan, x)},
        "position",
    ),
    ("a missing key", {"velocity": None}, "cannot be read"),
    ("a wrong shape", {"pressure": lambda p: p[:-1]}, "pressure"),
    ("a time that is text", {"time_s": np.array("soon")}, "time_s"),
    ("an escaped index past the particles", {"escaped": np.array([10**9], dtype=np.uint64)}, "escaped"),
    ("an escaped index twice", {"escaped": np.array([0, 0], dtype=np.uint64)}, "escaped"),
    ("escaped not indices", {"escaped": np.array([0.5])}, "escaped"),
]


@pytest.mark.parametrize(("what", "changes", "field"), BAD, ids=[b[0] for b in BAD])
def test_a_resume_from_a_bad_checkpoint_exits_2_and_touches_nothing(finished, tmp_path, what, changes, field):
    for name in ("checkpoint.npz", "checkpoint.prev.npz"):
        rewrite(finished / name, **changes)
    before = files(finished)
    result = run_slosh("run", "--resume", str(finished), "--end-time", "0.08", cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr and "panicked" not in result.stderr
    assert "checkpoint.npz" in result.stderr and field in result.stderr, result.stderr
    assert files(finished) == before
    assert json.loads((finished / "run.json").read_text())["status"] == "completed"


def test_a_checkpoint_of_an_earlier_version_without_escaped_resumes(finished, tmp_path):
    for name in ("checkpoint.npz", "checkpoint.prev.npz"):
        rewrite(finished / name, escaped=None)
    result = run_slosh("run", "--resume", str(finished), "--end-time", "0.06", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert json.loads((finished / "run.json").read_text())["escaped"]["total"] == 0


@pytest.mark.parametrize("damage", ["empty", "truncated", "not a zip"])
def test_an_unreadable_checkpoint_falls_back_to_the_one_before(finished, tmp_path, damage):
    path = finished / "checkpoint.npz"
    data = path.read_bytes()
    path.write_bytes({"empty": b"", "truncated": data[: len(data) // 2], "not a zip": b"x" * 100}[damage])
    result = run_slosh("run", "--resume", str(finished), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    record = json.loads((finished / "run.json").read_text())
    assert record["status"] == "completed" and record["resumed_from_s"] == pytest.approx(0.04)
    assert len(list((finished / "snapshots").glob("*.parquet"))) == 6


def test_unreadable_checkpoints_both_exit_2_naming_each(finished, tmp_path):
    for name in ("checkpoint.npz", "checkpoint.prev.npz"):
        (finished / name).write_bytes(b"")
    before = files(finished)
    result = run_slosh("run", "--resume", str(finished), cwd=tmp_path)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert "checkpoint.npz: cannot be read" in result.stderr and "checkpoint.prev.npz: cannot be read" in result.stderr
    assert files(finished) == before


def test_a_resume_reads_the_motion_table_the_run_started_with_from_any_folder(write_case, tmp_path):
    # Issue 19, item 7: a resume re-read the CSV relative to the current folder.
    (tmp_path / "motion.csv").write_text("t_s,x_m\n0,0\n1,0.01\n2,0\n")
    case = write_case(CASE.replace("end_s: 0.05", "end_s: 0.03") + "motion:\n  - {dof: table, file: motion.csv}\n")
    first = run_slosh("run", str(case), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    record = json.loads((tmp_path / "out" / "run.json").read_text())
    kept = record["motion_table"]
    assert kept["rows"] == 3 and kept["copy"] == "motion_table.csv" and len(kept["sha256"]) == 64
    (tmp_path / "motion.csv").write_text("t_s,x_m\n0,0\n1,0.5\n2,0\n")  # changed after the run started
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    resumed = run_slosh("run", "--resume", str(tmp_path / "out"), "--end-time", "0.05", cwd=elsewhere)
    assert resumed.returncode == 0, resumed.stderr
    assert json.loads((tmp_path / "out" / "run.json").read_text())["motion_table"] == kept
    moved = pq.read_table(tmp_path / "out" / "probes.parquet").column("tank_x_m").to_numpy()
    assert 0 < moved[-1] < 0.002  # the kept table's 0.01 m per second, not the changed file's 0.5
    (tmp_path / "out" / "motion_table.csv").write_text("t_s,x_m\n0,0\n1,1\n")
    changed = run_slosh("run", "--resume", str(tmp_path / "out"), "--end-time", "0.06", cwd=elsewhere)
    assert changed.returncode == 2 and "changed since the run started" in changed.stderr


DIVERGING = """\
name: diverging
tank: {length_m: 0.2, height_m: 0.2}
blocks:
  - {fluid: water, x_m: [0.0, 0.1], y_m: [0.0, 0.15]}
resolution: {spacing_m: 0.01}
time: {end_s: 1.0, snapshot_interval_s: 0.5}
solver: {time_step: {rule: fixed, dt_s: 0.5}}
"""


def test_resuming_a_diverged_run_adds_no_snapshot_of_a_time_already_kept(write_case, tmp_path):
    # Issue 19: each resume of a diverged run wrote its last good state again, another snapshot.
    case = write_case(DIVERGING)
    out = tmp_path / "out"
    assert run_slosh("run", str(case), "--out", str(out), cwd=tmp_path).returncode == 3
    kept = sorted(p.name for p in (out / "snapshots").iterdir())
    for _ in range(2):
        assert run_slosh("run", "--resume", str(out), cwd=tmp_path).returncode == 3
    assert sorted(p.name for p in (out / "snapshots").iterdir()) == kept
    times = [pq.read_table(out / "snapshots" / name).column("t_s")[0].as_py() for name in kept]
    assert len(set(times)) == len(times)
