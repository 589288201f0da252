"""`slosh export DIR --csv`: the probe log (and with --snapshots each snapshot) as CSV under DIR/csv,
a units row under the names, the values exact; the log's metadata beside it; the files replaced
by the next export, and by a run's --overwrite, a user's own kept."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from helpers import MINIMAL_CASE, run_case_text, run_slosh

CASE = MINIMAL_CASE.replace("time: {end_s: 0.05}", "time: {end_s: 0.04, snapshot_interval_s: 0.02}")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    return run_case_text(tmp_path_factory.mktemp("export"), CASE)


def read_csv(path: Path) -> tuple[list[str], list[str], list[list[str]]]:
    """The names row, the units row and the value rows, as Python's csv module reads them."""
    with path.open(newline="") as f:
        names, units, *rows = csv.reader(f)
    return names, units, rows


def same_values(cells: list[str], values: list) -> bool:
    """The CSV cells read back to the column's values: exact floats, empty for null, nan for NaN."""
    for cell, value in zip(cells, values, strict=True):
        if value is None:
            if cell != "":
                return False
        elif isinstance(value, float) and math.isnan(value):
            if cell != "nan":
                return False
        elif float(cell) != value:
            return False
    return True


def test_the_probe_log_as_csv_with_its_units(run_dir):
    result = run_slosh("export", str(run_dir), "--csv", cwd=run_dir.parent)
    assert result.returncode == 0, result.stderr
    assert f"wrote 2 files into {run_dir / 'csv'}" in result.stderr
    assert sorted(p.name for p in (run_dir / "csv").iterdir()) == ["probes.csv", "probes.json"]
    table = pq.read_table(run_dir / "probes.parquet")
    names, units, rows = read_csv(run_dir / "csv" / "probes.csv")
    assert names == table.column_names == ["t_s", "P", "FS", "tank_x_m", "tank_y_m", "tank_theta_rad"]
    assert units == ["s", "Pa", "m", "m", "m", "rad"]
    assert units == [table.schema.field(c).metadata[b"unit"].decode() for c in names]
    assert len(rows) == table.num_rows == 5
    for k, name in enumerate(names):
        assert same_values([row[k] for row in rows], table.column(name).to_pylist()), name
    assert rows[0][1] == "nan"  # the pressure at t = 0, before the first solve
    metadata = json.loads((run_dir / "csv" / "probes.json").read_text())
    assert metadata["units"] == dict(zip(names, units, strict=True))
    assert metadata["probes"]["P"]["kind"] == "pressure" and metadata["frame"].startswith("tank-fixed")
    assert set(metadata) >= {"pressure", "sampling", "before_first_solve", "case", "motion"}


def test_snapshots_as_csv_and_the_next_export_replaces_them(run_dir):
    (run_dir / "csv").mkdir(exist_ok=True)
    (run_dir / "csv" / "mine.txt").write_text("x")
    result = run_slosh("export", str(run_dir), "--csv", "--snapshots", cwd=run_dir.parent)
    assert result.returncode == 0, result.stderr
    snapshots = sorted((run_dir / "snapshots").glob("*.parquet"))
    assert [p.name for p in sorted((run_dir / "csv" / "snapshots").iterdir())] == [f"{p.stem}.csv" for p in snapshots]
    table = pq.read_table(snapshots[-1])
    names, units, rows = read_csv(run_dir / "csv" / "snapshots" / f"{snapshots[-1].stem}.csv")
    assert names == table.column_names
    assert dict(zip(names, units, strict=True)) == {
        "t_s": "s", "particle_id": "", "x_m": "m", "y_m": "m", "u_m_s": "m/s", "v_m_s": "m/s", "p_pa": "Pa",
        "phase": "", "kind": "", "free_surface": "",
    }  # fmt: skip
    for k, name in enumerate(names):
        assert same_values([row[k] for row in rows], table.column(name).to_pylist()), name
    again = run_slosh("export", str(run_dir), "--csv", cwd=run_dir.parent)
    assert again.returncode == 0, again.stderr
    assert sorted(p.name for p in (run_dir / "csv").iterdir()) == ["mine.txt", "probes.csv", "probes.json"]


def test_export_needs_a_format_and_a_run(run_dir, tmp_path):
    result = run_slosh("export", str(run_dir), cwd=run_dir.parent)
    assert result.returncode == 2 and "--csv" in result.stderr and "Traceback" not in result.stderr
    missing = run_slosh("export", "missing", "--csv", cwd=tmp_path)
    assert missing.returncode == 2 and "missing is not a slosh run directory" in missing.stderr
