"""The results files, `results.parquet` and `results.json`, one row per run, and the selections of
rows that the chart and the report share.

Columns (SI units; null where a column does not apply or the run did not get that far):

| column | meaning |
|---|---|
| check, sweep | the check, and what the run varies: spacing, ppe_tolerance, gamma, time_step, density_ratio |
| resolution, spacing_m | particles per the check's length scale (e.g. `10/layer`), and the spacing, m |
| end_s, overrides | simulated time, s; the case overrides of the run (`dotted.key=value`) |
| density_ratio | heavy over light density, for the density-ratio sweep |
| ppe_tolerance, gamma | the pressure solve's relative tolerance; the blend of eq. (9) |
| time_step, courant, dt_s, dt_max_s | `adaptive` (courant and the cap dt_max_s, s) or `fixed` (dt_s, s) |
| acceleration_number | the adaptive rule's C_a (null without the acceleration limit, or on a fixed step) |
| density_smoothing, velocity_smoothing_epsilon | eq. (14) on or off; the XSPH coefficient |
| measured, theory | the check's headline quantity (unit in `results.json`'s checks) |
| error, abs_error | measured / theory - 1, and its magnitude |
| damping_ratio | a free decay's measured modal damping |
| wall_s, steps, particles | the run's wall seconds, steps and particles (fluid and wall) |
| threads, core_s_per_simulated_s | the solver threads the run used, and its cost: wall seconds times threads per simulated second |
| status, diagnostic | ok, broken, diverged, unmeasured or failed (`execute.STATUSES`), and why |
| detail | JSON: every probe or time the error was taken over |
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from ..run.output import write_json

RESULTS_STEM = "results"

COLUMNS = pa.schema([
    ("check", pa.string()), ("sweep", pa.string()), ("resolution", pa.string()), ("spacing_m", pa.float64()),
    ("end_s", pa.float64()), ("overrides", pa.string()), ("density_ratio", pa.float64()),
    ("ppe_tolerance", pa.float64()), ("gamma", pa.float64()), ("time_step", pa.string()),
    ("courant", pa.float64()), ("dt_s", pa.float64()), ("dt_max_s", pa.float64()), ("acceleration_number", pa.float64()),
    ("density_smoothing", pa.bool_()), ("velocity_smoothing_epsilon", pa.float64()),
    ("measured", pa.float64()), ("theory", pa.float64()), ("error", pa.float64()), ("abs_error", pa.float64()),
    ("damping_ratio", pa.float64()), ("wall_s", pa.float64()), ("steps", pa.int64()), ("particles", pa.int64()),
    ("threads", pa.int64()), ("core_s_per_simulated_s", pa.float64()), ("status", pa.string()), ("diagnostic", pa.string()), ("detail", pa.string()),
])  # fmt: skip


def write_results(out_dir: Path, rows: list[dict[str, Any]], about: dict[str, Any]) -> tuple[Path, Path]:
    """Write the rows as results.parquet (with `about` in its metadata) and results.json."""
    table = pa.Table.from_pylist(rows, schema=COLUMNS)
    table = table.replace_schema_metadata({"about": json.dumps(about)})
    parquet = out_dir / f"{RESULTS_STEM}.parquet"
    pq.write_table(table, parquet)
    path = out_dir / f"{RESULTS_STEM}.json"
    write_json(path, about | {"runs": [{name: row.get(name) for name in COLUMNS.names} for row in rows]})
    return parquet, path


def series(rows: list[dict[str, Any]], check: str, sweep: str) -> list[dict[str, Any]]:
    """The runs of `check` whose `sweep` is the one given, coarsest spacing first."""
    return sorted((r for r in rows if r["check"] == check and r["sweep"] == sweep), key=lambda r: -r["spacing_m"])


def reference(rows: list[dict[str, Any]], check: str, resolution: str) -> list[dict[str, Any]]:
    """The run of the spacing series of `check` at `resolution`: the reference of its knob sweeps."""
    return [r for r in series(rows, check, "spacing") if r["resolution"] == resolution]


def detail(row: dict[str, Any]) -> dict[str, Any]:
    """A row's `detail` column as a dictionary, empty where the run gave none."""
    return json.loads(row["detail"]) if row.get("detail") else {}
