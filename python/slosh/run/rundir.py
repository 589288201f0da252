"""Reading a run's output directory back, whether the run completed, diverged, was interrupted or killed.

run.json is written before anything else, so it is what marks a directory as a run. A killed
run has no probes.parquet: its probe samples are in the closed parts of probes.parts/.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from ..errors import OutputError
from ..scene.motion import TankPose
from .output import PARTS_DIR, POSE_KEY, PROBES_FILE, RUN_FILE, SNAPSHOTS_DIR, read_parquet


@dataclass(frozen=True)
class RunDir:
    """A run's outputs: `record` is run.json, `probes` the probe log (None before its first part
    was written), `snapshots` the snapshot files in frame order."""

    path: Path
    record: dict[str, Any]
    probes: pa.Table | None
    snapshots: list[Path]

    @property
    def title(self) -> str:
        """The case name, and the run's status unless it completed."""
        name = self.record.get("case", {}).get("name", self.path.name)
        status = self.record.get("status")
        if status == "running":  # run.json is final only once the run ends
            status = "running, or killed"
        return name if status == "completed" else f"{name} ({status})"


RECORD_TYPES = {"case": dict, "case_file": str, "status": str}
"""The fields of run.json that the commands read, and their JSON types (object, string)."""


def read_record(path: Path) -> dict[str, Any]:
    """run.json of the run in `path`, checked to be a JSON object whose `case`, `case_file` and
    `status` (where present) have their types; raises OutputError naming the file and the field."""
    run_file = path / RUN_FILE
    if not run_file.is_file():
        raise OutputError(f"{path} is not a slosh run directory: it has no {RUN_FILE}")
    try:
        record = json.loads(run_file.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise OutputError(f"{run_file}: cannot be read ({e})") from None
    if not isinstance(record, dict):
        raise OutputError(f"{run_file}: not a slosh run record: a JSON object is expected, not {type(record).__name__}")
    for key, kind in RECORD_TYPES.items():
        if key in record and not isinstance(record[key], kind):
            expected = "an object" if kind is dict else "a string"
            raise OutputError(f"{run_file}: {key}: must be {expected}, got {type(record[key]).__name__}")
    return record


def open_run(path: Path) -> RunDir:
    """Read the run in `path`; raises OutputError if it is not one."""
    record = read_record(path)
    return RunDir(path, record, read_probes(path), snapshot_files(path))


def snapshot_files(path: Path) -> list[Path]:
    """The snapshot files of the run in `path`, in frame order (a frame being written is not one yet)."""
    return sorted((path / SNAPSHOTS_DIR).glob("[0-9]*.parquet"))


def snapshot_pose(path: Path) -> TankPose | None:
    """The tank's pose at the time of the snapshot file `path`; None for a snapshot written before
    snapshots recorded it."""
    metadata = pq.read_schema(path).metadata or {}
    if POSE_KEY.encode() not in metadata:
        return None
    pose = json.loads(metadata[POSE_KEY.encode()])
    return TankPose(pose["tank_x_m"], pose["tank_y_m"], pose["tank_theta_rad"], tuple(pose["roll_center_m"]))


def read_probes(path: Path) -> pa.Table | None:
    """The probe log of the run in `path`: probes.parquet, or while the run goes (or after it was
    killed) its closed parts joined; None before the first part is written."""
    if (path / PROBES_FILE).is_file():
        return read_parquet(path / PROBES_FILE)
    # Each part is a closed file with the full schema and its metadata; a `.partial` one is skipped.
    parts = sorted((path / PARTS_DIR).glob("part-*.parquet"))
    return pa.concat_tables([read_parquet(p) for p in parts]) if parts else None
