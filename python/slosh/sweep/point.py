"""One point of a sweep, as a Dask task: run the case, analyse it, then mark it finished.

This module is what a worker imports: it needs slosh, not Dask.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..analysis.analyze import analyze_run
from ..case import Case
from ..errors import SloshError
from ..run.runner import run
from .store import mark_finished, read_finished

FINAL_STATUSES = ("completed", "diverged")
"""Run endings that are the point's answer: a diverged run diverges again when rerun on the same
threads (bitwise), so it is finished too; anything else is a failure to run again."""


@dataclass(frozen=True)
class PointSettings:
    """How every point of a sweep runs: its solver threads, and the relative scatter of the
    one-period first harmonics that the analysis allows in a steady state."""

    threads: int
    steady_tolerance: float


def run_point(
    case: Case, run_dir: str, point_id: str, parameters: dict[str, Any], settings: PointSettings
) -> dict[str, Any]:
    """Run `case` with `settings` into `run_dir`, write its point.json and return it.

    Raises SloshError when the run ends otherwise than completed or diverged, so the point
    counts as failed and is run again by the next sweep. A point already finished is not run
    again: Dask recomputes a task whose result was held by a worker that died, and the result
    is the point.json on disk.
    """
    finished = read_finished(Path(run_dir))
    if finished is not None:
        return finished
    solver = case.solver.model_copy(update={"threads": settings.threads})
    result = run(case.model_copy(update={"solver": solver}), run_dir, progress=False, overwrite=True)
    if result.status not in FINAL_STATUSES:
        raise SloshError(f"the run ended {result.status}")
    summary = {
        "point_id": point_id,
        "parameters": parameters,
        "status": result.status,
        "wall_s": result.record["wall_s"],
        "threads": settings.threads,
        "analysis": analyze_run(Path(run_dir), steady_tolerance=settings.steady_tolerance),
    }
    mark_finished(Path(run_dir), summary)
    return summary
