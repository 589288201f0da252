"""The chart the user asked for: error (log) against cost (log), in wall seconds (top row) and in
core-seconds per simulated second (bottom row), the cost a user reads against their own hardware.

Left, the spacing series: one curve per check, each point labelled by its resolution and the
pressure solve's tolerance. Right, the knob sweeps: one curve per check and knob, through the
sweep's reference run at the defaults, each point labelled by the knob's value. A run with no
error (diverged, unmeasured) is drawn as a cross on the top edge at its cost.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from matplotlib.axes import Axes

from ..plot.canvas import new_figure, save
from .knobs import KNOBS
from .results import reference, series
from .spec import Check

ERROR_FLOOR = 1e-4
"""Errors below this are drawn at it: an exact result has no place on a log axis."""


COSTS = {"wall_s": "wall time, s", "core_s_per_simulated_s": "core-seconds per simulated second"}
"""The cost axes, one row of the chart each: the results column and its label."""


def draw_chart(rows: list[dict[str, Any]], checks: dict[str, Check], path: Path) -> Path:
    figure = new_figure(15, 13)
    colours = {name: f"C{k % 10}" for k, name in enumerate(checks)}
    for (cost, cost_label), (spacing, knobs) in zip(COSTS.items(), figure.subplots(2, 2), strict=True):
        for name, check in checks.items():
            spacing_runs = series(rows, name, "spacing")
            if not spacing_runs:
                continue  # a limit sweep (density ratio) has no spacing series; the report tabulates it
            _curve(spacing, spacing_runs, cost, colours[name], check.title, _spacing_label)
        for (name, curve), points in _sweeps(rows).items():
            knob = next(r["sweep"] for r in points if r["sweep"] != "spacing")
            label = f"{checks[name].title}: {curve}"
            marker, line = _STYLES[curve]
            _curve(knobs, points, cost, colours[name], label, lambda r, knob=knob: knob_value(r, knob), marker, line)
        for axes, title in ((spacing, "spacing series, defaults"), (knobs, "solver settings swept on one spacing")):
            if axes.has_data():  # a panel whose runs lack this cost (results of an earlier version) stays empty
                axes.set_xscale("log")
                axes.set_yscale("log")
            axes.set_xlabel(cost_label)
            axes.set_ylabel("|relative error|")
            axes.set_title(title)
            axes.grid(True, which="both", alpha=0.3)
            if axes.get_legend_handles_labels()[0]:
                axes.legend(fontsize=7, loc="best")
    return save(figure, path)


_STYLES = {
    "ppe tolerance": ("s", "-"),
    "gamma": ("^", "--"),
    "Courant number": ("D", ":"),
    "fixed time step": ("v", "-."),
}
"""Marker and line style of each knob's curve."""


def _sweeps(rows: list[dict[str, Any]]) -> dict[tuple[str, str], list[dict[str, Any]]]:
    """Per (check, curve), the sweep's runs in the knob's order: one curve per knob, the time step's
    split into the Courant number and the fixed step; all but the fixed step pass through the
    sweep's reference run at the defaults."""
    out: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for r in rows:
        if r["sweep"] in KNOBS and has_settings(r):
            out.setdefault((r["check"], _curve_name(r)), []).append(r)
    for (name, curve), points in out.items():
        knob = points[0]["sweep"]
        if curve != "fixed time step":
            points += reference(rows, name, points[0]["resolution"])
        points.sort(key=lambda r, knob=knob: knob_order(r, knob))
    return out


def _curve_name(row: dict[str, Any]) -> str:
    if row["sweep"] != "time_step":
        return row["sweep"].replace("_", " ")
    return "fixed time step" if row["time_step"] == "fixed" else "Courant number"


def has_settings(row: dict[str, Any]) -> bool:
    """Whether the run got far enough to record the settings it ran with (a case that failed to
    load has only its overrides)."""
    return row.get("time_step") is not None


def knob_value(row: dict[str, Any], knob: str) -> str:
    """The swept setting of a run, as a label: `tol 1e-05`, `gamma 0.03`, `C 0.3`, `dt 1 ms`; the
    overrides of a run without recorded settings."""
    if not has_settings(row):
        return row.get("overrides") or "?"
    if knob == "ppe_tolerance":
        return f"tol {_tolerance(row)}"
    if knob == "gamma":
        return f"gamma {row['gamma']:g}"
    if row["time_step"] == "fixed":
        return f"dt {row['dt_s'] * 1e3:g} ms"
    c_a = row.get("acceleration_number")
    return f"C {row['courant']:g}" + (f", C_a {c_a:g}" if c_a else "")


def knob_order(row: dict[str, Any], knob: str) -> tuple[float, float]:
    """Sort key of a run along a knob's sweep (the Courant runs before the fixed steps)."""
    if knob == "ppe_tolerance":
        return (0.0, row["ppe_tolerance"])
    if knob == "gamma":
        return (0.0, row["gamma"])
    return (1.0, row["dt_s"]) if row["time_step"] == "fixed" else (0.0, row["courant"])


def _spacing_label(row: dict[str, Any]) -> str:
    return f"{row['resolution']}, tol {_tolerance(row)}"


def _tolerance(row: dict[str, Any]) -> str:
    return "?" if row.get("ppe_tolerance") is None else f"{row['ppe_tolerance']:.0e}"


def _curve(
    axes: Axes,
    points: list[dict[str, Any]],
    cost: str,
    colour: str,
    label: str,
    text,
    marker: str = "o",
    line: str = "-",
) -> None:
    """The points' errors against their `cost` (a results column)."""
    measured = [r for r in points if r.get(cost) is not None and _finite(r.get("abs_error"))]
    x = [r[cost] for r in measured]
    y = [max(r["abs_error"], ERROR_FLOOR) for r in measured]
    if measured:
        axes.plot(x, y, marker=marker, linestyle=line, color=colour, label=label, linewidth=1, markersize=4)
    for r, xi, yi in zip(measured, x, y, strict=True):
        axes.annotate(text(r), (xi, yi), fontsize=6, xytext=(3, 3), textcoords="offset points", color=colour)
    failed = [r for r in points if r.get(cost) is not None and not _finite(r.get("abs_error"))]
    for k, r in enumerate(failed):
        axes.plot([r[cost]], [1.0], marker="x", color=colour, markersize=7, transform=axes.get_xaxis_transform())
        # Staggered downwards: failed runs of one curve often share a cost.
        axes.annotate(f"{text(r)}: {r['status']}", (r[cost], 1.0), xycoords=("data", "axes fraction"),
                      fontsize=6, xytext=(3, -10 - 8 * (k % 4)), textcoords="offset points", color=colour)  # fmt: skip


def _finite(value: Any) -> bool:
    return value is not None and math.isfinite(value)
