"""Time histories of a run's probes, one figure per kind of probe, and of the tank's motion."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow as pa

from .canvas import new_figure, save

Line = tuple[str, float, str]
"""A line of a panel: the log column, the factor from its SI unit to the plotted one, the legend label."""
Panel = tuple[str, list[Line]]
"""An axes of a figure: its y label and its lines."""

GROUPS = {
    "elevation": ("elevations", 1e3, "elevation (mm)"),
    "pressure": ("pressures", 1.0, "gauge pressure (Pa)"),
    "front": ("fronts", 1.0, "surge front (m)"),
}
"""Probe kind -> (figure name, factor from the log's SI unit, y label)."""
MOTION_PANELS: list[Panel] = [
    ("displacement (mm)", [("tank_x_m", 1e3, "x (sway)"), ("tank_y_m", 1e3, "y (heave)")]),
    ("roll (deg)", [("tank_theta_rad", 180 / np.pi, "theta (roll, counter-clockwise +)")]),
]


def plot_histories(probes: pa.Table, title: str, out_dir: Path) -> list[Path]:
    """Write `<figure name>.png` for each kind of probe in the log (`loads.png`: the load probes'
    force and moment on the tank), and `motion.png` unless the tank is at rest (a displacement panel
    and a roll panel, each only if it moves); returns the files."""
    described = json.loads(probes.schema.metadata[b"probes"])
    figures: dict[str, list[Panel]] = {}
    for kind, (name, factor, ylabel) in GROUPS.items():
        lines = [(c, factor, _label(c, d)) for c, d in described.items() if d.get("kind") == kind]
        if lines:
            figures[name] = [(ylabel, lines)]
    loads = [d["name"] for c, d in described.items() if d.get("kind") == "load" and c == f"{d['name']}_fx_n_per_m"]
    if loads:
        figures["loads"] = [
            ("force on the tank, tank frame (N/m)",
             [(f"{n}_{axis}_n_per_m", 1.0, f"{n} {axis[1]}") for n in loads for axis in ("fx", "fy")]),
            ("moment on the tank (N m/m)", [(f"{n}_mz_nm_per_m", 1.0, _moment_label(n, described)) for n in loads]),
        ]  # fmt: skip
    moving = [(ylabel, lines) for ylabel, lines in MOTION_PANELS if _moves(probes, lines)]
    if moving:
        figures["motion"] = moving
    return [_plot(probes, panels, title, out_dir / f"{name}.png") for name, panels in figures.items()]


def _label(name: str, description: dict[str, object]) -> str:
    """The probe's name, its interface and where it is, e.g. `FS (free_surface, x = 0.1 m)`."""
    details = [str(description["interface"])] if "interface" in description else []
    details += [f"{axis[0]} = {description[axis]:g} m" for axis in ("x_m", "y_m") if axis in description]
    return f"{name} ({', '.join(details)})" if details else name


def _moment_label(name: str, described: dict[str, dict[str, object]]) -> str:
    """A load probe's moment line, e.g. `L (about 0.2, 0.1 m)`."""
    about = described[f"{name}_mz_nm_per_m"].get("about_m") or []
    return f"{name} (about {', '.join(f'{v:g}' for v in about)} m)" if about else name


def _moves(probes: pa.Table, lines: list[Line]) -> bool:
    """Whether a line's column is in the log (a log older than tank motion has none) and not all zero."""
    return any(c in probes.column_names and np.any(probes.column(c).to_numpy() != 0) for c, _, _ in lines)


def _plot(probes: pa.Table, panels: list[Panel], title: str, path: Path) -> Path:
    """One figure: the panels stacked over a shared time axis, the title on top."""
    t_s = probes.column("t_s").to_numpy()
    figure = new_figure(8, 0.5 + 3.5 * len(panels))
    for k, (ylabel, lines) in enumerate(panels):
        axes = figure.add_subplot(len(panels), 1, k + 1)
        for column, factor, label in lines:
            values = probes.column(column)
            sampled = ~values.is_null().to_numpy()  # null: the probe was not due at that row
            axes.plot(t_s[sampled], factor * values.to_numpy()[sampled], label=label)
        axes.set(xlabel="t (s)", ylabel=ylabel, title=title if k == 0 else "")
        axes.grid(True, alpha=0.3)
        axes.legend(loc="best", fontsize="small")
    return save(figure, path)
