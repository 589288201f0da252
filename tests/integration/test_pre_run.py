"""The pre-run report of `slosh run`: the numbers of `slosh.theory.modes`, hand-computed Bond and Atwood
numbers and particle counts, printed before stepping and kept in run.json under `pre_run`."""

from __future__ import annotations

import json
import math

import pytest
from helpers import MINIMAL_CASE, run_slosh
from slosh.case import load_case
from slosh.cli import main
from slosh.theory.modes import natural_modes, stack
from slosh.theory.pre_run_checks import pre_run_warnings, warning_line

G = 9.81
L, SPACING = 0.2, 0.01
# Bottom to top: a heavy solvent, water, a light oil; tensions given, so Bo needs no estimate.
THREE_LAYERS = f"""\
name: three layers
tank: {{length_m: {L}, height_m: 0.25}}
layers:
  - {{fluid: dichloromethane, depth_m: 0.05}}
  - {{fluid: water, depth_m: 0.04}}
  - {{fluid: cyclohexane, depth_m: 0.06}}
interfacial_tension_n_m: {{cyclohexane/water: 0.05, water/dichloromethane: 0.028}}
motion:
  - {{dof: sway, amplitude_m: 0.001, omega_rad_s: 6.0}}
  - {{dof: roll, amplitude_deg: 0.5, omega_rad_s: 3.0, center_m: [0.1, 0.0]}}
  - {{dof: heave, amplitude_m: 0.001, omega_rad_s: 20.0}}
ramp: {{periods: 1}}
resolution: {{spacing_m: {SPACING}}}
time: {{end_s: 0.005}}
"""


@pytest.fixture(scope="module")
def three_layer_run(tmp_path_factory):
    """(case, run.json, stderr) of a few steps of THREE_LAYERS."""
    tmp_path = tmp_path_factory.mktemp("pre_run")
    (tmp_path / "case.yaml").write_text(THREE_LAYERS)
    done = run_slosh("run", "case.yaml", "--out", "out", cwd=tmp_path)
    assert done.returncode == 0, done.stderr  # the warnings stop nothing
    record = json.loads((tmp_path / "out" / "run.json").read_text())
    return load_case(tmp_path / "case.yaml"), record, done.stderr


def test_warnings_go_to_stderr_and_run_json_and_slosh_check_prints_the_same(three_layer_run, capsys):
    case, record, stderr = three_layer_run
    warnings = record["pre_run"]["warnings"]
    # Ends inside its one-period ramp; 5, 4 and 6 particles across layers that need 8 for their internal modes.
    assert [(w["check"], w["field"]) for w in warnings] == [
        ("steady_state", "time.end_s"), ("thin_layer", "layers.0.depth_m"),
        ("thin_layer", "layers.1.depth_m"), ("thin_layer", "layers.2.depth_m"),
    ]  # fmt: skip
    assert warnings == pre_run_warnings(case)
    lines = [warning_line(w) for w in warnings]
    assert all(line in stderr.splitlines() for line in lines)
    assert main(["check", case.source]) == 0
    assert [line for line in capsys.readouterr().err.splitlines() if line in lines] == lines


def test_nearest_modes_are_those_of_slosh_modes(three_layer_run):
    case, record, _ = three_layer_run
    # Every mode the particles carry: wavelength 2 L / n down to two spacings.
    modes = natural_modes(stack(case), round(L / SPACING))
    excitation = record["pre_run"]["excitation"]
    assert [(e["component"], e["dof"], e["omega_rad_s"]) for e in excitation] == [
        (0, "sway", 6.0), (1, "roll", 3.0), (2, "heave", 20.0),
    ]  # fmt: skip
    for e, (multiple, forced) in zip(excitation, [(1, {1}), (1, {1}), (2, {0, 1})], strict=True):
        assert [m["branch"] for m in e["nearest_modes"]] == [0, 1, 2]
        for got in e["nearest_modes"]:
            branch = [m for m in modes if m.branch == got["branch"] and m.n % 2 in forced]
            best = min(branch, key=lambda m: abs(multiple * m.omega_rad_s - e["omega_rad_s"]))
            assert (got["n"], got["omega_n_rad_s"]) == (best.n, best.omega_rad_s)
            assert got["omega_over_omega_n"] == e["omega_rad_s"] / best.omega_rad_s


def test_bond_atwood_and_particles_across_by_hand(three_layer_run):
    _, record, _ = three_layer_run
    report = record["pre_run"]
    by_name = {i["interface"]: i for i in report["interfaces"]}
    assert list(by_name) == ["free_surface", "water/dichloromethane", "cyclohexane/water"]
    # Bo = delta_rho g L^2 / sigma; At = (rho_lower - rho_upper) / (rho_lower + rho_upper); no air phase.
    expected = {
        "free_surface": (780.0 * G * L**2 / 0.0247, 1.0),
        "cyclohexane/water": (220.0 * G * L**2 / 0.05, 220.0 / 1780.0),
        "water/dichloromethane": (300.0 * G * L**2 / 0.028, 300.0 / 2300.0),
    }
    for name, (bond, atwood) in expected.items():
        assert by_name[name]["bond_number"] == pytest.approx(bond, rel=1e-12)
        assert by_name[name]["atwood_number"] == pytest.approx(atwood, rel=1e-12)
    assert by_name["free_surface"]["fluid"] == "cyclohexane"
    assert report["thinnest_layer"] == {"layer": 1, "fluid": "water", "depth_m": 0.04, "particles_across": 4.0}
    assert report["linear_theory"] is None


def test_auto_decisions_are_the_run_summary_s(three_layer_run):
    _, record, stderr = three_layer_run
    auto = record["pre_run"]["auto_models"]
    assert set(auto) == {"viscosity", "collision", "density_smoothing", "surface_tension"}
    for key, decision in auto.items():
        assert decision == {"enabled": record["models"][key]["enabled"], "why": record["models"][key]["why"]}
        assert f"{key}: {decision['why']}" in stderr
    # Printed before the first step, after the run header.
    header, report = stderr.split("\n", 1)
    assert header.startswith("slosh ") and "sway 6 rad/s, resonant at omega = omega_n, odd n" in report
    assert "heave 20 rad/s, resonant at omega = 2 omega_n, any n (parametric)" in report
    assert "cyclohexane/water Bo = 1.73e+03, At = 0.1236" in report
    assert "thinnest layer: layers.1 (water, 0.04 m), 4 particles across" in report


def test_a_tank_at_rest_prints_no_excitation(write_case, tmp_path):
    done = run_slosh("run", str(write_case(MINIMAL_CASE)), "--out", "out", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    report = json.loads((tmp_path / "out" / "run.json").read_text())["pre_run"]
    assert report["excitation"] == [] and "rad/s" not in done.stderr
    assert report["warnings"] == [] and "warning" not in done.stderr
    assert report["interfaces"][0]["bond_number"] == pytest.approx(1000.0 * G * 0.2**2 / 0.0727)
    assert report["thinnest_layer"]["particles_across"] == pytest.approx(10.0)


def test_a_case_outside_linear_theory_says_why(write_case, tmp_path):
    """Heavy over light: no modes, a negative Atwood number, and the run still goes."""
    case = (
        MINIMAL_CASE.replace(
            "  - {fluid: water, depth_m: 0.1}",
            "  - {fluid: cyclohexane, depth_m: 0.05}\n  - {fluid: water, depth_m: 0.05}",
        )
        + "motion:\n  - {dof: sway, amplitude_m: 0.001, omega_rad_s: 5.0}\n"
    )
    done = run_slosh("run", str(write_case(case)), "--out", "out", "--end-time", "0.005", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    report = json.loads((tmp_path / "out" / "run.json").read_text())["pre_run"]
    assert report["excitation"][0]["nearest_modes"] == []
    assert "densities increasing downward" in report["linear_theory"] and "no linear modes" in done.stderr
    assert report["interfaces"][1]["atwood_number"] == pytest.approx((780.0 - 1000.0) / 1780.0)
    assert math.isfinite(report["interfaces"][1]["bond_number"])
