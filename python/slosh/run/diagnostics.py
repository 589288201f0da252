"""Diagnostics of a particle state against the scene it started from (pure NumPy).

`wrong_side` counts particles that crossed an interface of a layered scene: the measure of
phases mixing or penetrating (a particle moved across by more than two spacings).
"""

from __future__ import annotations

import math

import numpy as np

from ..case import Case
from ..kinds import ESCAPED, FLUID

WRONG_SIDE_SPACINGS = 2.0
"""How far past its interface (in spacings) a particle must be to count as on the wrong side."""

WRONG_SIDE_METHOD = (
    f"fluid particles of a phase lower than {WRONG_SIDE_SPACINGS:g} spacings below the rest height "
    f"of the interface under their layer, or higher than {WRONG_SIDE_SPACINGS:g} spacings above "
    "the one over it (tank frame; the floor and the free surface bound nothing; a phase in "
    "several layers may be in any of them); an interface given an initial wave widens the "
    "margin by its amplitude; layered scenes only"
)


def layer_bands(case: Case, phases: list[str]) -> list[list[tuple[float, float]]] | None:
    """Per phase, the height bands (m) its particles may occupy; None for a scene with blocks.

    A band is a run of layers of one fluid widened past each interface by WRONG_SIDE_SPACINGS
    spacings plus the amplitude of the interface's initial wave; the bottom run reaches down
    and the top run up without bound.
    """
    if case.blocks or not case.layers:
        return None
    margin = WRONG_SIDE_SPACINGS * case.resolution.spacing_m
    runs: list[list] = []  # [fluid, bottom, top, wave below, wave above] of consecutive layers of one fluid
    bottom, below = 0.0, 0.0
    for layer in case.layers:
        wave = abs(layer.wave.amplitude_m) if layer.wave is not None else 0.0
        if runs and runs[-1][0] == layer.fluid:
            runs[-1][2] += layer.depth_m
            runs[-1][4] = wave
        else:
            runs.append([layer.fluid, bottom, bottom + layer.depth_m, below, wave])
        bottom, below = bottom + layer.depth_m, wave
    bands: list[list[tuple[float, float]]] = [[] for _ in phases]
    for k, (fluid, low, high, wave_low, wave_high) in enumerate(runs):
        lower = -math.inf if k == 0 else low - margin - wave_low
        upper = math.inf if k == len(runs) - 1 else high + margin + wave_high
        bands[phases.index(fluid)].append((lower, upper))
    return bands


def wrong_side(
    position: np.ndarray, kind: np.ndarray, phase: np.ndarray, bands: list[list[tuple[float, float]]]
) -> list[int]:
    """Per phase, the number of fluid particles outside every band of their phase (see WRONG_SIDE_METHOD)."""
    y = position[:, 1]
    counts = []
    for p, phase_bands in enumerate(bands):
        mine = (kind == FLUID) & (phase == p)
        inside = np.zeros(len(y), dtype=bool)
        for low, high in phase_bands:
            inside |= (y >= low) & (y <= high)
        counts.append(int(np.sum(mine & ~inside)))
    return counts


HEALTH_UNITS = {
    "cg_iterations_mean": "1",
    "cg_iterations_max": "1",
    "outside_tank": "particles",
    "number_density_drift": "1",
}
HEALTH_MEANING = {
    "cg_iterations_mean": "mean pressure-solve iterations over the steps since the last sample",
    "cg_iterations_max": "largest pressure-solve iteration count over those steps",
    "outside_tank": "fluid particles past the tank's inner walls (tank frame)",
    "number_density_drift": "mean number density of the fluid over its mean at rest, minus 1: the volume error",
    "wrong_side": WRONG_SIDE_METHOD,
    "escaped": "fluid particles of the phase that left the tank and were removed from the flow since the start "
    "(solver.escaped: remove)",
}


def accumulate_solves(since: dict[str, float], info: dict[str, float]) -> None:
    """Fold one advance's pressure-solve figures (`steps`, `cg_iterations_mean`, `cg_iterations_max`)
    into `since`, those of the advances since the last diagnostics sample; the mean weighted by steps."""
    before, steps = since.get("steps", 0), info["steps"]
    if before + steps == 0:
        return
    mean = (since.get("cg_iterations_mean", 0.0) * before + info["cg_iterations_mean"] * steps) / (before + steps)
    since["steps"] = before + steps
    since["cg_iterations_mean"] = mean
    since["cg_iterations_max"] = max(since.get("cg_iterations_max", 0), info["cg_iterations_max"])


def escaped_by_phase(kind: np.ndarray, phase: np.ndarray, phases: int) -> list[int]:
    """Per phase of `phases`, the fluid particles removed from the flow (kind ESCAPED)."""
    removed = kind == ESCAPED
    return [int(np.sum(removed & (phase == p))) for p in range(phases)]


def health_names(phases: list[str], layered: bool, removes_escaped: bool = False) -> list[str]:
    """Column names of the diagnostics log: the solver figures, then `wrong_side_<phase>` if layered,
    then `escaped_<phase>` where escaping particles are removed (solver.escaped: remove)."""
    wrong = [f"wrong_side_{p}" for p in phases] if layered else []
    return [*HEALTH_UNITS, *wrong, *([f"escaped_{p}" for p in phases] if removes_escaped else [])]


def health(
    position: np.ndarray,
    kind: np.ndarray,
    phase: np.ndarray,
    number_density: np.ndarray,
    n_rest: float,
    tank_m: tuple[float, float],
    bands: list[list[tuple[float, float]]] | None,
    solves: dict[str, float],
    escaped_phases: int = 0,
) -> list[float]:
    """One diagnostics sample in the order of `health_names`; `solves` holds the CG figures since the last
    sample (see `accumulate_solves`); `escaped_phases`, where escaping particles are removed, the
    number of phases to count them for (0 otherwise)."""
    fluid = kind == FLUID
    x, y = position[fluid, 0], position[fluid, 1]
    outside = np.sum((x < 0) | (x > tank_m[0]) | (y < 0) | (y > tank_m[1]))
    drift = float(np.mean(number_density[fluid]) / n_rest - 1.0) if np.any(fluid) else 0.0
    values = [
        float(solves.get("cg_iterations_mean", 0.0)),
        float(solves.get("cg_iterations_max", 0)),
        float(outside),
        drift,
    ]
    if bands is not None:
        values += [float(c) for c in wrong_side(position, kind, phase, bands)]
    values += [float(n) for n in escaped_by_phase(kind, phase, escaped_phases)]
    return values


DRIFT_WARNING = 0.01
"""The volume drift of a phase beyond which a run warns at its end: 1%."""


class PhaseDrift:
    """Each phase's number-density and volume drift against its state at the start: the median number
    density of its fluid particles over the initial median, minus 1, and the volume it stands for
    (n0 / n - 1); the last value and the largest magnitude seen (since the start, or the resume). The
    median, not the mean: a free surface that grows (a dam break spreading) lowers the mean number
    density of a liquid whose volume has not changed, by 4% in the dam break of cases/, where the
    median's final drift is 0.0% (its largest, -2.0%, the impact's transient compression)."""

    def __init__(self, phases: list[str], kind: np.ndarray, phase: np.ndarray, number_density: np.ndarray):
        self._phases = phases
        self._members = [(kind == FLUID) & (phase == k) for k in range(len(phases))]
        self._rest = [float(np.median(number_density[m])) if np.any(m) else math.nan for m in self._members]
        self._last = [0.0] * len(phases)
        self._largest = [0.0] * len(phases)

    def update(self, number_density: np.ndarray, kind: np.ndarray) -> None:
        """Takes the drift of the present `number_density`, over the particles still in the flow
        (those removed, of `kind` ESCAPED, left out)."""
        in_flow = kind != ESCAPED
        for k, (members, rest) in enumerate(zip(self._members, self._rest, strict=True)):
            present = members & in_flow
            if np.any(present):
                self._last[k] = float(np.median(number_density[present]) / rest - 1.0)
                self._largest[k] = max(self._largest[k], self._last[k], key=abs)

    def summary(self) -> dict[str, dict[str, float]]:
        """run.json's `drift`: per phase the last `number_density` and `volume` drift, and the volume
        drift of the largest number-density drift seen, `largest_volume`."""
        return {
            name: {"number_density": last, "volume": 1 / (1 + last) - 1, "largest_volume": 1 / (1 + largest) - 1}
            for name, last, largest in zip(self._phases, self._last, self._largest, strict=True)
        }

    def warnings(self) -> list[str]:
        """A line per phase whose volume has drifted beyond DRIFT_WARNING at the end."""
        return [
            f"warning: the {name} phase's volume has drifted by {100 * d['volume']:+.1f}% (at most "
            f"{100 * d['largest_volume']:+.1f}% on the way): the step or the spacing is too coarse for this flow"
            for name, d in self.summary().items()
            if abs(d["volume"]) > DRIFT_WARNING
        ]
