"""Running one validation run and turning its outcome into a row of the results.

A run that diverges, mixes its phases, cannot be measured or is refused by the core is a
recorded result with its status and diagnostic, never an exception: stability limits are
findings. The run's own directory is deleted once measured; only the row is kept.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
from pathlib import Path
from typing import Any

from ..errors import CaseError
from ..run.runner import run as run_case
from .spec import Check, Measurement, MeasurementError, Run

STATUSES = ("ok", "broken", "diverged", "unmeasured", "failed")
"""ok: measured; broken: completed in an unphysical state (phases mixed); diverged: the core
stopped on a physical failure; unmeasured: completed, but the quantity could not be read;
failed: the case or the core refused the input."""


def execute(check: Check, run: Run, work_dir: Path) -> dict[str, Any]:
    """Run `run` of `check` in a directory under `work_dir` and return its row (see `results.COLUMNS`)."""
    from .. import _core

    row = _identity(check, run)
    out_dir = work_dir / re.sub(r"[^A-Za-z0-9.=_-]+", "_", run.label)
    try:
        case = check.case(run)
        result = run_case(case, out_dir, progress=False, overwrite=True)
    except (CaseError, _core.InputError) as e:
        return row | {"status": "failed", "diagnostic": str(e)}
    record = result.record
    threads = record["params"]["threads"] or os.cpu_count() or 1  # 0: one per core
    simulated = record["simulated_s"]
    row |= _settings(record["params"]) | {
        "wall_s": record["wall_s"],
        "steps": record["steps"],
        "particles": record["particles"]["total"],
        "threads": threads,
        "core_s_per_simulated_s": record["wall_s"] * threads / simulated if simulated > 0 else None,
    }
    try:
        if result.status == "diverged":
            d = record["diagnostic"]
            return row | {"status": "diverged", "diagnostic": f"{d['message']} [reason: {d['reason']}]"}
        try:
            measurement = check.measure(out_dir, case)
        except MeasurementError as e:
            return row | {"status": "unmeasured", "diagnostic": str(e)}
        return row | _measured(measurement)
    finally:
        shutil.rmtree(out_dir, ignore_errors=True)


def _identity(check: Check, run: Run) -> dict[str, Any]:
    return {
        "check": check.name,
        "sweep": run.sweep,
        "resolution": run.resolution,
        "spacing_m": run.spacing_m,
        "end_s": run.end_s,
        "overrides": " ".join(run.overrides),
        "density_ratio": run.variant.get("density_ratio"),
    }


def _settings(params: dict[str, Any]) -> dict[str, Any]:
    """The knobs' values the run used, from run.json's params."""
    fixed = params["dt_s"] > 0
    return {
        "ppe_tolerance": params["ppe_tolerance"],
        "gamma": params["gamma"],
        "time_step": "fixed" if fixed else "adaptive",
        "courant": None if fixed else params["courant"],
        "dt_s": params["dt_s"] if fixed else None,
        "dt_max_s": None if fixed else params["dt_max_s"],
        "acceleration_number": None if fixed else params.get("acceleration_number") or None,
        "density_smoothing": params["density_smoothing"],
        "velocity_smoothing_epsilon": params.get("velocity_smoothing_epsilon"),
    }


def _measured(m: Measurement) -> dict[str, Any]:
    finite = math.isfinite(m.error)
    status = "broken" if m.broken else "ok" if finite else "unmeasured"
    return {
        "measured": m.measured,
        "theory": m.theory,
        "error": m.error,
        "abs_error": abs(m.error),
        "damping_ratio": m.damping_ratio,
        "status": status,
        "diagnostic": m.broken or (None if finite else "the measured quantity is not a number"),
        "detail": json.dumps(m.detail, allow_nan=True, default=float),
    }
