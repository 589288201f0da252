"""The tank's motion as the core takes it: harmonic components, a table, the roll centre, a ramp.

Every harmonic component is `amplitude sin(omega t + phase)`: sway and heave move the tank
by x(t) and y(t) (m), roll turns it by theta(t) (rad, counter-clockwise positive) about
`center_m`. A table adds x_m, y_m and theta_rad through natural cubic splines. A ramp
multiplies the whole motion by r(t) = (1 - cos(pi t / T)) / 2 for t < T. The core then
solves in the tank-fixed frame with gravity rotated into it and the translational, Euler,
centrifugal and Coriolis forces (`mps_core::motion::frame`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..case import Case, Heave, Ramp, Roll, Sway, Table

TANK_COLUMNS = {
    "tank_x_m": ("m", "horizontal displacement of the roll centre (of the tank when it does not roll)"),
    "tank_y_m": ("m", "vertical displacement of the roll centre (of the tank when it does not roll)"),
    "tank_theta_rad": ("rad", "roll angle of the tank, counter-clockwise positive"),
}
"""The probe-log columns of the tank's motion: name -> (unit, meaning)."""


@dataclass(frozen=True)
class TankPose:
    """Where the tank is at one instant: the displacement (m) of the roll centre `center_m` (tank
    frame, m) and the roll angle (rad, counter-clockwise positive), as in TANK_COLUMNS.

    The earth frame is the tank frame of the tank at rest: a point r of the tank frame is at
    c + D + R(theta) (r - c) there, the inverse of the map `mps_core::motion::frame` solves in.
    """

    x_m: float
    y_m: float
    theta_rad: float
    center_m: tuple[float, float]

    def to_earth(self, x_m: np.ndarray, y_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Earth-frame coordinates (m) of the tank-frame points (x_m, y_m)."""
        (cx, cy), s, c = self.center_m, math.sin(self.theta_rad), math.cos(self.theta_rad)
        dx, dy = x_m - cx, y_m - cy
        return cx + self.x_m + c * dx - s * dy, cy + self.y_m + s * dx + c * dy


@dataclass(frozen=True)
class MotionPlan:
    """The arguments of `slosh._core.Simulation.set_motion`, and the motion as a formula."""

    harmonics: list[tuple[str, float, float, float]]
    center_m: tuple[float, float]
    ramp_s: float
    table: dict[str, np.ndarray] | None
    formula: str

    def apply(self, sim: Any) -> None:
        """Set this motion on a core simulation."""
        sim.set_motion(self.harmonics, self.center_m, self.ramp_s, self.table)


def motion_plan(case: Case) -> MotionPlan | None:
    """The case's motion, or None for a tank at rest (the case validation checked it)."""
    if not case.motion:
        return None
    harmonics: list[tuple[str, float, float, float]] = []
    terms: dict[str, list[str]] = {"x": [], "y": [], "theta": []}
    table = None
    center = (0.0, 0.0)
    for component in case.motion:
        if isinstance(component, Table):
            table = component.columns
            if component.center_m is not None:
                center = tuple(component.center_m)
            for name, axis in (("x_m", "x"), ("y_m", "y"), ("theta_rad", "theta")):
                if name in table:
                    terms[axis].append(f"table {component.file}:{name}")
            continue
        if isinstance(component, Roll):
            amplitude = component.amplitude_in_rad
            center = tuple(component.center_m)
            axis = "theta"
        else:
            amplitude = component.amplitude_m
            axis = "x" if isinstance(component, Sway) else "y"
        harmonics.append((component.dof, amplitude, component.omega, component.phase_rad))
        terms[axis].append(f"{amplitude:.6g} sin({component.omega:.6g} t + {component.phase_rad:.6g})")
    ramp_s = ramp_duration(case)
    units = {"x": "m", "y": "m", "theta": "rad"}
    parts = [f"{axis}(t) = {' + '.join(t)} {units[axis]}" for axis, t in terms.items() if t]
    formula = "; ".join(parts)
    if terms["theta"]:
        formula += f"; roll about ({center[0]:g}, {center[1]:g}) m, counter-clockwise positive"
    if ramp_s > 0:
        formula += f"; all times r(t) = (1 - cos(pi t / {ramp_s:.6g})) / 2 for t < {ramp_s:.6g} s, then 1"
    return MotionPlan(harmonics, center, ramp_s, table, formula)


def ramp_duration(case: Case) -> float:
    """Length of the case's ramp, s (`ramp_length_s`)."""
    return ramp_length_s(case.ramp, case.motion)


def ramp_length_s(ramp: Ramp | None, motion: Sequence[Sway | Heave | Roll | Table]) -> float:
    """Length of a ramp, s: `duration_s`, or `periods` of the slowest harmonic component of `motion`; 0 for none."""
    if ramp is None:
        return 0.0
    if ramp.duration_s is not None:
        return ramp.duration_s
    slowest = min(c.omega for c in motion if isinstance(c, (Sway, Heave, Roll)))
    return ramp.periods * 2 * math.pi / slowest
