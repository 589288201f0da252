"""Reading a tabulated tank motion: a CSV file with a header row.

Columns: `t_s` (s, strictly increasing) and any of `x_m`, `y_m` (tank displacement, m)
and `theta_rad` (roll angle about the case's `center_m`, counter-clockwise positive, rad).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

MAX_BYTES = 64 * 2**20
"""Largest motion table read, bytes: a day of motion at 1 kHz in four columns is a few hundred MB
less; a path to /dev/zero or a pipe must not be read until memory runs out."""
TIME_COLUMN = "t_s"
MOTION_COLUMNS = ("x_m", "y_m", "theta_rad")


def read_motion_table(path: Path) -> dict[str, np.ndarray]:
    """Columns of the table at `path` as float64 arrays; ValueError with the reason if invalid. The
    reason never quotes the file's content."""
    try:
        size = path.stat().st_size
    except OSError as e:
        raise ValueError(f"cannot read motion table {str(path)!r}: {e.strerror}") from None
    if not path.is_file():
        raise ValueError(f"motion table {str(path)!r} is not a regular file (a device or a pipe is not read)")
    if size > MAX_BYTES:
        raise ValueError(f"motion table {str(path)!r} is {size} bytes; at most {MAX_BYTES} are read")
    try:
        with path.open(newline="", encoding="utf-8") as f:
            rows = [row for row in csv.reader(f) if row and any(cell.strip() for cell in row)]
    except OSError as e:
        raise ValueError(f"cannot read motion table {str(path)!r}: {e.strerror}") from None
    except (csv.Error, UnicodeDecodeError) as e:
        raise ValueError(f"motion table {str(path)!r} is not a CSV table of numbers ({e})") from None
    if not rows:
        raise ValueError(f"motion table {str(path)!r} is empty")
    header = [cell.strip() for cell in rows[0]]
    unknown = [c for c in header if c != TIME_COLUMN and c not in MOTION_COLUMNS]
    if unknown or TIME_COLUMN not in header or len(header) < 2 or len(set(header)) != len(header):
        raise ValueError(
            f"motion table {str(path)!r}: its header row must name {TIME_COLUMN!r} and one or more of "
            f"{', '.join(MOTION_COLUMNS)}, each once"
        )
    values = np.empty((len(rows) - 1, len(header)))
    for k, row in enumerate(rows[1:]):
        try:
            values[k] = [float(cell) for cell in row]
        except ValueError:
            raise ValueError(f"motion table {str(path)!r}: row {k + 2} is not {len(header)} numbers") from None
    if values.ndim != 2 or values.shape[0] < 2 or values.shape[1] != len(header):
        raise ValueError(f"motion table {str(path)!r} needs at least 2 rows of {len(header)} numbers")
    if not np.all(np.isfinite(values)):
        raise ValueError(f"motion table {str(path)!r} holds non-finite values")
    table = {name: values[:, i].copy() for i, name in enumerate(header)}
    if np.any(np.diff(table[TIME_COLUMN]) <= 0):
        raise ValueError(f"motion table {str(path)!r}: {TIME_COLUMN} must strictly increase")
    return table
