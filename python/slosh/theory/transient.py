"""Linear response of the layers from rest to the case's ramped sway and roll: a time history.

`slosh.theory.modes` gives the steady response to one harmonic; a run starts from rest behind a ramp,
and near an internal resonance its elevations beat for minutes before any steady state (the seed's
roll case still grows at 90 s). This is the same linear theory (docs/theory.md sections 2.4
and 2.6) in the time domain. For each odd mode n (k = n pi / L) and branch, with the
M-orthonormal eigenvectors v of `modes.eigen`, the modal coordinate q obeys

    q'' + 2 zeta omega q' + omega^2 q = v^T F(t),
    F_i(t) = delta_rho_i a_i(t) - 2 theta''(t) / k * pumping_i,
    a_i(t) = -x_T''(t) + theta''(t) (z_i - z_R) - g theta(t),

the time-domain form of `modes.steady_elevation`'s forcing (x_T the sway, theta the roll about an
axis at height z_R, z_i the rest height of interface i), x_T and theta those the core moves the
tank by: harmonic sway and roll, a motion table's x_m and theta_rad, the ramp. The elevations at x are then

    zeta(x, t) = a(t) / g (x - L/2) + sum_n e_n cos(k x) [v q(t) - a(t) / g],

the tilt-like part summed in closed form as in `modes`. The oscillators start at rest; the drive
is sampled STEPS_PER_PERIOD times per period of the fastest mode kept and taken as linear between
samples, and each oscillator's response to that is exact (`modal_response`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..case import Case, Heave, Table
from ..errors import CaseError
from ..scene.motion import motion_plan
from .modes import Stack, eigen, loads_of_accelerations, stack, wall_series

TRANSIENT_MODES = 31
"""Highest odd mode integrated: at the walls the series of the dynamic part converges like n^-3, so
the modes above 31 add well under 0.1% of the response and would only shorten the step."""

STEPS_PER_PERIOD = 80
"""Samples per period of the fastest mode kept: the drive and the histories are linear between
samples, within (omega h)^2 / 8 of a sinusoid at omega for a step h, so within 0.08% at the fastest
mode's frequency (a mode that adds little, see TRANSIENT_MODES) and (omega / omega_max)^2 times
that at a slower drive's. The elevations and loads of cases/three_layer_sway.yaml and
two_layer_xue.yaml over 80 s are then within 4e-5 of their maximum from those at 320 samples (at
40, within 2e-4)."""


class Forcing:
    """The case's sway x_T(t) and roll theta(t), ramp and table included, exactly as the core moves
    the tank (`_core.tank_kinematics_history`), and the roll axis height z_R."""

    def __init__(self, case: Case) -> None:
        heaves = [c for c in case.motion if isinstance(c, Heave) or (isinstance(c, Table) and "y_m" in c.columns)]
        if heaves:
            raise CaseError(case.source, [("motion", "the linear transient takes sway and roll only, not heave")])
        self.plan = motion_plan(case)
        self.center_z_m = self.plan.center_m[1] if self.plan is not None else 0.0

    def __call__(self, t: np.ndarray) -> dict[str, np.ndarray]:
        """x_T'' (m/s^2), theta and theta'' (rad, rad/s^2) at the times t."""
        if self.plan is None:
            return {name: np.zeros_like(t) for name in ("sway_acc", "roll", "roll_acc")}
        from .. import _core

        plan = self.plan
        times = np.ascontiguousarray(t, dtype=np.float64)
        k = _core.tank_kinematics_history(times, plan.harmonics, plan.center_m, plan.ramp_s, plan.table)
        return {"sway_acc": k["ax_m_s2"], "roll": k["theta_rad"], "roll_acc": k["alpha_rad_s2"]}


def transient_elevation(case: Case, x_m: float, t_s: np.ndarray, damping: float) -> dict[str, np.ndarray]:
    """Elevation history (m) of every interface at x (tank frame) at the times `t_s` (from 0,
    increasing), keyed by interface name as in `modes.stack`, for the case's motion from rest,
    every mode with the damping ratio `damping`."""
    history = _modal_history(case, float(t_s[-1]), damping)
    s, grid, accel, q = history.stack, history.grid, history.accel, history.q
    static = accel / s.gravity_m_s2
    zeta = static * (x_m - s.length_m / 2)
    start = 0
    for n, (w, v, _) in zip(history.wave_numbers, history.modal, strict=True):
        k = n * math.pi / s.length_m
        dynamic = q[:, start : start + w.size] @ v.T
        zeta += wall_series(n, s.length_m) * math.cos(k * x_m) * (dynamic - static)
        start += w.size
    return {name: np.interp(t_s, grid, zeta[:, i]) for i, name in enumerate(s.names)}


def transient_loads(case: Case, t_s: np.ndarray, damping: float, about_m: tuple[float, float]) -> dict[str, np.ndarray]:
    """Histories at the times `t_s` of the liquid's horizontal force on the tank per unit width
    (`force_x_n_per_m`, along the tank's x axis) and its moment about `about_m` (`moment_nm_per_m`,
    counter-clockwise positive), for the case's motion from rest: the wall pressure of docs/theory.md
    2.10 (`modes.loads_of_accelerations`) with the waves' accelerations v q'' from the modal
    equations, q'' = load - 2 zeta omega q' - omega^2 q."""
    history = _modal_history(case, float(t_s[-1]), damping)
    s, at = history.stack, history.forcing_at
    omega = np.concatenate([w for w, _, _ in history.modal])
    q_acc = history.load - 2 * damping * omega * history.u - omega**2 * history.q
    waves, start = [], 0
    for n, (w, v, _) in zip(history.wave_numbers, history.modal, strict=True):
        waves.append((n, q_acc[:, start : start + w.size] @ v.T))
        start += w.size
    center = history.center_m
    force, moment = loads_of_accelerations(s, about_m, center, waves, at["sway_acc"], at["roll"], at["roll_acc"])
    return {
        "force_x_n_per_m": np.interp(t_s, history.grid, force),
        "moment_nm_per_m": np.interp(t_s, history.grid, moment),
    }


@dataclass(frozen=True)
class _History:
    """The modal coordinates from rest on the steps' ends, with what they were driven by."""

    stack: Stack
    wave_numbers: range
    modal: list[tuple[np.ndarray, np.ndarray, np.ndarray]]
    center_m: tuple[float, float]  # the roll axis
    grid: np.ndarray  # the steps' ends, s
    forcing_at: dict[str, np.ndarray]  # the drive on the grid
    accel: np.ndarray  # a_i(t) on the grid, (times, interfaces)
    load: np.ndarray  # each oscillator's load on the grid
    q: np.ndarray
    u: np.ndarray  # q'


def _modal_history(case: Case, end_s: float, damping: float) -> _History:
    """The modal equations integrated from rest to `end_s` for the case's motion."""
    s = stack(case)
    forcing = Forcing(case)
    wave_numbers = range(1, TRANSIENT_MODES + 1, 2)
    modal = [_modal(s, n) for n in wave_numbers]
    omega = np.concatenate([w for w, _, _ in modal])
    # load(t) = B a(t) + b theta''(t) for every oscillator: B = v^T diag(delta_rho), b = v^T pumping.
    delta_rho = np.diff(s.density_kg_m3, prepend=0.0)
    b_accel = np.vstack([v.T * delta_rho for _, v, _ in modal])
    b_roll = np.concatenate([v.T @ p for _, v, p in modal])
    steps = max(1, math.ceil(end_s * omega.max() * STEPS_PER_PERIOD / (2 * math.pi)))
    grid = np.linspace(0.0, end_s, steps + 1)
    at = forcing(grid)
    accel = _interface_acceleration(s, at, forcing.center_z_m)
    load = accel @ b_accel.T + at["roll_acc"][:, None] * b_roll
    q, u = modal_response(omega, damping, load, grid)
    center = forcing.plan.center_m if forcing.plan is not None else (s.length_m / 2, 0.0)
    return _History(s, wave_numbers, modal, center, grid, at, accel, load, q, u)


def _interface_acceleration(s: Stack, at: dict[str, np.ndarray], center_z_m: float) -> np.ndarray:
    """a_i(t) of every interface, shape (times, interfaces)."""
    z = s.heights_m
    return -at["sway_acc"][:, None] + at["roll_acc"][:, None] * (z - center_z_m) - s.gravity_m_s2 * at["roll"][:, None]


def _modal(s: Stack, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """omega, the M-orthonormal eigenvectors (columns) and the roll's pumping vector
    -2 / k * pumping of wave number n (as in `modes.steady_elevation`)."""
    k = n * math.pi / s.length_m
    half = np.tanh(k * s.depth_m / 2) * s.density_kg_m3
    pumping = half + np.concatenate(([0.0], half[:-1]))
    omega2, v = eigen(s, k)
    return np.sqrt(omega2), v, -2 / k * pumping


def modal_response(omega: np.ndarray, damping: float, load: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """q and q' at the times `t` (uniform, from 0) of the oscillators q'' + 2 zeta omega q' + omega^2 q = load
    from rest, `load` (times, oscillators) linear between its samples: the exact solution for that
    load (`scipy.signal.lsim`, which steps by the matrix exponential), of the state (q, q')."""
    from scipy import signal  # here, not above: importing scipy would more than double every command's start-up

    count = omega.size
    zero, one = np.zeros((count, count)), np.eye(count)
    a = np.block([[zero, one], [-np.diag(omega**2), -np.diag(2 * damping * omega)]])
    b = np.vstack([zero, one])
    _, _, state = signal.lsim((a, b, np.eye(2 * count), np.zeros((2 * count, count))), load, t)
    return state[:, :count], state[:, count:]
