"""Rayleigh-Taylor instability: the early growth rate of a standing-wave perturbation against linear theory.

The case is `cases/rayleigh_taylor.yaml` (its header gives every number's source). The interface's
amplitude is its fundamental Fourier mode, a1 = (2 / L) integral of eta(x) cos(k x) dx, read from
the particles as (2 / L) l0^2 sum over light particles of cos(k x_i): the light fluid fills
0 < y < h + eta(x), so the sum is the integral of (h + eta) cos(k x), and the h term vanishes over
whole wavelengths. The mode is free of the spike-bubble asymmetry at second order in k a (which
goes to the harmonic 2k), and it uses every particle, not one line's staircase.

A start from rest grows as a(t) = a0 cosh(n t) (the growing and decaying roots of linear theory,
excited equally), so n comes from a least-squares fit of log a1 against log(a0 cosh(n t)) over the
linear window, from the start until k a1 first reaches KA_END.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from conftest import CASES, run_slosh
from slosh import load_case

CASE = CASES / "rayleigh_taylor.yaml"
EXACT_VISCOUS = 1.1446
"""Growth rate, 1/s: A = 0.2857, k = 2 pi, g = 1, nu = 1/420, Chandrasekhar's viscous relation (physics.md 3.4);
`viscous_growth_rate` gives it from the case's own numbers."""
INVISCID = 1.3398
"""sqrt(A g k), 1/s, the same set-up without viscosity (physics.md 3.4)."""
TOLERANCE = 0.15
"""The issue's requirement: the early growth rate within 15% of linear theory."""
KA_END = 0.5
"""End of the linear window, k a. It cannot be 0.1: a wave the lattice holds is at least one spacing,
k a0 = 0.16 at 40 particles per wavelength. The fundamental's third-order correction is of relative
order (k a)^2 / 8, 3% at the end of the window and less in the fitted rate."""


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


@pytest.mark.parametrize(("reynolds", "expected"), [(420, 1.1446), (1000, 1.2198), (5000, 1.2895)])
def test_viscous_relation_gives_the_table_of_physics_md(reynolds, expected):
    assert viscous_growth_rate(2 * math.pi, 1.0, (1.0, 1.8), (1 / reynolds, 1 / reynolds)) == pytest.approx(
        expected, abs=1e-4
    )


def test_the_case_is_the_tabulated_set_up():
    case = load_case(CASE)
    fluids = case.fluid_table()
    lower, upper = (fluids[layer.fluid] for layer in case.layers)
    k = case.layers[0].wave.wavenumber(case.tank.length_m)
    rho = (lower.density_kg_m3, upper.density_kg_m3)
    nu = (lower.viscosity_pa_s / rho[0], upper.viscosity_pa_s / rho[1])
    assert viscous_growth_rate(k, case.physics.gravity_m_s2, rho, nu) == pytest.approx(EXACT_VISCOUS, abs=1e-4)
    assert math.sqrt((rho[1] - rho[0]) / (rho[1] + rho[0]) * case.physics.gravity_m_s2 * k) == pytest.approx(
        INVISCID, abs=1e-4
    )


def fundamental(snapshot: dict, k: float, length: float, spacing: float, light: int) -> float:
    """a1 = (2 / L) l0^2 sum over light fluid particles of cos(k x), m (see the module docstring)."""
    kind, phase, x = (np.array(snapshot[key]) for key in ("kind", "phase", "x_m"))
    mine = (kind == 0) & (phase == light)
    return 2.0 / length * spacing**2 * float(np.sum(np.cos(k * x[mine])))


def cosh_growth_rate(t: np.ndarray, a: np.ndarray) -> tuple[float, float]:
    """(n, a0) of the least-squares fit of log|a| by log(a0 cosh(n t)), n to 1e-4 1/s."""
    rates = np.arange(0.05, 5.0, 1e-4)[:, None]
    residual = np.log(np.abs(a))[None, :] - np.log(np.cosh(rates * t[None, :]))
    log_a0 = residual.mean(axis=1, keepdims=True)
    best = int(np.argmin(np.sum((residual - log_a0) ** 2, axis=1)))
    return float(rates[best, 0]), float(np.exp(log_a0[best, 0]))


def growth(out: Path, *overrides: str) -> dict:
    """Run the case with `overrides` into `out`; the fitted growth rate and how it was measured."""
    sets = [arg for o in overrides for arg in ("--set", o)]
    result = run_slosh("run", str(CASE), "--out", str(out), *sets, cwd=out.parent)
    assert result.returncode == 0, result.stderr
    record = json.loads((out / "run.json").read_text())
    case = record["case"]
    length, spacing = case["tank"]["length_m"], case["resolution"]["spacing_m"]
    wave = case["layers"][0]["wave"]
    k = wave["mode"] * math.pi / length
    light = record["phases"].index(case["layers"][0]["fluid"])
    frames = [pq.read_table(p).to_pydict() for p in sorted((out / "snapshots").glob("*.parquet"))]
    t = np.array([f["t_s"][0] for f in frames])
    a = np.array([fundamental(f, k, length, spacing, light) for f in frames])
    beyond = np.flatnonzero(k * np.abs(a) >= KA_END)
    end = beyond[0] if beyond.size else len(t)
    n, a0 = cosh_growth_rate(t[:end], a[:end])
    return {"n": n, "a0": a0, "a_start": a[0], "window_s": t[end - 1], "wall_s": record["wall_s"]}


def describe(g: dict, theory: float) -> str:
    return (
        f"n = {g['n']:.4f} 1/s against {theory} ({g['n'] / theory - 1:+.1%}); fit to t = {g['window_s']:.2f} s, "
        f"a0 = {g['a0']:.4f} m (particles: {g['a_start']:.4f} m); {g['wall_s']:.0f} s wall"
    )


def test_growth_rate_within_15_percent_of_viscous_theory(tmp_path):
    g = growth(tmp_path / "out")
    assert g["window_s"] >= 1.0, f"the linear window is too short to fit: {describe(g, EXACT_VISCOUS)}"
    assert abs(g["n"] / EXACT_VISCOUS - 1) < TOLERANCE, describe(g, EXACT_VISCOUS)


def test_inviscid_growth_rate_within_15_percent_of_theory(tmp_path):
    g = growth(tmp_path / "out", "physics.viscosity=off")
    assert abs(g["n"] / INVISCID - 1) < TOLERANCE, describe(g, INVISCID)


@pytest.mark.xfail(
    strict=True,
    reason="XSPH velocity smoothing at its default epsilon = 0.2 per step acts on the interface's "
    "shear layer as a viscosity epsilon lambda / (4 dt), 0.017 m^2/s = 7 nu at l0 = lambda / 40 and "
    "dt = 2.5 ms: measured n = 0.902 1/s against 1.1446 (-21%); -16% at lambda / 60, -13% at "
    "lambda / 80 (it falls with l0); the case turns it off",
)
def test_growth_rate_with_the_default_velocity_smoothing(tmp_path):
    g = growth(tmp_path / "out", "physics.velocity_smoothing_epsilon=0.2")
    assert abs(g["n"] / EXACT_VISCOUS - 1) < TOLERANCE, describe(g, EXACT_VISCOUS)
