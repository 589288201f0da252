"""The laminar damping of linear modes (slosh.theory.damping) against the closed form and docs/theory.md 2.9."""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest
from slosh.case.fluids import BUILTIN_FLUIDS
from slosh.theory.damping import laminar_damping_ratio
from slosh.theory.modes import Stack, natural_modes, steady_elevation
from slosh.validation import free_decay

G = 9.81


def stack_of(length: float, fluids: list[str], h: list[float]) -> Stack:
    names = ["free_surface"] + [f"{a}/{b}" for a, b in itertools.pairwise(fluids)]
    rho = np.array([BUILTIN_FLUIDS[f].density_kg_m3 for f in fluids])
    mu = np.array([BUILTIN_FLUIDS[f].viscosity_pa_s for f in fluids])
    return Stack(length, rho, np.array(h, float), names, G, mu)


@pytest.mark.parametrize(("length", "h"), [(0.57, 0.15), (1.0, 0.6), (0.2, 0.02)])
def test_one_layer_is_the_closed_form(length: float, h: float) -> None:
    """docs/theory.md 3.5: gamma = 2 nu k^2 + sqrt(nu omega / 2) [k / sinh 2kh + (1 - 2kh / sinh 2kh) / L]."""
    s = stack_of(length, ["water"], [h])
    nu = BUILTIN_FLUIDS["water"].viscosity_pa_s / BUILTIN_FLUIDS["water"].density_kg_m3
    for mode in natural_modes(s, 4):
        k, omega = mode.n * math.pi / length, mode.omega_rad_s
        walls = k / math.sinh(2 * k * h) + (1 - 2 * k * h / math.sinh(2 * k * h)) / length
        gamma = 2 * nu * k**2 + math.sqrt(nu * omega / 2) * walls
        assert laminar_damping_ratio(s, mode) == pytest.approx(gamma / omega, rel=1e-12)


@pytest.mark.parametrize(
    ("length", "fluids", "h", "table"),
    [
        (1.0, ["cyclohexane", "water", "dichloromethane"], [0.2, 0.2, 0.2],
         [0.0003, 0.0012, 0.0025, 0.0003, 0.0014, 0.0022, 0.0003, 0.0018, 0.0024, 0.0003, 0.0021, 0.0027,
          0.0003, 0.0024, 0.0031]),
        (0.57, ["diesel", "water"], [0.05, 0.10],
         [0.0010, 0.0086, 0.0009, 0.0072, 0.0009, 0.0073, 0.0010, 0.0079, 0.0011, 0.0088]),
    ],
)  # fmt: skip
def test_multilayer_tanks_match_the_tabulated_zeta_bl(length, fluids, h, table) -> None:
    """docs/theory.md 2.9, the Molin tank (3 x 0.20 m) and the Xue tank, n = 1..5, every branch, to the table's digits."""
    s = stack_of(length, fluids, h)
    assert [round(laminar_damping_ratio(s, mode), 4) for mode in natural_modes(s, 5)] == table


@pytest.mark.parametrize(
    ("motion", "omega", "table_mm", "digits_mm"),
    [
        ({"sway_m": 0.01}, 3.62, [11.7, 139.0, 144.0], [0.05, 0.5, 0.5]),
        ({"roll_rad": math.radians(1.0), "center_z_m": 0.0}, 1.83, [3.8, 42.3, 37.9], [0.05, 0.05, 0.05]),
    ],
)
def test_molin_wall_response_with_laminar_damping_matches_the_table(motion, omega, table_mm, digits_mm) -> None:
    """docs/theory.md 2.9, left wall, each mode damped at its own zeta_BL: the resonant sway's interfaces
    139 / 144 mm (326 / 339 undamped), the off-resonant roll as undamped."""
    s = stack_of(1.0, ["cyclohexane", "water", "dichloromethane"], [0.2, 0.2, 0.2])
    z = steady_elevation(s, 0.0, omega, damping=lambda mode: laminar_damping_ratio(s, mode), **motion)
    measured_mm = 1e3 * np.abs(z)
    assert np.all(np.abs(measured_mm - table_mm) <= digits_mm), f"{measured_mm} mm against the table's {table_mm}"


def test_an_interface_between_equal_liquids_takes_nothing() -> None:
    """Two layers of one liquid: no tangential jump at the interface, the damping of one layer of their depth."""
    one = stack_of(1.0, ["water"], [0.3])
    two = Stack(1.0, np.array([1000.0, 1000.0 * (1 + 1e-9)]), np.array([0.1, 0.2]), ["free_surface", "a/b"], G,
                np.array([1e-3, 1e-3]))  # fmt: skip
    barotropic = natural_modes(two, 1)[0]
    assert laminar_damping_ratio(two, barotropic) == pytest.approx(laminar_damping_ratio(one, natural_modes(one, 1)[0]),
                                                                   rel=1e-6)  # fmt: skip


def test_without_viscosities_it_says_so() -> None:
    s = Stack(1.0, np.array([1000.0]), np.array([0.3]), ["free_surface"], G)
    with pytest.raises(ValueError, match="viscosities"):
        laminar_damping_ratio(s, natural_modes(s, 1)[0])


def test_free_decay_report_holds_the_runs_damping_against_the_laminar():
    rows = [{"resolution": f"{n}/layer", "damping_ratio": zeta, "detail": json.dumps({"laminar_damping_ratio": 0.0045})}
            for n, zeta in ((5, 0.417), (8, 0.257))]  # fmt: skip
    rows.append({"resolution": "4/layer", "damping_ratio": None, "detail": None})  # unmeasured
    (line,) = free_decay.laminar_notes(rows)
    assert "is 0.0045" in line and "92.7 at 5/layer, 57.1 at 8/layer times it" in line
