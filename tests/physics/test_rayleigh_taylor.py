"""Rayleigh-Taylor instability: the early growth rate of a standing-wave perturbation against linear theory.

The case is `cases/rayleigh_taylor.yaml` (its header gives every number's source); how the growth
rate is measured, and the viscous theory, are in `slosh.validation.rayleigh_taylor`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from helpers import CASES, run_slosh
from slosh import load_case
from slosh.validation.rayleigh_taylor import MIN_WINDOW_S, case_growth_rate, growth, viscous_growth_rate

pytestmark = pytest.mark.slow

CASE = CASES / "rayleigh_taylor.yaml"
EXACT_VISCOUS = 1.1446
"""Growth rate, 1/s: A = 0.2857, k = 2 pi, g = 1, nu = 1/420, Chandrasekhar's viscous relation (docs/theory.md 3.4);
`viscous_growth_rate` gives it from the case's own numbers."""
INVISCID = 1.3398
"""sqrt(A g k), 1/s, the same set-up without viscosity (docs/theory.md 3.4)."""
TOLERANCE = 0.15
"""The issue's requirement: the early growth rate within 15% of linear theory."""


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
    assert case_growth_rate(case) == pytest.approx(EXACT_VISCOUS, abs=1e-4)
    assert math.sqrt((rho[1] - rho[0]) / (rho[1] + rho[0]) * case.physics.gravity_m_s2 * k) == pytest.approx(
        INVISCID, abs=1e-4
    )


def run_growth(out: Path, *overrides: str) -> dict:
    """Run the case with `overrides` into `out`; the fitted growth rate and how it was measured."""
    sets = [arg for o in overrides for arg in ("--set", o)]
    result = run_slosh("run", str(CASE), "--out", str(out), *sets, cwd=out.parent)
    assert result.returncode == 0, result.stderr
    record = json.loads((out / "run.json").read_text())
    return growth(out, load_case(CASE, overrides)) | {"wall_s": record["wall_s"]}


def describe(g: dict, theory: float) -> str:
    return (
        f"n = {g['n']:.4f} 1/s against {theory} ({g['n'] / theory - 1:+.1%}); fit to t = {g['window_s']:.2f} s, "
        f"a0 = {g['a0']:.4f} m (particles: {g['a_start']:.4f} m); {g['wall_s']:.0f} s wall"
    )


def test_growth_rate_within_15_percent_of_viscous_theory(tmp_path):
    g = run_growth(tmp_path / "out")
    assert g["window_s"] >= MIN_WINDOW_S, f"the linear window is too short to fit: {describe(g, EXACT_VISCOUS)}"
    assert abs(g["n"] / EXACT_VISCOUS - 1) < TOLERANCE, describe(g, EXACT_VISCOUS)


def test_inviscid_growth_rate_converges_to_theory(tmp_path):
    """Without viscosity only the method's own dissipation slows the growth, and it goes with resolution:
    -15.9% at the case's lambda / 40, -12.3% at lambda / 60, -8.4% at lambda / 80 (measured)."""
    coarse = run_growth(tmp_path / "coarse", "physics.viscosity=off")
    spacing = load_case(CASE).resolution.spacing_m / 2
    fine = run_growth(tmp_path / "fine", "physics.viscosity=off", f"resolution.spacing_m={spacing}")
    assert fine["window_s"] >= MIN_WINDOW_S, f"the linear window is too short to fit: {describe(fine, INVISCID)}"
    assert abs(fine["n"] / INVISCID - 1) < TOLERANCE, f"lambda / 80: {describe(fine, INVISCID)}"
    assert abs(fine["n"] / INVISCID - 1) < abs(coarse["n"] / INVISCID - 1), (
        f"no convergence: lambda / 40 {describe(coarse, INVISCID)}; lambda / 80 {describe(fine, INVISCID)}"
    )


def test_growth_rate_with_the_default_velocity_smoothing(tmp_path):
    # The default smoothing acts on free-surface particles only, so the interface's shear layer is untouched.
    g = run_growth(tmp_path / "out", "physics.velocity_smoothing_epsilon=0.2")
    assert abs(g["n"] / EXACT_VISCOUS - 1) < TOLERANCE, describe(g, EXACT_VISCOUS)
