"""Writers of a run's output directory: probes.parquet, snapshots/NNNNNN.parquet and run.json.

Probe samples are buffered and written as closed Parquet parts (each a complete file, so a
crash loses at most the last few seconds), then merged into one probes.parquet.
"""

from __future__ import annotations

import json
import os
import shutil
import time
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from ..scene.motion import TankPose
from .probes import ProbeColumn

PROBES_FILE = "probes.parquet"
PARTS_DIR = "probes.parts"
DIAGNOSTICS_STEM = "diagnostics"
"""diagnostics.parquet (diagnostics.parts while running): the solver's health at every probe sample."""
SNAPSHOTS_DIR = "snapshots"
RUN_FILE = "run.json"
VTK_DIR = "vtk"
PLOTS_DIR = "plots"
CSV_DIR = "csv"
FRAME = "tank-fixed: origin at the bottom-left inner corner, x along the bottom, y up the tank's vertical"
POSE_KEY = "tank_pose"
"""A snapshot's schema metadata key of the tank's pose at its time (JSON: `tank_x_m`, `tank_y_m`,
`tank_theta_rad` as the probe log's columns, and `roll_center_m`)."""
SNAPSHOT_UNITS = {
    "t_s": "s", "particle_id": "", "x_m": "m", "y_m": "m", "u_m_s": "m/s", "v_m_s": "m/s", "p_pa": "Pa",
    "phase": "", "kind": "", "free_surface": "",
}  # fmt: skip
"""A snapshot's columns and their units ("" for an index or a flag: `phase` indexes run.json's
`phases`, `kind` is 0 fluid, 1 wall, 2 dummy wall)."""


def read_parquet(path: Path) -> pa.Table:
    """One Parquet file as a table, its schema's metadata kept. `pq.ParquetFile` rather than
    `pq.read_table`, whose dataset machinery a run would otherwise load for its merge: 14 MB more
    peak memory on every run (measured on a 604-particle tank)."""
    return pq.ParquetFile(path).read()


def drop_snapshots_from(out_dir: Path, frame: int) -> None:
    """Remove snapshots numbered `frame` and later (written after the checkpoint a run resumes from)."""
    for path in (out_dir / SNAPSHOTS_DIR).glob("*.parquet"):
        if int(path.stem) >= frame:
            path.unlink()


class ProbeLog:
    """Probe samples of a run: `t_s`, one float64 column per probe, then the tank's motion; SI units.

    `add` buffers a sample and writes a closed part when `flush_every_s` of wall time
    have passed; `merge` joins the parts into probes.parquet and removes them. A value of
    None is written as null: a probe not sampled at that time (NaN stays a reading that
    found nothing). `sampling` says in the metadata when each column is sampled, and
    `before_first_solve` what the row at t = 0 holds. With another `stem` the same log holds
    other per-sample columns (the diagnostics).
    """

    def __init__(
        self,
        out_dir: Path,
        columns: list[ProbeColumn],
        case_text: str,
        motion: str = "",
        sampling: str = "",
        before_first_solve: str = "",
        flush_every_s: float = 2.0,
        stem: str = "probes",
    ):
        self._out_dir = out_dir
        self._merged = out_dir / f"{stem}.parquet"
        self._parts_dir = out_dir / f"{stem}.parts"
        self._parts_dir.mkdir(exist_ok=True)
        units = {"t_s": "s"} | {c.name: c.unit for c in columns}
        self._schema = pa.schema(
            [pa.field(name, pa.float64(), metadata={"unit": unit}) for name, unit in units.items()],
            metadata={
                "units": json.dumps(units),
                "probes": json.dumps({c.name: c.description for c in columns}),
                "frame": FRAME,
                "pressure": "gauge, Pa, over fluid and wall particles",
                "case": case_text,
                "motion": motion,
                "sampling": sampling,
                "before_first_solve": before_first_solve,
            },
        )
        self._rows: list[list[float]] = []
        self._parts = 0
        self._flush_every_s = flush_every_s
        self._last_flush = time.monotonic()

    def keep_until(self, t_s: float) -> None:
        """Continue an earlier log of this run: its samples up to `t_s` (from probes.parquet or
        from the parts a killed run left) become the first part, later ones are dropped."""
        merged = self._merged
        sources = sorted(self._parts_dir.glob("part-*.parquet")) + ([merged] if merged.exists() else [])
        tables = [read_parquet(p) for p in sources]
        table = pa.concat_tables(tables) if tables else self._schema.empty_table()
        times = table.column("t_s").to_numpy()
        table = table.filter(pa.array(times <= t_s + 1e-12 * max(1.0, t_s)))
        for path in sources:
            path.unlink()
        self._rows = [list(row) for row in zip(*(c.to_pylist() for c in table.columns), strict=True)]
        self.flush()

    def add(self, t_s: float, values: list[float | None]) -> None:
        """Buffer one sample at simulated time `t_s`; write a part if one is due."""
        self._rows.append([t_s, *values])
        if time.monotonic() - self._last_flush >= self._flush_every_s:
            self.flush()

    def flush(self) -> None:
        """Write the buffered samples as one closed part file."""
        self._last_flush = time.monotonic()
        if not self._rows:
            return
        columns = zip(*self._rows, strict=True)
        table = pa.Table.from_arrays([pa.array(c, type=pa.float64()) for c in columns], schema=self._schema)
        part = self._parts_dir / f"part-{self._parts:04d}.parquet"
        pq.write_table(table, part.with_suffix(".partial"))
        os.replace(part.with_suffix(".partial"), part)
        self._parts += 1
        self._rows.clear()

    def merge(self) -> Path:
        """Flush, join every part into the merged file (schema metadata kept), written to
        `<merged>.partial` and renamed over the merged file, then remove the parts."""
        self.flush()
        parts = sorted(self._parts_dir.glob("part-*.parquet"))
        table = pa.concat_tables([read_parquet(p) for p in parts]) if parts else self._schema.empty_table()
        path = self._merged
        partial = path.with_name(path.name + ".partial")
        # Every part has this log's columns; the metadata is the current run's (a resumed run's too).
        pq.write_table(table.replace_schema_metadata(self._schema.metadata), partial)
        # Whole or not at all: a reader in the instant the run ends sees the parts or the merged file.
        sync_replace(partial, path)
        shutil.rmtree(self._parts_dir)
        return path


def write_snapshot(out_dir: Path, frame: int, t_s: float, fields: dict[str, np.ndarray], pose: TankPose) -> Path:
    """Write frame `frame` at time `t_s`: columns t_s, particle_id, x_m, y_m, u_m_s, v_m_s, p_pa, phase, kind,
    free_surface (1 where eqs. 11-12 flag the particle), in the tank frame; the schema's metadata
    holds the frame and the tank's `pose` then (POSE_KEY), so a frame can be drawn where the tank was.

    `fields` holds copies of the particle arrays under the names `particle_id`, `position`,
    `velocity`, `pressure`, `phase`, `kind`, `free_surface`. The file appears complete or
    not at all, so a killed run leaves only readable frames.
    """
    n = fields["particle_id"].shape[0]
    table = pa.table(
        {
            "t_s": pa.array(np.full(n, t_s)),
            "particle_id": pa.array(fields["particle_id"].astype(np.uint64)),
            "x_m": pa.array(np.ascontiguousarray(fields["position"][:, 0])),
            "y_m": pa.array(np.ascontiguousarray(fields["position"][:, 1])),
            "u_m_s": pa.array(np.ascontiguousarray(fields["velocity"][:, 0])),
            "v_m_s": pa.array(np.ascontiguousarray(fields["velocity"][:, 1])),
            "p_pa": pa.array(fields["pressure"]),
            "phase": pa.array(fields["phase"].astype(np.uint32)),
            "kind": pa.array(fields["kind"].astype(np.uint8)),
            "free_surface": pa.array(fields["free_surface"].astype(np.uint8)),
        }
    )
    placed = {
        "tank_x_m": pose.x_m, "tank_y_m": pose.y_m, "tank_theta_rad": pose.theta_rad,
        "roll_center_m": list(pose.center_m),
    }  # fmt: skip
    table = table.replace_schema_metadata({"frame": FRAME, POSE_KEY: json.dumps(placed)})
    path = out_dir / SNAPSHOTS_DIR / f"{frame:06d}.parquet"
    pq.write_table(table, path.with_suffix(".partial"))
    os.replace(path.with_suffix(".partial"), path)
    return path


def write_run_json(out_dir: Path, record: dict[str, Any]) -> None:
    """Write run.json (see `write_json`)."""
    write_json(out_dir / RUN_FILE, record)


def sync_replace(partial: Path, path: Path) -> None:
    """Rename the written and flushed `partial` over `path`, durably: the file's data is on disk
    before the rename, and the rename is on disk when this returns."""
    with partial.open("rb+") as f:
        os.fsync(f.fileno())
    os.replace(partial, path)
    folder = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(folder)
    finally:
        os.close(folder)


def write_json(path: Path, data: dict[str, Any]) -> None:
    """Write `data` as JSON atomically (a reader never sees half a file); non-finite numbers become null."""
    tmp = path.with_suffix(".json.partial")
    tmp.write_text(json.dumps(_strict_json(data), indent=2, allow_nan=False) + "\n")
    sync_replace(tmp, path)


def _strict_json(value: Any) -> Any:
    if isinstance(value, float) and not np.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _strict_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_strict_json(v) for v in value]
    return value
