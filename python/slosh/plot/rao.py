"""`slosh plot SWEEP_DIR`: the RAO curves of a sweep, amplitude per unit excitation against omega.

One panel per elevation or pressure probe, two per load probe (the force along the tank's x axis
and the moment); in each, one family per combination of the varied keys other than the
excitation frequency (for example one per excitation amplitude, the response being nonlinear):
the simulated points over the linear-theory line of `slosh.theory.modes`, the natural frequencies of
the odd modes (the ones sway and roll excite) marked where they fall in the plotted range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from ..analysis.analyze import ANALYSED_KINDS, rao_amplitude
from ..case import Case, ElevationProbe, LoadProbe, PressureProbe
from ..errors import OutputError
from ..run.loads import about_point
from ..sweep.dataset import natural_column, probe_columns
from ..sweep.store import point_case
from ..sweep.theory import THEORY_MODES, excitation, rao_curves
from .canvas import new_figure, save

FREQUENCY_KEYS = ("omega_rad_s", "frequency_hz")
"""Last parts of the dotted keys that vary the excitation frequency (the plot's abscissa)."""
THEORY_SAMPLES = 150
"""Frequencies at which the linear-theory line is evaluated."""
MARGIN = 0.1
"""The plotted frequency range extends this fraction of its width beyond the simulated points."""


@dataclass(frozen=True)
class RaoPanel:
    """One panel: its title, the unit of its response, the results column of the simulated amplitude
    and the key of its linear-theory curve (`slosh.sweep.theory.rao_curves`)."""

    title: str
    unit: str
    column: str
    curve: str


def rao_panels(case: Case) -> list[RaoPanel]:
    """The panels of a sweep's case, in probe order."""
    panels = []
    for probe in case.probes:
        if isinstance(probe, (ElevationProbe, PressureProbe)):
            unit = ANALYSED_KINDS[probe.kind]
            where = f"{probe.interface}, " if isinstance(probe, ElevationProbe) else ""
            title = f"{probe.name} ({where}x = {probe.x_m:g} m)"
            panels.append(RaoPanel(title, unit, probe_columns(probe.name, unit)["amplitude"], probe.name))
        elif isinstance(probe, LoadProbe):
            about = ", ".join(f"{v:g}" for v in about_point(probe, case))
            for what, column, unit, curve in (
                ("force along x", "fx_n_per_m", "N/m", "force_x_n_per_m"),
                (f"moment about ({about}) m", "mz_nm_per_m", "N m/m", "moment_nm_per_m"),
            ):
                amplitude = probe_columns(f"{probe.name}_{column}", unit)["amplitude"]
                panels.append(RaoPanel(f"{probe.name} {what}", unit, amplitude, f"{probe.name}_{curve}"))
    return panels


def plot_rao(results: pa.Table, record: dict[str, Any], title: str, out_dir: Path) -> list[Path]:
    """Write `rao.png` into `out_dir` from a sweep's results table and sweep.json; returns the file.
    A probe whose panel would be empty (no completed point read a first harmonic there, and linear
    theory gives it no curve) has no panel."""
    rows = results.to_pylist()
    cases = [point_case(record, {a["key"]: row[a["key"]] for a in record["vary"]}) for row in rows]
    component = excitation(cases[0])
    if component is None or not rao_panels(cases[0]):
        raise OutputError(
            "the sweep's case has no sway or roll excitation, or no elevation, pressure or load probe: no RAO"
        )
    families = _families(record, rows, cases)
    theories = {label: _family_theory(members) for label, members in families.items()}
    panels: dict[RaoPanel, dict[str, FamilyLines]] = {}
    for panel in rao_panels(cases[0]):
        lines = {label: _family_lines(panel, members, theories[label][1]) for label, members in families.items()}
        if any(curve is not None or simulated for curve, simulated in lines.values()):
            panels[panel] = lines
    if not panels:
        raise OutputError(
            "no completed point of the sweep has a first harmonic at any probe, and linear theory gives no "
            "curve for the case: no RAO to draw"
        )
    columns = 2 if len(panels) > 1 else 1
    panel_rows = math.ceil(len(panels) / columns)
    figure = new_figure(6.5 * columns, 0.6 + 3.6 * panel_rows)
    excitation_unit = rao_amplitude(component)[1]
    for k, (panel, lines) in enumerate(panels.items()):
        axes = figure.add_subplot(panel_rows, columns, k + 1)
        for k_family, (label, members) in enumerate(families.items()):
            colour = f"C{k_family % 10}"  # matplotlib's colour cycle
            _draw_family(axes, label, lines[label], members[0][0], theories[label][0], colour)
        axes.set(
            xlabel="omega (rad/s)",
            ylabel=f"amplitude per unit excitation ({panel.unit}/{excitation_unit})",
            title=panel.title,
            yscale="log",
        )
        axes.grid(True, alpha=0.3, which="both")
        axes.legend(loc="best", fontsize="small")
    figure.suptitle(title)
    return [save(figure, out_dir / "rao.png")]


Member = tuple[dict[str, Any], Case]
"""A point of a family: its results row and its case."""


def _families(record: dict[str, Any], rows: list[dict[str, Any]], cases: list[Case]) -> dict[str, list[Member]]:
    """The points grouped by the varied keys other than the frequency, labelled by their values."""
    others = [a["key"] for a in record["vary"] if a["key"].rsplit(".", 1)[-1] not in FREQUENCY_KEYS]
    families: dict[str, list[Member]] = {}
    for row, case in zip(rows, cases, strict=True):
        label = ", ".join(f"{key} = {row[key]}" for key in others) or "sweep"
        families.setdefault(label, []).append((row, case))
    return families


FamilyTheory = tuple[np.ndarray, dict[str, np.ndarray]]
"""A family's frequency grid and the linear-theory RAO of every probe on it."""


def _family_theory(members: list[Member]) -> FamilyTheory:
    """The frequency grid spanning the family's points with a margin, and the theory on it."""
    omegas = np.array([excitation(case).omega for _, case in members])
    width = max(omegas.max() - omegas.min(), 0.5 * omegas.mean())
    grid = np.linspace(max(omegas.min() - MARGIN * width, 1e-3), omegas.max() + MARGIN * width, THEORY_SAMPLES)
    return grid, rao_curves(members[0][1], grid)


FamilyLines = tuple[np.ndarray | None, list[tuple[float, float]]]
"""A family's lines in a panel: its linear-theory curve (None without one) and its simulated
points (omega, amplitude per unit excitation)."""


def _family_lines(panel: RaoPanel, members: list[Member], curves: dict[str, np.ndarray]) -> FamilyLines:
    """The family's theory curve and simulated points in `panel`, of the values a log axis can show
    (positive and finite)."""
    curve = curves.get(panel.curve)
    if curve is not None and not np.any(np.isfinite(curve) & (curve > 0)):
        curve = None
    simulated = []
    for row, case in members:
        component = excitation(case)
        value = row.get(panel.column)
        if row["status"] == "completed" and value is not None:
            ratio = value / rao_amplitude(component)[0]
            if math.isfinite(ratio) and ratio > 0:
                simulated.append((component.omega, ratio))
    return curve, simulated


def _draw_family(axes: Any, label: str, lines: FamilyLines, row: dict[str, Any], grid: np.ndarray, colour: str) -> None:
    """The family's simulated points, its linear-theory line over `grid` and the natural frequencies
    (from its results `row`) within the grid."""
    curve, simulated = lines
    if curve is not None:
        axes.plot(grid, curve, color=colour, label=f"linear theory ({label})")
    if simulated:
        axes.plot(*zip(*simulated, strict=True), "o", color=colour, label=f"simulated ({label})")
    low, high = grid[0], grid[-1]
    for n in range(1, THEORY_MODES + 1, 2):
        b = 0
        while row.get(natural_column(n, b)) is not None:
            omega = row[natural_column(n, b)]
            if low <= omega <= high:
                axes.axvline(omega, color=colour, linestyle=":", alpha=0.6)
                axes.annotate(f"n={n} b={b}", (omega, 1), xycoords=("data", "axes fraction"), fontsize="x-small",
                              rotation=90, va="top", ha="right", color=colour)  # fmt: skip
            b += 1
