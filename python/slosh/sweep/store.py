"""The sweep directory: sweep.json (what is swept), one run directory per point, the results table.

    DIR/sweep.json                  the base case (resolved), the axes, the slosh version
    DIR/points/<id>/                the point's run directory, as `slosh run --out` writes it
    DIR/points/<id>/point.json      written last, atomically: the point finished (its status,
                                    wall time, threads and first-harmonic analysis)
    DIR/results.parquet             one row per point of the latest sweep (see `dataset`)

A point is finished only once point.json exists: a worker killed mid-point leaves a run
directory without it, and the next sweep runs that point again from the start.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml

from .._version import __version__
from ..case import Case, parse_case
from ..errors import CaseError, OutputError
from ..run.output import write_json
from .grid import Axis, overrides

SWEEP_FILE = "sweep.json"
POINTS_DIR = "points"
FINISHED_FILE = "point.json"
RESULTS_FILE = "results.parquet"


def sweep_record(base: Case, axes: list[Axis]) -> dict[str, Any]:
    """sweep.json's content for the base case (every --set applied, no --vary) and the axes."""
    return {
        "version": __version__,
        "case_file": base.source,
        "case_dir": str(Path(base.source).parent.resolve()),
        "case": base.resolved(),
        "vary": [{"key": a.key, "values": list(a.values)} for a in axes],
    }


def point_case(record: dict[str, Any], parameters: dict[str, Any]) -> Case:
    """The case of one point: the sweep's base case with the point's values set; raises CaseError."""
    text = yaml.safe_dump(record["case"], sort_keys=False)
    return parse_case(text, record["case_file"], Path(record["case_dir"]), overrides(parameters))


def open_sweep(out_dir: Path, record: dict[str, Any]) -> None:
    """Make `out_dir` the directory of this sweep: a new one, or an earlier sweep of the same base
    case (whose finished points are kept); raises CaseError if it holds another case's sweep."""
    path = out_dir / SWEEP_FILE
    if path.is_file():
        if read_sweep(out_dir)["case"] != record["case"]:
            raise CaseError(
                str(out_dir),
                [("--out", "holds a sweep of another case (or other --set values): choose another directory")],
            )
    elif out_dir.exists() and any(out_dir.iterdir()):
        raise CaseError(str(out_dir), [("--out", f"is not empty and has no {SWEEP_FILE}: choose another directory")])
    (out_dir / POINTS_DIR).mkdir(parents=True, exist_ok=True)
    write_json(path, record)


def is_sweep(path: Path) -> bool:
    """Whether `path` is a sweep directory (it has sweep.json)."""
    return (path / SWEEP_FILE).is_file()


def read_sweep(out_dir: Path) -> dict[str, Any]:
    """sweep.json of the sweep in `out_dir`; raises OutputError if unreadable."""
    try:
        return json.loads((out_dir / SWEEP_FILE).read_text())
    except (OSError, ValueError) as e:
        raise OutputError(f"{out_dir / SWEEP_FILE}: cannot be read ({e})") from e


def point_dir(out_dir: Path, point_id: str) -> Path:
    """The run directory of a point."""
    return out_dir / POINTS_DIR / point_id


def read_finished(run_dir: Path) -> dict[str, Any] | None:
    """The point.json of a finished point, None if the point has not finished; OutputError for one
    that cannot be read or is not a JSON object."""
    path = run_dir / FINISHED_FILE
    try:
        summary = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as e:
        raise OutputError(f"{path}: cannot be read ({e}); remove it to run the point again") from None
    if not isinstance(summary, dict):
        raise OutputError(f"{path}: not a point's summary (a JSON object); remove it to run the point again")
    return summary


def mark_finished(run_dir: Path, summary: dict[str, Any]) -> None:
    """Write point.json: the last file of a point, so a half-finished point never looks finished."""
    write_json(run_dir / FINISHED_FILE, summary)
