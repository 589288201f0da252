"""Probes read from the particle field, in the tank frame.

Each probe is a pure function of particle arrays (positions in m, pressures in Pa), so
it can be checked on synthetic fields; `ProbeSet` evaluates the probes of a case.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .case import ElevationProbe, FrontProbe, PressureProbe, Probe
from .kinds import FLUID, WALL

SURFACE_GAP_BINS = 2
"""Empty bins above a filled one that make it a surface: one missing particle is not a surface."""

ELEVATION_METHOD = (
    "fluid particles with |x - x_m| < spacing are binned along y in bins one spacing tall "
    f"from the floor; a filled bin followed by at least {SURFACE_GAP_BINS} empty bins (or by "
    "the top of the particles) is a surface, at the highest particle of the bin plus half a "
    "spacing; the surface nearest the rest height is reported, minus the rest height; a dry "
    "strip reads a surface at the floor (0 m). The rest height is the lowest surface of the "
    "initial particles."
)
PRESSURE_METHOD = (
    "gauge pressure: average of fluid and wall particle pressures within radius_m of "
    "(x_m, y_m), weighted by 1 - r / radius_m; NaN when no such particle"
)
FRONT_METHOD = (
    "leading edge on the floor: largest x of fluid particles with y < 2 spacings, plus half "
    "a spacing (a particle stands for a square one spacing wide); NaN when none"
)


def surface_heights(y: np.ndarray, spacing_m: float) -> np.ndarray:
    """Heights (m) of every surface in a strip whose fluid particles sit at heights `y` (see ELEVATION_METHOD)."""
    if y.size == 0:
        return np.zeros(1)
    bins = np.maximum(np.floor(y / spacing_m), 0).astype(np.int64)
    filled = np.bincount(bins, minlength=bins.max() + 1 + SURFACE_GAP_BINS) > 0
    above_empty = np.ones(filled.size, dtype=bool)
    for shift in range(1, SURFACE_GAP_BINS + 1):
        above_empty[:-shift] &= ~filled[shift:]
    tops = np.flatnonzero(filled & above_empty)
    highest = np.full(filled.size, -np.inf)
    np.maximum.at(highest, bins, y)
    return highest[tops] + spacing_m / 2


def surface_height(position: np.ndarray, kind: np.ndarray, x_m: float, spacing_m: float, near_m: float) -> float:
    """Height (m) of the free surface on the vertical line x = x_m nearest the height `near_m`."""
    strip = (kind == FLUID) & (np.abs(position[:, 0] - x_m) < spacing_m)
    heights = surface_heights(position[strip, 1], spacing_m)
    return float(heights[np.argmin(np.abs(heights - near_m))])


def probe_pressure(
    position: np.ndarray, kind: np.ndarray, pressure: np.ndarray, x_m: float, y_m: float, radius_m: float
) -> float:
    """Weighted mean gauge pressure (Pa) of fluid and wall particles within `radius_m` of (x_m, y_m)."""
    r = np.hypot(position[:, 0] - x_m, position[:, 1] - y_m)
    near = ((kind == FLUID) | (kind == WALL)) & (r < radius_m)
    if not near.any():
        return math.nan
    weight = 1.0 - r[near] / radius_m
    return float(np.sum(weight * pressure[near]) / np.sum(weight))


def front_position(position: np.ndarray, kind: np.ndarray, spacing_m: float) -> float:
    """Leading edge (m) of the fluid on the floor, see FRONT_METHOD."""
    on_floor = (kind == FLUID) & (position[:, 1] < 2 * spacing_m)
    if not on_floor.any():
        return math.nan
    return float(position[on_floor, 0].max() + spacing_m / 2)


@dataclass(frozen=True)
class ProbeColumn:
    """One output column: its name, unit and how it is measured."""

    name: str
    unit: str
    description: dict[str, object]


class ProbeSet:
    """The probes of a case, with rest heights taken from the initial particles."""

    def __init__(self, probes: list[Probe], spacing_m: float, position: np.ndarray, kind: np.ndarray):
        self._probes = list(probes)
        self._spacing = spacing_m
        self._rest = [
            surface_height(position, kind, p.x_m, spacing_m, near_m=0.0) if isinstance(p, ElevationProbe) else 0.0
            for p in self._probes
        ]

    def radius(self, probe: PressureProbe) -> float:
        """Averaging radius of a pressure probe, m (default two spacings)."""
        return probe.radius_m if probe.radius_m is not None else 2 * self._spacing

    @property
    def columns(self) -> list[ProbeColumn]:
        """Name, unit and measurement description of each probe, in case order."""
        out = []
        for probe, rest in zip(self._probes, self._rest, strict=False):
            fields = probe.model_dump(mode="json")
            if isinstance(probe, ElevationProbe):
                out.append(ProbeColumn(probe.name, "m", fields | {"rest_height_m": rest, "method": ELEVATION_METHOD}))
            elif isinstance(probe, PressureProbe):
                fields["radius_m"] = self.radius(probe)
                out.append(ProbeColumn(probe.name, "Pa", fields | {"method": PRESSURE_METHOD}))
            else:
                out.append(ProbeColumn(probe.name, "m", fields | {"method": FRONT_METHOD}))
        return out

    def sample(self, position: np.ndarray, kind: np.ndarray, pressure: np.ndarray) -> list[float]:
        """Every probe's reading for one particle state, in case order."""
        values = []
        for probe, rest in zip(self._probes, self._rest, strict=False):
            if isinstance(probe, ElevationProbe):
                values.append(surface_height(position, kind, probe.x_m, self._spacing, near_m=rest) - rest)
            elif isinstance(probe, PressureProbe):
                values.append(probe_pressure(position, kind, pressure, probe.x_m, probe.y_m, self.radius(probe)))
            elif isinstance(probe, FrontProbe):
                values.append(front_position(position, kind, self._spacing))
        return values
