"""The verification set: which checks, at which spacings and settings, run in what order."""

from __future__ import annotations

import math
import os
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .._version import __version__
from .chart import draw_chart
from .checks import CHECKS
from .execute import execute
from .knobs import knob_runs
from .report import write_report
from .results import write_results
from .spec import Check, Run

CHART_FILE = "chart.png"
REPORT_FILE = "validation.md"


def plan(quick: bool, only: list[str] | None = None) -> list[tuple[Check, Run]]:
    """Every run of the selected checks (all by default): each spacing series, then its knob sweeps."""
    planned = []
    for name, check in CHECKS.items():
        if only and name not in only:
            continue
        series = check.runs(quick)
        planned += [(check, run) for run in series + knob_runs(series, quick)]
    return planned


def scheme_settings() -> dict[str, Any]:
    """The default `physics.stabilisation` and what it sets over the core's defaults (its density
    relaxation time is sqrt(l0 / g), which follows each run's spacing)."""
    from ..case import Physics
    from ..scene import PER_UNIT_TIME, PER_UNIT_TIME_STEP

    default = Physics().stabilisation
    extra = {"density_relaxation_time_s": "sqrt(l0 / g)", "density_smoothing": "off under auto"}
    sets = {**PER_UNIT_TIME, **PER_UNIT_TIME_STEP, **extra} if default == "per_unit_time" else {}
    return {"stabilisation": default, "sets": sets}


def validate(
    out_dir: Path,
    quick: bool = False,
    only: list[str] | None = None,
    report: Path | None = None,
    command: str = "slosh validate",
    echo: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """Run the set into `out_dir`: results.parquet and results.json, chart.png, and the Markdown
    report at `report` (default `out_dir/validation.md`). Returns the rows."""
    from .. import _core

    out_dir.mkdir(parents=True, exist_ok=True)
    planned = plan(quick, only)
    selected = {check.name: check for check, _ in planned}
    rows = []
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="slosh-validate-") as work:
        for k, (check, run) in enumerate(planned, 1):
            row = execute(check, run, Path(work))
            rows.append(row)
            if echo:
                echo(f"[{k}/{len(planned)}] {_progress(row, run)}")
    about = {
        "slosh_version": __version__,
        "core_version": _core.__version__,
        "core_defaults": _core.default_params(),
        "scheme": scheme_settings(),
        "quick": quick,
        "command": command,
        "cpu_count": os.cpu_count(),
        "total_wall_s": time.monotonic() - started,
        "checks": {c.name: {"title": c.title, "quantity": c.quantity, "theory": c.theory} for c in selected.values()},
    }
    write_results(out_dir, rows, about)
    chart = draw_chart(rows, selected, out_dir / CHART_FILE)
    write_report(rows, about, selected, chart, report or out_dir / REPORT_FILE)
    return rows


def _progress(row: dict[str, Any], run: Run) -> str:
    error = row.get("error")
    shown = f"error {error:+.2%}" if error is not None and math.isfinite(error) else row["status"]
    wall = row.get("wall_s")
    timing = f" in {wall:.1f} s" if wall is not None else ""
    note = f" ({row['status']}: {row['diagnostic']})" if row["status"] != "ok" else ""
    return f"{run.label}: {shown}{timing}{note}"
