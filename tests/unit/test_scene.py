"""From a case to the core's inputs: regions, phases, parameters and `auto` decisions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import MINIMAL_CASE
from slosh import _core, load_case
from slosh.scene import build_scene, core_params
from slosh.scene.motion import TankPose

# The core's parameter names and defaults, from the installed core itself so they cannot drift.
CORE_DEFAULTS = _core.default_params()


SCENE_DERIVED = (
    "density_smoothing",
    "surface_tension",
    "surface_tension_radius",
    "interfacial_tension_n_m",
    "free_surface_tension_n_m",
)
"""The multiphase parameters a scene derives from its fluids (tests/unit/test_multiphase.py checks them)."""


def generic(params: dict) -> dict:
    """The parameters every scene sets, without the multiphase ones a one-phase scene fills in."""
    return {k: v for k, v in params.items() if k not in SCENE_DERIVED}


def test_layers_and_blocks_become_regions(write_case):
    text = MINIMAL_CASE.replace(
        "  - {fluid: water, depth_m: 0.1}\n",
        "  - {fluid: water, depth_m: 0.05}\n  - {fluid: water, depth_m: 0.05}\n"
        "blocks:\n  - {fluid: water, x_m: [0.0, 0.05], y_m: [0.08, 0.15]}\n",
    )
    text = text.replace(
        "tank: {length_m: 0.2, height_m: 0.2}",
        "tank: {length_m: 0.2, height_m: 0.2, baffles: [{x_m: 0.1, height_m: 0.04, thickness_m: 0.01}]}",
    )
    scene = build_scene(load_case(write_case(text)), CORE_DEFAULTS)
    assert scene.phases == ["water"]
    assert scene.phase_table == [{"density_kg_m3": 1000.0, "viscosity_pa_s": 1.0e-3}]
    flat = ((0.0, 0.0), (0.0, 0.0))
    assert scene.regions == [
        (0.0, 0.2, 0.0, 0.05, 0, *flat), (0.0, 0.2, 0.05, 0.1, 0, *flat), (0.0, 0.05, 0.08, 0.15, 0, *flat),
    ]  # fmt: skip
    assert scene.rest_regions == scene.regions
    assert scene.baffles == [(0.1, 0.04, 0.01)]
    assert scene.domain_m == (0.0, 0.2, 0.0, 0.2)
    assert scene.wall_layers == 4  # ceil(3.1)


def test_case_keys_map_onto_core_params(write_case):
    overrides = [
        "physics.stabilisation=per_step",
        "physics.gravity_m_s2=9.8", "physics.radius_laplacian=2.5", "physics.collision=off", "physics.gamma=0.05",
        "solver.ppe_tolerance=1.0e-6", "solver.ppe_max_iterations=300", "solver.threads=2",
        "solver.time_step.rule=fixed", "solver.time_step.dt_s=2.0e-4",
    ]  # fmt: skip
    params, models = core_params(load_case(write_case(MINIMAL_CASE), overrides), CORE_DEFAULTS)
    assert generic(params) == generic(CORE_DEFAULTS | {
        "gravity_m_s2": [0.0, -9.8], "radius_laplacian": 2.5, "collision": False, "gamma": 0.05,
        "ppe_tolerance": 1e-6, "ppe_max_iterations": 300, "threads": 2, "dt_s": 2e-4,
    })  # fmt: skip
    assert models["collision"]["setting"] == "off" and not models["collision"]["enabled"]
    assert models["viscosity"]["enabled"] and models["viscosity"]["why"].startswith("auto: on")


def test_adaptive_step_and_defaults_pass_through(write_case):
    per_step = ["physics.stabilisation=per_step", "solver.time_step.courant=0.1"]
    params, _ = core_params(load_case(write_case(MINIMAL_CASE), per_step), CORE_DEFAULTS)
    assert generic(params) == generic(CORE_DEFAULTS | {"courant": 0.1, "dt_s": 0.0})


def test_per_unit_time_is_the_default_sets_rates_and_the_step_of_the_flow_and_case_keys_win(write_case):
    from slosh.scene import PER_UNIT_TIME, PER_UNIT_TIME_STEP, relaxation_time_s

    case = load_case(write_case(MINIMAL_CASE), ["physics.stabilisation=per_unit_time"])
    params, _ = core_params(case, CORE_DEFAULTS)
    tau = relaxation_time_s(case.resolution.spacing_m, 9.81)
    assert tau == pytest.approx((case.resolution.spacing_m / 9.81) ** 0.5)
    assert generic(params) == generic(
        CORE_DEFAULTS | PER_UNIT_TIME | PER_UNIT_TIME_STEP | {"density_relaxation_time_s": tau, "dt_s": 0.0}
    )
    assert core_params(load_case(write_case(MINIMAL_CASE)), CORE_DEFAULTS)[0] == params  # the default scheme
    # The lattice-scale divergence error: off in the core (and so under per_step), the lattice's
    # response time under the scheme.
    assert CORE_DEFAULTS["divergence_relaxation_time_s"] == 0.0 and params["divergence_relaxation_time_s"] == "auto"
    own = ["physics.stabilisation=per_unit_time", "physics.particle_shifting=0.01",
           "physics.density_relaxation_time_s=0.1", "solver.time_step.dt_max_s=0.004",
           "physics.divergence_relaxation_time_s=0.003"]  # fmt: skip
    params, _ = core_params(load_case(write_case(MINIMAL_CASE), own), CORE_DEFAULTS)
    assert (params["particle_shifting"], params["particle_shifting_rate_per_s"]) == (0.01, 0.0)
    assert params["density_relaxation_time_s"] == 0.1 and params["dt_max_s"] == 0.004
    assert params["divergence_relaxation_time_s"] == 0.003
    assert params["velocity_smoothing_rate_per_s"] == PER_UNIT_TIME["velocity_smoothing_rate_per_s"]
    fixed = ["physics.stabilisation=per_unit_time", "solver.time_step.rule=fixed", "solver.time_step.dt_s=0.002"]
    params, _ = core_params(load_case(write_case(MINIMAL_CASE), fixed), CORE_DEFAULTS)
    assert params["dt_s"] == 0.002 and params["acceleration_number"] == 0.0


def test_a_tank_pose_puts_tank_frame_points_where_the_tank_is_in_the_earth_frame():
    x, y = np.array([0.1, 1.1, 0.1]), np.array([0.2, 0.2, 1.2])  # the roll centre, one metre right of it, above it
    at_rest = TankPose(0.0, 0.0, 0.0, (0.1, 0.2))
    assert [a.tolist() for a in at_rest.to_earth(x, y)] == [x.tolist(), y.tolist()]
    turned = TankPose(0.3, -0.1, math.pi / 2, (0.1, 0.2))  # a quarter turn counter-clockwise, the centre moved
    x_e, y_e = turned.to_earth(x, y)
    np.testing.assert_allclose(x_e, [0.4, 0.4, -0.6], atol=1e-15)
    np.testing.assert_allclose(y_e, [0.1, 1.1, 0.1], atol=1e-15)
    # The inverse is the tank frame the core solves in: r = c + R(theta)^T (X - D - c).
    pose = TankPose(0.02, 0.01, 0.3, (0.5, 0.1))
    x_e, y_e = pose.to_earth(x, y)
    s, c = math.sin(pose.theta_rad), math.cos(pose.theta_rad)
    dx, dy = x_e - pose.x_m - 0.5, y_e - pose.y_m - 0.1
    np.testing.assert_allclose([0.5 + c * dx + s * dy, 0.1 - s * dx + c * dy], [x, y], atol=1e-15)
