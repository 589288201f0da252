"""Load probes: the liquid's force on the tank per unit width and its moment, from the core's
per-particle wall forces (`slosh._core.Simulation.wall_forces`, docs/loads.md)."""

from __future__ import annotations

import math

import numpy as np

from ..case import Case, LoadProbe, Roll, Table
from ..kinds import FLUID

LOAD_METHOD = (
    "the liquid's force on the tank per unit width, summed over the wall particles: on each face of "
    "a wall particle's cell that borders the inside, the last pressure solve's pressure of the particle "
    "carried half a spacing to the face along the hydrostatic gradient rho f, times the spacing (dry "
    "wall particles carry none), plus the reaction of each wall neighbour's term of the viscous "
    "acceleration, eq. (16); fx, fy in the tank frame, and with _earth rotated by the tank's angle into "
    "the earth frame; mz about about_m (counter-clockwise positive; the same in both frames); NaN at "
    "t = 0, before the first pressure solve"
)

FIXED_PARTS = ("left", "right", "bottom", "roof")


def about_point(probe: LoadProbe, case: Case) -> tuple[float, float]:
    """The probe's moment centre, m: `about_m`, else a rolling motion's centre, else the tank's centre."""
    if probe.about_m is not None:
        return (float(probe.about_m[0]), float(probe.about_m[1]))
    for component in case.motion:
        if isinstance(component, Roll) or (isinstance(component, Table) and component.rolls):
            assert component.center_m is not None
            return (float(component.center_m[0]), float(component.center_m[1]))
    return (case.tank.length_m / 2, case.tank.height_m / 2)


def part_names(probe: LoadProbe, case: Case) -> list[str]:
    """The parts the probe splits its force over, `baffles` expanded to baffle0, baffle1, ..."""
    names: list[str] = []
    for part in probe.parts:
        names.extend([f"baffle{k}" for k in range(len(case.tank.baffles))] if part == "baffles" else [part])
    return names


def wall_parts(position: np.ndarray, kind: np.ndarray, case: Case) -> np.ndarray:
    """Each particle's part of the tank: an index into FIXED_PARTS + baffle0, baffle1, ...; -1 for
    fluid. A baffle holds the wall particles inside its plate above the bottom; every other wall
    particle belongs to the side it lies farthest outside of (a corner to either)."""
    length, height = case.tank.length_m, case.tank.height_m
    x, y = position[:, 0], position[:, 1]
    outside = np.stack([-x, x - length, -y, y - height])
    part = np.argmax(outside, axis=0)
    for k, baffle in enumerate(case.tank.baffles):
        inside = (np.abs(x - baffle.x_m) < baffle.thickness_m / 2) & (y > 0) & (y < baffle.height_m)
        part[inside] = len(FIXED_PARTS) + k
    return np.where(kind == FLUID, -1, part)


def load_columns(probe: LoadProbe, case: Case) -> list[tuple[str, str]]:
    """The probe's columns and their units, in the order `LoadReader.read` gives them: fx, fy, mz in
    the tank frame, the same with _earth, then each part's fx, fy, mz."""
    n = probe.name
    totals = [f"{n}_fx_n_per_m", f"{n}_fy_n_per_m", f"{n}_mz_nm_per_m"]
    quantities = ("fx_n_per_m", "fy_n_per_m", "mz_nm_per_m")
    shares = [f"{n}_{part}_{c}" for part in part_names(probe, case) for c in quantities]
    names = totals + [f"{c}_earth" for c in totals] + shares
    return [(name, "N m/m" if "_mz_" in name else "N/m") for name in names]


class LoadReader:
    """The columns of one load probe from the wall forces of a state."""

    def __init__(self, probe: LoadProbe, case: Case, parts: np.ndarray):
        self.probe = probe
        self._columns = load_columns(probe, case)
        self.about = np.array(about_point(probe, case))
        self.parts = part_names(probe, case)
        names = [*FIXED_PARTS, *(f"baffle{k}" for k in range(len(case.tank.baffles)))]
        self._masks = [parts == names.index(part) for part in self.parts]

    @property
    def names(self) -> list[str]:
        """Column names, in the order `read` gives them."""
        return [name for name, _ in self._columns]

    @property
    def units(self) -> list[str]:
        """Each column's unit: N/m for a force, N m/m for a moment."""
        return [unit for _, unit in self._columns]

    def read(self, position: np.ndarray, force: np.ndarray, theta_rad: float) -> list[float]:
        """The probe's readings from the particles' `position` and `force` (tank frame)."""

        def total(mask: np.ndarray | slice) -> list[float]:
            f, r = force[mask], position[mask] - self.about
            fx, fy = float(f[:, 0].sum()), float(f[:, 1].sum())
            return [fx, fy, float(np.sum(r[:, 0] * f[:, 1] - r[:, 1] * f[:, 0]))]

        fx, fy, mz = total(slice(None))
        c, s = math.cos(theta_rad), math.sin(theta_rad)
        shares = [value for mask in self._masks for value in total(mask)]
        return [fx, fy, mz, c * fx - s * fy, s * fx + c * fy, mz, *shares]
