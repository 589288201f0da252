"""A run keeps the motion table it was driven by: a copy beside run.json, with the source's path,
SHA-256 and rows in run.json's `motion_table`, so that a resume, from any working folder, reads
the very table the run started with."""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

from ..case import Case, Table
from ..errors import OutputError

TABLE_COPY = "motion_table.csv"


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def keep_motion_table(case: Case, out_dir: Path) -> dict[str, Any] | None:
    """Copy the case's motion table into `out_dir`; its run.json record, None without a table."""
    table = next((c for c in case.motion if isinstance(c, Table)), None)
    if table is None:
        return None
    data = table.path.read_bytes()
    (out_dir / TABLE_COPY).write_bytes(data)
    return {
        "file": str(table.path),
        "sha256": hashlib.sha256(data).hexdigest(),
        "rows": int(table.columns["t_s"].size),
        "copy": TABLE_COPY,
    }


def resumed_table(run_dir: Path, record: dict[str, Any]) -> Path | None:
    """The copy a resume reads, checked against the SHA-256 the run recorded; None without a table.
    Raises OutputError when the copy is missing or changed."""
    kept = record.get("motion_table")
    if not kept:
        return None
    copy = run_dir / str(kept.get("copy", TABLE_COPY))
    if not copy.is_file():
        raise OutputError(f"{copy}: the run's copy of its motion table is missing; the run cannot be resumed as it ran")
    if sha256(copy) != kept.get("sha256"):
        raise OutputError(f"{copy}: changed since the run started (its SHA-256 differs from run.json's motion_table)")
    return copy.absolute()
