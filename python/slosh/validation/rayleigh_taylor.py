"""Rayleigh-Taylor instability: the early growth rate of a standing-wave perturbation against
Chandrasekhar's viscous linear theory (docs/theory.md 3.4).

The set-up of `cases/rayleigh_taylor.yaml` (its header gives every number's source): g = 1 m/s^2,
densities 1.0 and 1.8 kg/m^3 (Atwood number 0.2857), nu = 1/420 m^2/s, wavelength 1 m as the
tank's mode 2 (k = 2 pi rad/m), 0.5 m of each fluid, a 0.025 m perturbation, the time-step cap
lifted to 10 ms so the Courant limit sets it.

The interface's amplitude is its fundamental Fourier mode, a1 = (2 / L) integral of eta(x) cos(k x)
dx, read from the particles as (2 / L) l0^2 sum over light particles of cos(k x_i): the light
fluid fills 0 < y < h + eta(x), so the sum is the integral of (h + eta) cos(k x), and the h term
vanishes over whole wavelengths. The mode is free of the spike-bubble asymmetry at second order in
k a, and it uses every particle, not one line's staircase. A start from rest grows as
a(t) = a0 cosh(n t), so n comes from a least-squares fit of log a1 against log(a0 cosh(n t)) over
the linear window, from the start until k a1 first reaches KA_END.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..case import Case, gravity_or_default
from ..scene import phase_names
from .spec import Check, Measurement, MeasurementError, Run, snapshots

KA_END = 0.5
"""End of the linear window, k a. It cannot be 0.1: a wave the lattice holds is at least one spacing,
k a0 = 0.16 at 40 particles per wavelength. The fundamental's third-order correction is of relative
order (k a)^2 / 8, 3% at the end of the window and less in the fitted rate."""
MIN_WINDOW_S = 1.0
"""Shortest linear window worth fitting, s (about 1.2 e-foldings)."""
WAVELENGTH_M = 1.0
AMPLITUDE_M = 0.025
END_S = 1.5
"""The wave grows to k a = 0.5 by then, the end of the linear window."""


def viscous_growth_rate(k: float, g: float, rho: tuple[float, float], nu: tuple[float, float]) -> float:
    """Growth rate n, 1/s, of Rayleigh-Taylor between viscous semi-infinite fluids, lower then upper in each pair.

    Chandrasekhar (1961, ch. X) without surface tension, as a 4 x 4 determinant: below the interface
    w = A1 e^(k z) + B1 e^(q1 z), above w = A2 e^(-k z) + B2 e^(-q2 z), q = sqrt(k^2 + n / nu); w and
    dw/dz continuous, the shear stress mu (d^2/dz^2 + k^2) w continuous, and the normal stress
    -p' + 2 mu dw/dz jumping by (rho_lower - rho_upper) g w / n, with p' = (mu (d^2/dz^2 - k^2) - rho n)
    (dw/dz) / k^2. The growing root lies below the inviscid sqrt(A g k); it is bracketed on a grid,
    then bisected.
    """
    (r1, r2), (nu1, nu2) = rho, nu
    m1, m2 = r1 * nu1, r2 * nu2

    def determinant(n: float) -> float:
        q1, q2 = math.sqrt(k * k + n / nu1), math.sqrt(k * k + n / nu2)
        buoyancy = (r1 - r2) * g / n
        return float(np.linalg.det([
            [1.0, 1.0, -1.0, -1.0],
            [k, q1, k, q2],
            [2 * m1 * k * k, m1 * (q1 * q1 + k * k), -2 * m2 * k * k, -m2 * (q2 * q2 + k * k)],
            [-r1 * n / k - 2 * m1 * k - buoyancy, -2 * m1 * q1 - buoyancy, -r2 * n / k - 2 * m2 * k, -2 * m2 * q2],
        ]))  # fmt: skip

    inviscid = math.sqrt((r2 - r1) / (r2 + r1) * g * k)
    grid = np.linspace(1e-3 * inviscid, inviscid, 1001)
    signs = np.sign([determinant(n) for n in grid])
    low, high = grid[np.flatnonzero(signs[:-1] != signs[1:])[-1] + np.array([0, 1])]
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if np.sign(determinant(mid)) == np.sign(determinant(low)) else (low, mid)
    return 0.5 * (low + high)


def case_growth_rate(case: Case) -> float:
    """`viscous_growth_rate` of the case's two layers and wave, 1/s."""
    fluids = case.fluid_table()
    lower, upper = (fluids[layer.fluid] for layer in case.layers)
    k = case.layers[0].wave.wavenumber(case.tank.length_m)
    rho = (lower.density_kg_m3, upper.density_kg_m3)
    nu = (lower.viscosity_pa_s / rho[0], upper.viscosity_pa_s / rho[1])
    return viscous_growth_rate(k, gravity_or_default(case.physics.gravity_m_s2), rho, nu)


def fundamental(frame: dict[str, np.ndarray], k: float, length: float, spacing: float, light: int) -> float:
    """a1 = (2 / L) l0^2 sum over light fluid particles of cos(k x), m (see the module docstring)."""
    mine = (frame["kind"] == 0) & (frame["phase"] == light)
    return 2.0 / length * spacing**2 * float(np.sum(np.cos(k * frame["x_m"][mine])))


def cosh_growth_rate(t: np.ndarray, a: np.ndarray) -> tuple[float, float]:
    """(n, a0) of the least-squares fit of log|a| by log(a0 cosh(n t)), n to 1e-4 1/s."""
    rates = np.arange(0.05, 5.0, 1e-4)[:, None]
    residual = np.log(np.abs(a))[None, :] - np.log(np.cosh(rates * t[None, :]))
    log_a0 = residual.mean(axis=1, keepdims=True)
    best = int(np.argmin(np.sum((residual - log_a0) ** 2, axis=1)))
    return float(rates[best, 0]), float(np.exp(log_a0[best, 0]))


def growth(out_dir: Path, case: Case) -> dict[str, float]:
    """The fitted growth rate `n` (1/s), `a0` and the particles' start amplitude `a_start` (m) and the
    end of the linear window `window_s` (s) of the finished run in `out_dir`."""
    length, spacing = case.tank.length_m, case.resolution.spacing_m
    k = case.layers[0].wave.wavenumber(length)
    light = phase_names(case).index(case.layers[0].fluid)  # the lower layer, whose top is the interface
    frames = snapshots(out_dir)
    t = np.array([f["t_s"][0] for f in frames])
    a = np.array([fundamental(f, k, length, spacing, light) for f in frames])
    beyond = np.flatnonzero(k * np.abs(a) >= KA_END)
    end = beyond[0] if beyond.size else len(t)
    n, a0 = cosh_growth_rate(t[:end], a[:end])
    return {"n": n, "a0": a0, "a_start": float(a[0]), "window_s": float(t[end - 1])}


def scene(spacing_m: float) -> dict:
    nu = 1 / 420
    return {
        "name": "rayleigh-taylor",
        "tank": {"length_m": WAVELENGTH_M, "height_m": 1.1},
        "layers": [
            {"fluid": "light", "depth_m": 0.5, "wave": {"mode": 2, "amplitude_m": AMPLITUDE_M}},
            {"fluid": "heavy", "depth_m": 0.5},
        ],
        "fluids": {
            "light": {"density_kg_m3": 1.0, "viscosity_pa_s": 1.0 * nu, "surface_tension_n_m": 0.0},
            "heavy": {"density_kg_m3": 1.8, "viscosity_pa_s": 1.8 * nu, "surface_tension_n_m": 0.0},
        },
        "resolution": {"spacing_m": spacing_m},
        "time": {"end_s": END_S, "probe_interval_s": 0.01, "snapshot_interval_s": 0.05},
        "physics": {"gravity_m_s2": 1.0},
        "solver": {"time_step": {"dt_max_s": 0.01}},
    }


def runs(quick: bool) -> list[Run]:
    per_wavelength = (40, 50) if quick else (40, 60, 80)
    return [Run("rayleigh_taylor", WAVELENGTH_M / n, f"lambda/{n}", END_S) for n in per_wavelength]


def measure(out_dir: Path, case: Case) -> Measurement:
    """The fitted growth rate against the viscous theory of the case's numbers."""
    g = growth(out_dir, case)
    if g["window_s"] < MIN_WINDOW_S:
        raise MeasurementError(f"the linear window ends at t = {g['window_s']:.2f} s, too short to fit")
    theory = case_growth_rate(case)
    return Measurement(g["n"], theory, g["n"] / theory - 1, g)


CHECK = Check(
    "rayleigh_taylor",
    "Rayleigh-Taylor growth",
    "early growth rate n, 1/s",
    "Chandrasekhar's viscous relation",
    0.15,
    runs,
    lambda run: scene(run.spacing_m),
    measure,
)
