"""Reading a tabulated tank motion: a CSV file with a header row.

Columns: `t_s` (s, strictly increasing) and any of `x_m`, `y_m` (tank displacement, m)
and `theta_rad` (roll angle about the case's `center_m`, counter-clockwise positive, rad).
The file is parsed by `pyarrow.csv`. Blank lines (before the header too) and rows of empty cells
are skipped; an error names the row by its line in the file and never quotes the file's content.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
from pyarrow import csv

MAX_BYTES = 64 * 2**20
"""Largest motion table read, bytes: a day of motion at 1 kHz in four columns is a few hundred MB
less; a path to /dev/zero or a pipe must not be read until memory runs out."""
TIME_COLUMN = "t_s"
MOTION_COLUMNS = ("x_m", "y_m", "theta_rad")


def read_motion_table(path: Path) -> dict[str, np.ndarray]:
    """Columns of the table at `path` as float64 arrays; ValueError with the reason if invalid. The
    reason never quotes the file's content."""
    name = repr(str(path))
    try:
        size = path.stat().st_size
    except OSError as e:
        raise ValueError(f"cannot read motion table {name}: {e.strerror}") from None
    if not path.is_file():
        raise ValueError(f"motion table {name} is not a regular file (a device or a pipe is not read)")
    if size > MAX_BYTES:
        raise ValueError(f"motion table {name} is {size} bytes; at most {MAX_BYTES} are read")
    try:
        data = path.read_bytes()
        data.decode("utf-8")
    except OSError as e:
        raise ValueError(f"cannot read motion table {name}: {e.strerror}") from None
    except UnicodeDecodeError as e:
        raise ValueError(f"motion table {name} is not a CSV table of numbers ({e})") from None
    if not data.strip():
        raise ValueError(f"motion table {name} is empty")
    try:
        header, columns, lines, malformed = _cells(data)
    except pa.ArrowInvalid:  # its message may quote the file
        raise ValueError(f"motion table {name} is not a CSV table of numbers (the CSV parser refused it)") from None
    unknown = [c for c in header if c != TIME_COLUMN and c not in MOTION_COLUMNS]
    if unknown or TIME_COLUMN not in header or len(header) < 2 or len(set(header)) != len(header):
        raise ValueError(
            f"motion table {name}: its header row must name {TIME_COLUMN!r} and one or more of "
            f"{', '.join(MOTION_COLUMNS)}, each once"
        )
    values, unread = [], list(malformed)
    for cells in columns:
        try:
            values.append(np.array(pc.cast(cells, pa.float64()), dtype=np.float64))
        except pa.ArrowInvalid:
            unread.append(int(lines[_first_unread(cells)]))
    if unread:
        raise ValueError(f"motion table {name}: row {min(unread)} is not {len(header)} numbers")
    if lines.size < 2:
        raise ValueError(f"motion table {name} needs at least 2 rows of {len(header)} numbers")
    finite = np.all(np.isfinite(values), axis=0)
    if not finite.all():
        raise ValueError(
            f"motion table {name} is not a CSV table of numbers: row {lines[np.argmin(finite)]} holds a value "
            "that is not finite (NaN, infinite or beyond 1.8e308)"
        )
    table = dict(zip(header, values, strict=True))
    later = np.diff(table[TIME_COLUMN]) > 0
    if not later.all():
        raise ValueError(
            f"motion table {name}: {TIME_COLUMN} must strictly increase, and does not at row {lines[np.argmin(later) + 1]}"
        )
    return table


def _cells(data: bytes) -> tuple[list[str], list[pa.ChunkedArray], np.ndarray, list[int]]:
    """The header (cells stripped), the cells of each column as trimmed strings over the rows after
    it that hold something, those rows' lines in the file, and the lines of the rows whose count of
    cells is not the header's."""
    leading = data[: len(data) - len(data.lstrip())].rstrip(b" \t")
    skipped = len(leading.splitlines())  # the blank lines before the header
    aside: list[tuple[int, bool]] = []  # (line, blank) of each row the parser set aside

    def set_aside(row: csv.InvalidRow) -> str:
        aside.append((row.number, not row.text.strip()))
        return "skip"

    table = csv.read_csv(
        pa.py_buffer(data),
        read_options=csv.ReadOptions(
            # One block and one thread: the parser numbers the rows it sets aside by their lines.
            use_threads=False, block_size=len(data), skip_rows=skipped, autogenerate_column_names=True
        ),
        parse_options=csv.ParseOptions(invalid_row_handler=set_aside, ignore_empty_lines=False),
        convert_options=csv.ConvertOptions(
            column_types=dict.fromkeys((f"f{i}" for i in range(1 + len(MOTION_COLUMNS))), pa.string()),
            strings_can_be_null=False, null_values=[],
        ),
    )  # fmt: skip
    numbers = np.arange(skipped + 1, skipped + table.num_rows + len(aside) + 1)
    lines = np.setdiff1d(numbers, [line for line, _ in aside])
    # Columns past the fourth are typed by inference (a header that wide is refused anyway).
    cells = [pc.utf8_trim_whitespace(column.cast(pa.string())) for column in table.columns]
    header = [column[0].as_py() for column in cells]
    held = ~functools.reduce(np.logical_and, [np.asarray(pc.equal(column, "")) for column in cells])
    held[0] = False
    columns = [column.filter(pa.array(held)) for column in cells]
    return header, columns, lines[held], [line for line, blank in aside if not blank]


def _first_unread(cells: pa.ChunkedArray) -> int:
    """Index of the first of `cells` Arrow does not read as a float64, where one is not: its cast says
    that one fails, not which, so the half holding the first failure is halved until one cell is left."""

    def read(part: pa.ChunkedArray) -> bool:
        try:
            pc.cast(part, pa.float64())
        except pa.ArrowInvalid:
            return False
        return True

    low, high = 0, len(cells)
    while high - low > 1:
        middle = (low + high) // 2
        low, high = (middle, high) if read(cells[low:middle]) else (low, middle)
    return low
