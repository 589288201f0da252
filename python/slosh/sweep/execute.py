"""`slosh sweep`: plan the points, run those not finished on Dask, write the results table."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from ..analysis.signals import STEADY_TOLERANCE
from ..case import Case
from .cluster import (
    LOCAL_ACCESS,
    Access,
    check_shared_folder,
    connect,
    require_distributed,
    run_points,
    threads_per_point,
)
from .dataset import results_table, write_results
from .grid import Axis
from .plan import plan_points
from .point import PointSettings
from .progress import SweepProgress
from .store import open_sweep, point_dir, read_finished, sweep_record


@dataclass(frozen=True)
class SweepResult:
    """How a sweep ended: the count of points by status (completed, diverged, failed, missing), the
    error of each failed point by id, the points that an earlier sweep had finished, the results file."""

    statuses: dict[str, int]
    failures: dict[str, str]
    skipped: int
    results: Path


def run_sweep(
    base: Case,
    axes: list[Axis],
    out_dir: Path,
    scheduler: str | None,
    workers: int | None,
    steady_tolerance: float = STEADY_TOLERANCE,
    access: Access = LOCAL_ACCESS,
) -> SweepResult:
    """Run every point of the grid of `axes` over `base` that is not finished in `out_dir`, on a new
    local cluster or on `scheduler`, then write results.parquet (also when interrupted). Each
    point's probes are analysed with `steady_tolerance` (see `slosh.analysis.analyze_run`).

    Raises CaseError for a bad axis or point (before anything runs) and ClusterError when no
    cluster can be had (Dask not installed among them), or `scheduler` is a plain tcp:// one off
    this machine and `access` does not say `insecure` (see `slosh.sweep.cluster.Access`). The solver threads of a point are `base.solver.threads` where set.
    """
    require_distributed()  # before the sweep directory is made
    # Absolute before anything is submitted: a worker writes relative to its own working folder.
    out_dir = Path(out_dir).resolve()
    record = sweep_record(base, axes)
    points = plan_points(record, axes)
    open_sweep(out_dir, record)
    todo = [p for p in points if read_finished(point_dir(out_dir, p.id)) is None]
    skipped = len(points) - len(todo)
    failures: dict[str, str] = {}
    try:
        if todo:
            with (
                connect(scheduler, workers, len(todo), access) as client,
                SweepProgress(len(points), skipped) as progress,
            ):
                if scheduler is not None:
                    check_shared_folder(client, out_dir)
                threads = base.solver.threads if base.solver.threads is not None else threads_per_point(client)
                settings = PointSettings(threads, steady_tolerance)
                failures = run_points(client, todo, out_dir, settings, progress, skipped)
    finally:
        table = results_table(record, points, out_dir, failures)
        results = write_results(out_dir, table)
    return SweepResult(dict(Counter(table.column("status").to_pylist())), failures, skipped, results)
