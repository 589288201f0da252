"""The pre-run report's warnings (slosh.theory.pre_run_checks): a run too short for a steady state, a
probe in the first particle column or row, a layer too thin for its internal modes; figures by hand."""

from __future__ import annotations

import math
import warnings as python_warnings

import numpy as np
import pytest
from helpers import MINIMAL_CASE, SWAYING_CASE
from slosh.case import parse_case
from slosh.theory.damping import laminar_damping_ratio
from slosh.theory.modes import stack, wave_modes
from slosh.theory.pre_run_checks import pre_run_warnings, ramp_leftover, slowest_transient, warning_line

SWAY = "motion:\n  - {dof: sway, amplitude_m: 0.001, omega_rad_s: 5.0}\n"  # period 1.257 s
THREE_LAYERS = """\
name: three layers
tank: {length_m: 0.2, height_m: 0.25}
layers:
  - {fluid: dichloromethane, depth_m: 0.05}
  - {fluid: water, depth_m: 0.04}
  - {fluid: cyclohexane, depth_m: 0.08}
resolution: {spacing_m: 0.01}
time: {end_s: 0.005}
"""


def case_of(text: str, *overrides: str):
    return parse_case(text, "case.yaml", ".", list(overrides))


def warnings(text: str, *overrides: str, check: str | None = None) -> list[dict[str, str]]:
    return [w for w in pre_run_warnings(case_of(text, *overrides)) if check is None or w["check"] == check]


def test_a_tank_at_rest_with_probes_off_the_walls_warns_of_nothing():
    assert warnings(MINIMAL_CASE) == []


def test_a_run_ending_inside_the_ramp_says_so():
    (w,) = warnings(MINIMAL_CASE + SWAY + "ramp: {duration_s: 2.0}\n", "time.end_s=1.5", check="steady_state")
    assert w["field"] == "time.end_s"
    assert "the run ends at 1.5 s, inside the motion's ramp (until 2 s)" in w["message"]
    assert warning_line(w) == f"warning: time.end_s: {w['message']}"


def test_fewer_than_three_drive_periods_after_the_ramp_give_the_end_time_that_has_them():
    (w,) = warnings(MINIMAL_CASE + SWAY + "ramp: {periods: 2}\n", "time.end_s=5.0", check="steady_state")
    period = 2 * math.pi / 5.0
    # 5 s less the ramp's 2 periods leaves 1.98 periods; analyze needs 3.
    assert f"the run ends {5.0 - 2 * period:.3g} s after the motion's ramp (until {2 * period:.4g} s)" in w["message"]
    assert f"give time.end_s >= {5 * period:.4g}" in w["message"]


def test_the_ramp_leaves_the_fourier_transform_of_its_rate():
    # |integral of r'(t) exp(i d t) dt| over the ramp, r = (1 - cos(pi t / T)) / 2, by quadrature.
    ramp_s = 2.0
    t = np.linspace(0.0, ramp_s, 200001)
    rate = np.pi / (2 * ramp_s) * np.sin(np.pi * t / ramp_s)
    for detuning in (0.0, 0.5, np.pi / ramp_s, -3.0, 10.0):
        integrand = rate * np.exp(1j * detuning * t)
        quadrature = abs(np.sum((integrand[1:] + integrand[:-1]) / 2 * np.diff(t)))
        assert ramp_leftover(detuning, ramp_s) == pytest.approx(quadrature, rel=1e-6, abs=1e-9)
    assert ramp_leftover(4.0, 0.0) == 1.0  # an abrupt start
    assert ramp_leftover(np.pi / ramp_s, ramp_s) == pytest.approx(np.pi / 4)


def test_the_slowest_transient_is_the_forced_mode_s_laminar_decay_by_hand():
    case = case_of(SWAYING_CASE.replace("glycerol solution, depth", "water, depth"))
    slowest = slowest_transient(case)
    layers, ramp_s = stack(case), 2 * 2 * math.pi / 8.0
    mode = wave_modes(layers, 1)[0]
    zeta = laminar_damping_ratio(layers, mode)
    leftover = ramp_leftover(mode.omega_rad_s - 8.0, ramp_s)
    assert (slowest.mode.n, slowest.mode.branch, slowest.drive_rad_s) == (1, 0, 8.0)
    assert slowest.decay_s == pytest.approx(1 / (zeta * mode.omega_rad_s), rel=1e-12)
    assert slowest.settling_s == pytest.approx(slowest.decay_s * math.log(leftover / 0.05), rel=1e-12)


def test_a_forced_response_that_has_not_settled_is_warned_of_and_one_that_has_is_not():
    # helpers.SWAYING_CASE: in about 85% glycerol the free transient dies within the 15 s run, and a
    # steady state is found; in water the one-period first harmonics still swing at 15 s (measured).
    assert warnings(SWAYING_CASE, check="steady_state") == []
    water = SWAYING_CASE.replace("glycerol solution, depth", "water, depth")
    (w,) = warnings(water, check="steady_state")
    slowest = slowest_transient(case_of(water))
    ramp_s = 2 * 2 * math.pi / 8.0
    assert f"the n = 1 mode of branch 0 ({slowest.mode.omega_rad_s:.4g} rad/s, driven at 8)" in w["message"]
    assert f"{slowest.leftover:.0%} of its forced response" in w["message"]
    assert f"by 1/e every {slowest.decay_s:.3g} s" in w["message"]
    assert f"only at t = {ramp_s + slowest.settling_s:.4g} s" in w["message"]


def test_a_table_or_a_scene_outside_linear_theory_has_only_the_ramp_checked(write_case):
    table = MINIMAL_CASE + "motion:\n  - {dof: table, file: motion.csv}\nramp: {duration_s: 1.0}\n"
    path = write_case("t_s,x_m\n0,0\n10,0.01\n", "motion.csv")
    assert warnings(table.replace("motion.csv", str(path)), "time.end_s=2.0") == []
    (w,) = warnings(table.replace("motion.csv", str(path)), "time.end_s=0.5")
    assert "inside the motion's ramp" in w["message"]
    blocks = MINIMAL_CASE + SWAY + "blocks:\n  - {fluid: water, x_m: [0.0, 0.05], y_m: [0.1, 0.15]}\n"
    assert warnings(blocks, "time.end_s=10.0") == []


@pytest.mark.parametrize(
    ("probe", "spacing", "clearance"),
    [
        ("{name: P, kind: pressure, x_m: 0.05, y_m: 0.02}", 0.025, 0.02),  # the first row
        ("{name: P, kind: pressure, x_m: 0.195, y_m: 0.1}", 0.01, 0.005),  # the last column
        ("{name: P, kind: pressure, x_m: 0.11, y_m: 0.05}", 0.01, 0.005),  # beside a baffle's face
        ("{name: P, kind: pressure, x_m: 0.1, y_m: 0.065}", 0.01, 0.005),  # above its top
        ("{name: E, kind: elevation, x_m: 0.0}", 0.01, 0.0),
        ("{name: E, kind: elevation, x_m: 0.094}", 0.01, 0.001),
    ],
)
def test_a_probe_within_one_spacing_of_a_wall_is_warned_of(probe, spacing, clearance):
    baffle = "tank: {length_m: 0.2, height_m: 0.2, baffles: [{x_m: 0.1, height_m: 0.06, thickness_m: 0.01}]}"
    text = MINIMAL_CASE.replace("tank: {length_m: 0.2, height_m: 0.2}", baffle)
    text = text.replace("  - {name: P, kind: pressure, x_m: 0.1, y_m: 0.02}\n", "").replace("x_m: 0.1}", "x_m: 0.03}")
    (w,) = warnings(text + f"  - {probe}\n", f"resolution.spacing_m={spacing}")
    kind = "pressure" if "pressure" in probe else "elevation"
    assert w["check"] == "probe_at_wall" and w["field"] == "probes.1"
    assert f"{kind} probe {probe[7]!r} is {clearance:.3g} m from a wall, in the first particle" in w["message"]
    assert f"move it at least one spacing ({spacing:g} m) off the wall" in w["message"]
    assert ("sensor on the wall (size_m)" in w["message"]) == (kind == "pressure")


def test_a_probe_one_spacing_off_the_wall_and_a_wall_sensor_are_not():
    # MINIMAL_CASE's pressure probe is 0.02 m above the bottom: two spacings, and one at 0.02 m.
    assert warnings(MINIMAL_CASE, "resolution.spacing_m=0.02") == []
    sensor = "  - {name: S, kind: pressure, x_m: 0.0, y_m: 0.05, size_m: 0.02}\n"
    assert warnings(MINIMAL_CASE + sensor) == []


def test_layers_thinner_than_the_internal_modes_need_are_warned_of_when_something_moves():
    assert warnings(THREE_LAYERS, check="thin_layer") == []  # at rest: no internal wave to resolve
    found = warnings(THREE_LAYERS + SWAY, check="thin_layer")
    # 5, 4 and 8 particles deep: the two below 8 per layer.
    assert [w["field"] for w in found] == ["layers.0.depth_m", "layers.1.depth_m"]
    assert "the water layer (0.04 m) is 4 particles deep at spacing 0.01 m" in found[1]["message"]
    assert "within 3% from 8 particles per layer" in found[1]["message"]
    assert '(docs/validation.md, "Internal mode, free decay"' in found[1]["message"]
    assert found[1]["message"].endswith("use spacing_m <= 0.005")
    wave = THREE_LAYERS.replace("depth_m: 0.04}", "depth_m: 0.04, wave: {mode: 1, amplitude_m: 0.005}}")
    assert len(warnings(wave, check="thin_layer")) == 2


def test_adjacent_layers_of_one_fluid_count_as_one_and_one_liquid_has_no_internal_mode():
    split = THREE_LAYERS.replace(
        "  - {fluid: dichloromethane, depth_m: 0.05}\n",
        "  - {fluid: dichloromethane, depth_m: 0.05}\n  - {fluid: dichloromethane, depth_m: 0.04}\n",
    )
    assert [w["field"] for w in warnings(split + SWAY, check="thin_layer")] == ["layers.2.depth_m"]
    assert warnings(MINIMAL_CASE + SWAY, "resolution.spacing_m=0.02", check="thin_layer") == []


def test_inviscid_liquids_never_settle_and_say_so():
    two = MINIMAL_CASE.replace(
        "  - {fluid: water, depth_m: 0.1}", "  - {fluid: a, depth_m: 0.05}\n  - {fluid: b, depth_m: 0.05}"
    )
    inviscid = "fluids:\n  a: {density_kg_m3: 1000, viscosity_pa_s: 0, surface_tension_n_m: 0}\n"
    inviscid += "  b: {density_kg_m3: 800, viscosity_pa_s: 0, surface_tension_n_m: 0}\n"
    with python_warnings.catch_warnings():
        python_warnings.simplefilter("error")  # no 0 / 0 between the inviscid layers' Stokes layers
        (w,) = warnings(two + SWAY + inviscid, "time.end_s=10.0", "resolution.spacing_m=0.005", check="steady_state")
    assert "has no laminar damping (its liquids have no viscosity)" in w["message"]
    assert "never decays, and no response is steady" in w["message"]
