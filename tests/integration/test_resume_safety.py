"""A checkpoint is not trusted (issue 19, items 3, 4 and 8): every field is checked against the scene
and the snapshots before a resume touches a file; a resume that fails leaves every file as it was and
exits 2 naming the file, the field and the reason; a checkpoint that cannot be read falls back to the
one before, which the run keeps."""

from __future__ import annotations

import json

import numpy as np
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
