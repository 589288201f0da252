"""Linear modes of stacked layers (slosh.theory.modes) against closed forms and docs/theory.md 2.9."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from helpers import CASES, REPO, run_slosh
from slosh.theory.modes import Stack, liquid_mass, natural_modes, steady_elevation, steady_force, wall_loads

G = 9.81


def layers(length: float, rho: list[float], h: list[float]) -> Stack:
    names = ["free_surface"] + [f"l{i}/l{i + 1}" for i in range(len(rho) - 1)]
    return Stack(length, np.array(rho, float), np.array(h, float), names, G)


def omegas(s: Stack, n: int) -> list[float]:
    return [m.omega_rad_s for m in natural_modes(s, n) if m.n == n]


@pytest.mark.parametrize(("length", "h"), [(0.57, 0.15), (1.0, 0.6), (0.2, 0.01)])
def test_one_layer_is_the_deep_water_relation(length: float, h: float) -> None:
    s = layers(length, [1000.0], [h])
    for n in (1, 2, 7):
        k = n * math.pi / length
        assert omegas(s, n)[0] == pytest.approx(math.sqrt(G * k * math.tanh(k * h)), rel=1e-9)


@pytest.mark.parametrize(("rho", "h"), [([846.2, 1000.0], [0.05, 0.10]), ([780.0, 1300.0], [0.3, 0.1])])
def test_two_layers_are_both_roots_of_lambs_relation(rho: list[float], h: list[float]) -> None:
    """omega^4 (rho2 C1 C2 + rho1) - omega^2 rho2 g k (C1 + C2) + (rho2 - rho1) g^2 k^2 = 0 (Lamb, Art. 231)."""
    s = layers(0.57, rho, h)
    for n in (1, 3):
        k = n * math.pi / 0.57
        c1, c2 = (1 / math.tanh(k * d) for d in h)
        a, b, c = rho[1] * c1 * c2 + rho[0], -rho[1] * G * k * (c1 + c2), (rho[1] - rho[0]) * G**2 * k**2
        roots = sorted(np.sqrt(np.roots([a, b, c])), reverse=True)
        assert omegas(s, n) == pytest.approx(roots, rel=1e-10)


def test_equal_densities_leave_no_internal_frequency() -> None:
    h, k = 0.2, math.pi
    for delta in (1e-2, 1e-4, 1e-6):
        barotropic, internal = omegas(layers(1.0, [1000.0, 1000.0 * (1 + delta)], [h, h]), 1)
        rigid_lid = G * k * math.tanh(k * h) * delta / (2 + delta)  # docs/theory.md 2.3, equal depths
        assert internal**2 == pytest.approx(rigid_lid, rel=2 * delta)
    assert barotropic == pytest.approx(math.sqrt(G * k * math.tanh(2 * k * h)), rel=1e-5)


def test_molin_tank_matches_the_tabulated_modes() -> None:
    """docs/theory.md 2.9: L = 1 m, 3 x 0.20 m, 780/1000/1300 kg/m^3."""
    s = layers(1.0, [780.0, 1000.0, 1300.0], [0.2, 0.2, 0.2])
    assert [round(w, 3) for w in omegas(s, 1)] == [5.377, 1.869, 1.235]
    assert [round(w, 3) for w in omegas(s, 3)] == [9.615, 3.623, 3.119]
    shapes = [m.shape for m in natural_modes(s, 1)]
    assert [round(v, 3) for v in shapes[1].values()] == [-0.211, 0.994, 1.0]
    assert all(max(shape.values(), key=abs) == 1.0 for shape in shapes)


@pytest.mark.parametrize("n", [1, 3, 31])
def test_eigen_solves_the_generalised_problem_with_m_orthonormal_vectors(n: int) -> None:
    from slosh.theory.modes import eigen, matrices

    s = layers(1.0, [780.0, 1000.0, 1300.0], [0.2, 0.2, 0.2])
    k = n * math.pi
    omega2, v = eigen(s, k)
    mass, stiffness = matrices(s, k)
    assert np.all(np.diff(omega2) < 0)
    assert v.T @ mass @ v == pytest.approx(np.eye(3), abs=1e-12)
    assert stiffness @ v == pytest.approx(mass @ v * omega2, rel=1e-10, abs=1e-9 * np.abs(stiffness).max())


@pytest.mark.parametrize("omega", [2.0, 4.3, 9.0])
def test_one_layer_sway_response_is_the_modal_sum(omega: float) -> None:
    """Undamped; 101 odd terms with the static part in closed form: a few 1e-5 relative (docs/theory.md 2.4)."""
    length, h, amplitude = 0.5, 0.2, 0.01
    s = layers(length, [1000.0], [h])
    n = np.arange(1, 4_000_001, 2)  # the plain series converges like 1/n: its tail is below 1e-7
    k = n * math.pi / length
    wn2 = G * k * np.tanh(np.minimum(k * h, 50.0))
    expected = np.sum(-4 * length / (n * math.pi) ** 2 * wn2 * omega**2 * amplitude / (G * (wn2 - omega**2)))
    assert steady_elevation(s, 0.0, omega, sway_m=amplitude)[0].real == pytest.approx(expected, rel=5e-5)


def test_molin_wall_response_matches_the_table() -> None:
    """docs/theory.md 2.9, left wall, inviscid: roll 1 deg @ 1.83 about z_R = 0: 3.8/42.4/37.9 mm."""
    s = layers(1.0, [780.0, 1000.0, 1300.0], [0.2, 0.2, 0.2])
    z = steady_elevation(s, 0.0, 1.83, roll_rad=math.radians(1.0), center_z_m=0.0)
    assert [round(1e3 * abs(v), 1) for v in z] == [3.8, 42.4, 37.9]


def test_cli_json_has_the_schema() -> None:
    done = run_slosh(
        "modes", str(CASES / "three_layer_sway.yaml"), "--modes", "2", "--json", cwd=REPO
    )  # writes nothing
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert [(m["n"], m["branch"]) for m in report["modes"]] == [(n, b) for n in (1, 2) for b in range(3)]
    for m in report["modes"]:
        assert set(m) == {"n", "branch", "omega_rad_s", "period_s", "shape", "laminar_damping_ratio"}
        assert 0 < m["laminar_damping_ratio"] < 0.01
        assert list(m["shape"]) == ["free_surface", "cyclohexane/water", "water/dichloromethane"]
    assert {r["probe"] for r in report["response"]} >= {"FS_left", "CW_left", "WD_left"}
    assert all(r["dof"] == "sway" and r["amplitude_m"] > 0 for r in report["response"])


def test_cli_laminar_damping_damps_each_mode_at_its_own_ratio() -> None:
    case = str(CASES / "three_layer_sway.yaml")
    laminar = json.loads(run_slosh("modes", case, "--modes", "1", "--json", "--damping", "laminar", cwd=REPO).stdout)
    assert {r["damping"] for r in laminar["response"]} == {"laminar"}
    undamped = json.loads(run_slosh("modes", case, "--modes", "1", "--json", "--damping", "0", cwd=REPO).stdout)
    by_probe = {r["probe"]: r["amplitude_m"] for r in undamped["response"]}
    # the resonant sway (docs/theory.md 2.9): laminar damping holds the interfaces below the undamped response
    assert all(
        0 < r["amplitude_m"] < by_probe[r["probe"]] for r in laminar["response"] if r["interface"] != "free_surface"
    )
    bad = run_slosh("modes", case, "--damping", "-0.1", cwd=REPO)
    assert bad.returncode == 2 and "--damping" in bad.stderr


LOAD_STACKS = [([1000.0], [0.1]), ([1000.0, 2000.0], [0.06, 0.06]), ([800.0, 1000.0, 1300.0], [0.05, 0.08, 0.04])]


@pytest.mark.parametrize(("rho", "depth"), LOAD_STACKS)
@pytest.mark.parametrize("omega", [2.0, 5.0, 9.0])
def test_the_wall_pressure_gives_the_force_of_the_liquids_momentum(rho, depth, omega):
    # Two derivations of the force (issue 18): the wall pressure of section 2.5 integrated, and the
    # rate of the liquid's momentum; they agree to round-off, in sway and in roll about an offset axis.
    s = Stack(0.4, np.array(rho), np.array(depth), ["free_surface"] + [f"l{i}" for i in range(len(rho) - 1)])
    for sway_m, roll_rad, center in ((0.01, 0.0, None), (0.0, 0.02, (0.1, 0.05))):
        force, _ = wall_loads(s, omega, (0.2, 0.0), sway_m, roll_rad, center, damping=0.01)
        z_r = 0.0 if center is None else center[1]
        momentum = steady_force(s, omega, sway_m=sway_m, roll_rad=roll_rad, center_z_m=z_r, damping=0.01)
        assert abs(force - momentum) < 1e-9 * abs(momentum)


def test_slow_loads_are_the_rigid_bodys_and_a_static_tilt_gives_the_weights_moment():
    s = Stack(0.4, np.array([1000.0, 2000.0]), np.array([0.06, 0.06]), ["free_surface", "l0"])
    mass, z_g = liquid_mass(s)
    assert mass == pytest.approx(72.0) and z_g == pytest.approx(0.05)
    # Far below the modes the force is M omega^2 X, in phase with the displacement.
    force = steady_force(s, 0.05, sway_m=0.01)
    assert force.real == pytest.approx(mass * 0.05**2 * 0.01, rel=1e-3) and abs(force.imag) < 1e-12
    # A slow roll theta about the bottom's centre: -M g theta along the axis, and the moment of the
    # weight, g theta (M z_G + rho_bottom L^3 / 12): the centroid's arm and the tilted layers' shift.
    theta = 0.01
    force, moment = wall_loads(s, 1e-6, (0.2, 0.0), roll_rad=theta, center_m=(0.2, 0.0))
    g = s.gravity_m_s2
    assert force.real == pytest.approx(-mass * g * theta, rel=1e-9)
    assert moment.real == pytest.approx(g * theta * (mass * z_g + 2000.0 * 0.4**3 / 12), rel=1e-9)
    # About a point off the centre line the rest weight adds -M g (L/2 - x).
    _, off = wall_loads(s, 1e-6, (0.0, 0.0))
    assert off.real == pytest.approx(-mass * g * 0.2, rel=1e-12)
