"""CSV copies of a run's probe log and snapshots, for readers without Parquet (`slosh export DIR --csv`).

Each file has two header rows, the column names and then each column's unit (SI; empty for an
index or a flag), so that a spreadsheet shows them and MATLAB's `readtable` takes them
(`VariableUnitsLine`, 2); pandas reads it with `header=[0, 1]`, Python's `csv` module as any other
row. The values are written by pyarrow, each double in the shortest form that reads back to it: an
empty cell is null (a probe not due at that row), `nan` a reading that found nothing. What the
probe log's schema metadata says (the probes' descriptions, the frame, the pressure's semantics,
the sampling, the case) goes into `probes.json` beside it.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pyarrow as pa
import pyarrow.csv as pa_csv
import pyarrow.parquet as pq

from .output import CSV_DIR, SNAPSHOT_UNITS, SNAPSHOTS_DIR, write_json
from .owned import CSV_FILES, fresh_folder
from .rundir import RunDir

PROBES_CSV = "probes.csv"
PROBES_METADATA = "probes.json"
JSON_METADATA = ("units", "probes")
"""The probe log's metadata keys whose values are JSON (the others are text)."""


def export_csv(run: RunDir, snapshots: bool) -> list[Path]:
    """Replace `<run>/csv/` by `probes.csv` and `probes.json` (where the run has logged a sample) and,
    with `snapshots`, `snapshots/NNNNNN.csv` per snapshot; returns the files written."""
    out_dir = fresh_folder(run.path / CSV_DIR, CSV_FILES)
    written = []
    if run.probes is not None:
        metadata = {key.decode(): value.decode() for key, value in (run.probes.schema.metadata or {}).items()}
        metadata |= {key: json.loads(metadata[key]) for key in JSON_METADATA if key in metadata}
        units = metadata.get("units", {})
        written.append(write_csv(run.probes, [units.get(c, "") for c in run.probes.column_names], out_dir / PROBES_CSV))
        write_json(out_dir / PROBES_METADATA, metadata)
        written.append(out_dir / PROBES_METADATA)
    if snapshots and run.snapshots:
        (out_dir / SNAPSHOTS_DIR).mkdir(exist_ok=True)
        for path in run.snapshots:
            table = pq.read_table(path)
            units = [SNAPSHOT_UNITS[c] for c in table.column_names]
            written.append(write_csv(table, units, out_dir / SNAPSHOTS_DIR / f"{path.stem}.csv"))
    return written


def write_csv(table: pa.Table, units: list[str], path: Path) -> Path:
    """`table` as CSV at `path`: the column names, the `units` row, then the values."""
    header = io.StringIO()
    rows = csv.writer(header, lineterminator="\n")
    rows.writerow(table.column_names)
    rows.writerow(units)
    with path.open("wb") as sink:
        sink.write(header.getvalue().encode())
        pa_csv.write_csv(table, sink, pa_csv.WriteOptions(include_header=False))
    return path
