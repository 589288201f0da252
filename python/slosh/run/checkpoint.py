"""Checkpoints: the state a stopped or killed run continues from (`slosh run --resume DIR`).

Written at every snapshot, atomically (a reader sees the old checkpoint or the new one,
never half of one) and durably (the file and its folder are synced to disk before the rename
counts), as `checkpoint.npz`: the particle positions, velocities and pressures in store order,
the store indices of the fluid particles removed from the flow (`escaped`, solver.escaped:
remove; a checkpoint without it has none), the time, the step count, the number of frames written and the wall seconds spent so far. The
one before is kept as `checkpoint.prev.npz`: a resume whose last checkpoint cannot be read falls
back to it. The core recomputes everything else a step needs from these, so the continued run is
bitwise identical to an uninterrupted one on the same threads.

Nothing in a checkpoint is trusted: `read_checkpoint` checks every field against the scene and
the snapshots on disk before a resume touches any file.
"""

from __future__ import annotations

import os
import shutil
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import OutputError
from ..kinds import ESCAPED, FLUID
from .output import SNAPSHOTS_DIR, read_parquet, sync_replace

CHECKPOINT_FILE = "checkpoint.npz"
PREVIOUS_FILE = "checkpoint.prev.npz"
MARGIN_SPACINGS = 10
"""How far outside the tank's particles a checkpoint's fluid particle may lie, spacings: a state
beyond that did not come from a run that kept its fluid in the tank."""


@dataclass(frozen=True)
class Checkpoint:
    position: np.ndarray
    velocity: np.ndarray
    pressure: np.ndarray
    escaped: np.ndarray
    time_s: float
    steps: int
    frames: int
    wall_s: float
    path: Path

    def apply(self, sim: Any) -> None:
        """Put this state into a core simulation of the same scene."""
        sim.restore_state(self.position, self.velocity, self.pressure, self.time_s, self.steps, self.escaped)


def write_checkpoint(out_dir: Path, sim: Any, frames: int, wall_s: float) -> None:
    """Save the simulation's state after `frames` snapshots, keeping the one before."""
    path = out_dir / CHECKPOINT_FILE
    partial = out_dir / (CHECKPOINT_FILE + ".partial")
    with partial.open("wb") as f:
        np.savez(
            f,
            position=np.array(sim.position), velocity=np.array(sim.velocity), pressure=np.array(sim.pressure),
            escaped=np.flatnonzero(np.asarray(sim.kind) == ESCAPED).astype(np.uint64), time_s=sim.time_s, steps=sim.step_count, frames=frames, wall_s=wall_s,
        )  # fmt: skip
    if path.exists():
        _keep_previous(path, out_dir / PREVIOUS_FILE)
    sync_replace(partial, path)


def _keep_previous(path: Path, previous: Path) -> None:
    """Make `previous` a second name of the checkpoint in `path` (a copy where the file system
    has no hard links) without `path` ever being absent: a run killed at any instant leaves a
    `checkpoint.npz`."""
    linked = previous.with_name(previous.name + ".partial")
    linked.unlink(missing_ok=True)
    try:
        os.link(path, linked)
    except OSError:
        shutil.copyfile(path, linked)
    os.replace(linked, previous)


def read_checkpoint(out_dir: Path, position: np.ndarray, kind: np.ndarray, spacing_m: float) -> Checkpoint | None:
    """The run's last good checkpoint, or None if it has none: `checkpoint.npz`, or where that
    cannot be read or fails its checks, `checkpoint.prev.npz`. `position` and `kind` are the
    scene's particles as built, `spacing_m` its spacing. Raises OutputError naming the file, the
    field and the reason when neither is good."""
    paths = [p for p in (out_dir / CHECKPOINT_FILE, out_dir / PREVIOUS_FILE) if p.exists()]
    if not paths:
        return None
    reasons = []
    for path in paths:
        try:
            return _checked(_load(path), out_dir, position, kind, spacing_m)
        except OutputError as e:
            reasons.append(str(e))
    raise OutputError("; ".join(reasons) + ": no checkpoint to resume from")


def _load(path: Path) -> Checkpoint:
    """The checkpoint in `path`, its fields typed; OutputError for a file that is not one."""
    try:
        with np.load(path, allow_pickle=False) as data:
            fields = {name: data[name] for name in ("position", "velocity", "pressure")}
            escaped = data["escaped"] if "escaped" in data.files else np.zeros(0, dtype=np.uint64)
            scalars = {name: data[name] for name in ("time_s", "steps", "frames", "wall_s")}
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as e:
        raise OutputError(f"{path}: cannot be read ({type(e).__name__}: {e})") from None
    for name, value in scalars.items():
        if value.shape != () or value.dtype.kind not in "iuf":
            raise OutputError(f"{path}: {name}: must be one number, got shape {value.shape} of {value.dtype}")
    for name, value in fields.items():
        if value.dtype.kind != "f":
            raise OutputError(f"{path}: {name}: must be floating point, got {value.dtype}")
    if escaped.ndim != 1 or escaped.dtype.kind not in "iu":
        raise OutputError(
            f"{path}: escaped: must be a list of particle indices, got shape {escaped.shape} of {escaped.dtype}"
        )
    return Checkpoint(
        position=fields["position"], velocity=fields["velocity"], pressure=fields["pressure"],
        escaped=escaped.astype(np.uint64),
        time_s=float(scalars["time_s"]), steps=int(scalars["steps"]), frames=int(scalars["frames"]),
        wall_s=float(scalars["wall_s"]), path=path,
    )  # fmt: skip


def _checked(c: Checkpoint, out_dir: Path, position: np.ndarray, kind: np.ndarray, spacing_m: float) -> Checkpoint:
    """`c` if every field fits the scene and the snapshots on disk, else OutputError naming the field."""
    n = len(kind)

    def bad(field: str, reason: str) -> OutputError:
        return OutputError(f"{c.path}: {field}: {reason}")

    for name, array, shape in (
        ("position", c.position, (n, 2)),
        ("velocity", c.velocity, (n, 2)),
        ("pressure", c.pressure, (n,)),
    ):
        if array.shape != shape:
            raise bad(name, f"shape {array.shape}, but the scene has {n} particles: {shape}")
        if not np.all(np.isfinite(array)):
            raise bad(name, "holds a value that is not finite")
    for name, value, low in (
        ("time_s", c.time_s, 0.0),
        ("steps", c.steps, 0),
        ("frames", c.frames, 1),
        ("wall_s", c.wall_s, 0.0),
    ):
        if not (np.isfinite(value) and value >= low):
            raise bad(name, f"{value} is not a count or time >= {low}")
    walls = kind != FLUID
    if not np.array_equal(c.position[walls], position[walls]):
        raise bad("position", "the walls are not where the scene builds them: a checkpoint of another scene")
    if (
        np.any(c.escaped >= n)
        or np.any(walls[np.minimum(c.escaped, n - 1)])
        or len(np.unique(c.escaped)) != len(c.escaped)
    ):
        raise bad("escaped", "holds an index that is not one of the scene's fluid particles, or one twice")
    low, high = position.min(axis=0) - MARGIN_SPACINGS * spacing_m, position.max(axis=0) + MARGIN_SPACINGS * spacing_m
    if np.any(c.position < low) or np.any(c.position > high):
        raise bad("position", f"a particle lies more than {MARGIN_SPACINGS} spacings outside the tank")
    last = out_dir / SNAPSHOTS_DIR / f"{c.frames - 1:06d}.parquet"
    if not last.is_file():
        raise bad("frames", f"{c.frames} frames, but the snapshot {last.name} it was written with is missing")
    try:
        snapshot_time = read_parquet(last).column("t_s")[0].as_py()
    except (OSError, ValueError, KeyError, IndexError) as e:
        raise bad("frames", f"its last snapshot {last.name} cannot be read ({e})") from None
    if snapshot_time != c.time_s:
        raise bad("time_s", f"{c.time_s} s, but its last snapshot {last.name} is at {snapshot_time} s")
    return c
