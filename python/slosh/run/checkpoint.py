"""Checkpoints: the state a stopped or killed run continues from (`slosh run --resume DIR`).

Written at every snapshot, atomically (a reader sees the old checkpoint or the new one,
never half of one), as `checkpoint.npz`: the particle positions, velocities and pressures
in store order, the time, the step count, the number of frames written and the wall
seconds spent so far. The core recomputes everything else a step needs from these, so
the continued run is bitwise identical to an uninterrupted one on the same threads.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

CHECKPOINT_FILE = "checkpoint.npz"


@dataclass(frozen=True)
class Checkpoint:
    position: np.ndarray
    velocity: np.ndarray
    pressure: np.ndarray
    time_s: float
    steps: int
    frames: int
    wall_s: float

    def apply(self, sim: Any) -> None:
        """Put this state into a core simulation of the same scene."""
        sim.restore_state(self.position, self.velocity, self.pressure, self.time_s, self.steps)


def write_checkpoint(out_dir: Path, sim: Any, frames: int, wall_s: float) -> None:
    """Save the simulation's state after `frames` snapshots."""
    path = out_dir / CHECKPOINT_FILE
    partial = out_dir / (CHECKPOINT_FILE + ".partial")
    with partial.open("wb") as f:
        np.savez(
            f,
            position=np.array(sim.position), velocity=np.array(sim.velocity), pressure=np.array(sim.pressure),
            time_s=sim.time_s, steps=sim.step_count, frames=frames, wall_s=wall_s,
        )  # fmt: skip
    os.replace(partial, path)


def read_checkpoint(out_dir: Path) -> Checkpoint | None:
    """The run's last checkpoint, or None if it has none."""
    path = out_dir / CHECKPOINT_FILE
    if not path.exists():
        return None
    with np.load(path) as data:
        return Checkpoint(
            position=data["position"], velocity=data["velocity"], pressure=data["pressure"],
            time_s=float(data["time_s"]), steps=int(data["steps"]), frames=int(data["frames"]),
            wall_s=float(data["wall_s"]),
        )  # fmt: skip
