"""Laplace pressure: a square drop of one liquid inside another relaxes to a circle, and the
pressure jump across its interface is sigma / R in 2-D (Young-Laplace; docs/theory.md 3.3).

The drop, of side SIDE_M, relaxes to a circle of radius R = SIDE_M / sqrt(pi). Both liquids
have the density of water, so gravity only adds the hydrostatic background that keeps the gauge
pressure positive (the solve clips negative pressures). That background, rho g (y_c - y) about
the drop's centre y_c, is taken off every particle's pressure before the jump is read: it is
known exactly, and it is large, rho g = 9.8 Pa per mm against a jump of 4.4 Pa, so that reading
both sides at "the same height" instead (a level strip) leaves whatever offset the two samples'
mean heights happen to have, 0.1 mm giving 1 Pa. The jump is the mean pressure inside half the
radius less the mean in a ring 4 to 8 spacings outside the interface (past the r_s = 3.1 l0 band
of the surface force, eq. 20, on both sides), all round the drop, averaged over the snapshots of
the second half of the run, SNAPSHOT_S apart: a particle's pressure is noisy from step to step.

The free drop (`free_scene`) is the same square of liquid alone in the tank, without gravity,
its tension against air applied at the free surface (`physics.free_surface_tension`); the
jump is its inside pressure against the air's zero.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..case import Case, gravity_or_default
from ..kinds import FLUID
from ..scene import phase_names
from .spec import Check, Measurement, MeasurementError, Run, snapshots

SIGMA_N_M = 0.05
"""The pair's interfacial tension, N/m."""
DENSITY_KG_M3 = 1000.0
"""Density of both liquids, kg/m^3."""
SIDE_M = 0.02
TANK_M = (0.06, 0.07)
"""Tank length and height, m; the outer liquid fills 0.06 m, free surface above."""
DEPTH_M = 0.06
END_S = 1.0
"""The run, s. The square's corners round off within 0.1 s; the second half then holds 100
snapshots, whose mean scatters by about 3% of sigma / R (a snapshot's jump by a third)."""
SNAPSHOT_S = 0.005
"""Snapshot interval, s: about 35 steps at 20/side, so that snapshots sample the pressure noise apart."""


def radius_m() -> float:
    """The relaxed drop's radius, m."""
    return SIDE_M / math.sqrt(math.pi)


def _liquid(surface_tension_n_m: float) -> dict:
    return {"density_kg_m3": DENSITY_KG_M3, "viscosity_pa_s": 1.0e-3, "surface_tension_n_m": surface_tension_n_m}


def _drop(spacing_m: float, end_s: float) -> dict:
    """What both scenes share: the tank, the square drop of `inner` at mid-depth, the run."""
    length, height = TANK_M
    (x0, x1), (y0, y1) = ((c - SIDE_M / 2, c + SIDE_M / 2) for c in (length / 2, DEPTH_M / 2))
    return {
        "tank": {"length_m": length, "height_m": height},
        "blocks": [{"fluid": "inner", "x_m": [x0, x1], "y_m": [y0, y1]}],
        "resolution": {"spacing_m": spacing_m},
        "time": {"end_s": end_s, "snapshot_interval_s": SNAPSHOT_S},
    }


def scene(spacing_m: float, end_s: float) -> dict:
    """The drop in the outer liquid, whose free surface lies DEPTH_M up."""
    return {
        "name": "laplace drop",
        **_drop(spacing_m, end_s),
        "fluids": {"outer": _liquid(0.0), "inner": _liquid(0.0)},
        "interfacial_tension_n_m": {"outer/inner": SIGMA_N_M},
        "layers": [{"fluid": "outer", "depth_m": DEPTH_M}],
        "physics": {"surface_tension": "on"},
    }


def free_scene(spacing_m: float, end_s: float) -> dict:
    """The drop alone, without gravity, its tension against air SIGMA_N_M."""
    return {
        "name": "laplace free drop",
        **_drop(spacing_m, end_s),
        "fluids": {"inner": _liquid(SIGMA_N_M)},
        "physics": {"surface_tension": "on", "free_surface_tension": "on", "gravity_m_s2": 0.0},
    }


def pressure_jump(frame: dict[str, np.ndarray], spacing_m: float, inner_phase: int, gravity_m_s2: float) -> float:
    """Inside less outside pressure of the drop in one snapshot, Pa (see the module docstring);
    outside is the ring of outer liquid, or the air's zero where the drop is alone."""
    x = np.column_stack([frame["x_m"], frame["y_m"]])
    fluid = frame["kind"] == FLUID
    inner = fluid & (frame["phase"] == inner_phase)
    centre = x[inner].mean(axis=0)
    p = frame["p_pa"] - DENSITY_KG_M3 * gravity_m_s2 * (centre[1] - x[:, 1])
    r = np.hypot(*(x - centre).T)
    radius = radius_m()
    inside = inner & (r < 0.5 * radius)
    if not inside.any():
        raise MeasurementError("no particles inside the drop")
    if not (fluid & ~inner).any():
        return float(p[inside].mean())
    outside = fluid & ~inner & (r > radius + 4 * spacing_m) & (r < radius + 8 * spacing_m)
    if not outside.any():
        raise MeasurementError("no particles in the ring outside the drop")
    return float(p[inside].mean() - p[outside].mean())


def runs(quick: bool) -> list[Run]:
    across = (10, 12) if quick else (10, 15, 20)
    return [Run("laplace", SIDE_M / n, f"{n}/side", END_S) for n in across]


def measure(out_dir: Path, case: Case) -> Measurement:
    """The jump, averaged over the second half of the run, against sigma / R."""
    inner = phase_names(case).index("inner")
    frames = [f for f in snapshots(out_dir) if f["t_s"][0] >= case.time.end_s / 2 - 1e-9]
    gravity = gravity_or_default(case.physics.gravity_m_s2)
    jumps = [pressure_jump(f, case.resolution.spacing_m, inner, gravity) for f in frames]
    jump, theory = float(np.mean(jumps)), SIGMA_N_M / radius_m()
    detail = {"frames": len(jumps), "jump_std_pa": float(np.std(jumps))}
    return Measurement(jump, theory, jump / theory - 1, detail)


CHECK = Check(
    "laplace",
    "Laplace pressure",
    "pressure jump across the drop, Pa",
    "sigma / R",
    0.10,
    runs,
    lambda run: scene(run.spacing_m, run.end_s),
    measure,
)
