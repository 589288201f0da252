"""Case files: the full schema parses; bad input gives exit code 2 and names the field."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from helpers import MINIMAL_CASE, run_slosh
from pydantic import ValidationError
from slosh import Case, CaseError, load_case
from slosh.case.fluids import BUILTIN_FLUIDS

FULL_CASE = """\
name: three-layer roll
tank: {length_m: 1.0, height_m: 1.0, baffles: [{x_m: 0.5, height_m: 0.075, thickness_m: 0.01}]}
layers:
  - {fluid: dichloromethane, depth_m: 0.2}
  - {fluid: water, depth_m: 0.2}
  - {fluid: cyclohexane, depth_m: 0.2}
blocks:
  - {fluid: light_oil, x_m: [0.0, 0.146], y_m: [0.6, 0.8]}
fluids:
  light_oil: {density_kg_m3: 700, viscosity_pa_s: 2.0e-3, surface_tension_n_m: 0.025}
interfacial_tension_n_m: {cyclohexane/water: 0.05}
motion:
  - {dof: roll, amplitude_deg: 1.0, omega_rad_s: 1.83, phase_rad: 0.0, center_m: [0.5, 0.0]}
  - {dof: sway, amplitude_m: 0.01, omega_rad_s: 3.62}
  - {dof: heave, amplitude_m: 0.01, frequency_hz: 0.5}
  - {dof: table, file: motion.csv, center_m: [0.5, 0.0]}
ramp: {periods: 2}
resolution: {spacing_m: 5e-3}
time: {end_s: 90.0, probe_interval_s: 0.01, snapshot_interval_s: 0.5}
physics: {viscosity: on, collision: off, surface_tension: auto, density_smoothing: no, viscosity_mean: harmonic}
solver: {ppe_tolerance: 1e-7, ppe_max_iterations: 500, time_step: {rule: fixed, dt_s: 1e-4}, threads: 2}
probes:
  - {name: FS_left, kind: elevation, x_m: 0.01, interface: free_surface}
  - {name: CW_left, kind: elevation, x_m: 0.01, interface: cyclohexane/water}
  - {name: P1, kind: pressure, x_m: 0.995, y_m: 0.05, radius_m: 0.01}
  - {name: front, kind: front}
"""


@pytest.fixture
def full_case(write_case) -> Path:
    path = write_case(FULL_CASE)
    (path.parent / "motion.csv").write_text("t_s,x_m,theta_rad\n0,0,0\n1,0.01,0.02\n")
    return path


def test_full_case_parses_with_yaml_1_1_spellings(full_case: Path):
    case = load_case(full_case)
    assert case.resolution.spacing_m == 5e-3  # "5e-3" is a string in YAML 1.1
    assert case.solver.ppe_tolerance == 1e-7
    assert case.physics.viscosity == "on" and case.physics.collision == "off"  # bare on/off are booleans
    assert case.physics.density_smoothing == "off"
    assert case.motion[2].omega == pytest.approx(3.14159265, rel=1e-8)
    assert case.fluid_table()["light_oil"].density_kg_m3 == 700
    assert case.resolved()["probes"][2]["radius_m"] == 0.01


def test_user_fluid_replaces_a_builtin(write_case):
    text = (
        MINIMAL_CASE + "fluids:\n  water: {density_kg_m3: 998.2, viscosity_pa_s: 1.0e-3, surface_tension_n_m: 0.07}\n"
    )
    assert load_case(write_case(text)).fluid_table()["water"].density_kg_m3 == 998.2
    assert BUILTIN_FLUIDS["water"].density_kg_m3 == 1000.0


def test_probe_intervals_default_to_the_case_wide_one(write_case):
    case = load_case(write_case(MINIMAL_CASE.replace("x_m: 0.1}\n", "x_m: 0.1, interval_s: 0.05}\n")))
    assert [p.interval_s for p in case.probes] == [0.01, 0.05]
    case = load_case(write_case(MINIMAL_CASE), ["time.probe_interval_s=0.02"])
    assert [p.interval_s for p in case.probes] == [0.02, 0.02]
    assert [p["interval_s"] for p in case.resolved()["probes"]] == [0.02, 0.02]


def test_overrides_apply_before_validation(write_case):
    case = load_case(write_case(MINIMAL_CASE), ["layers.0.depth_m=0.15", "solver.time_step.courant=0.1"])
    assert case.layers[0].depth_m == 0.15 and case.solver.time_step.courant == 0.1
    with pytest.raises(CaseError) as err:
        load_case(write_case(MINIMAL_CASE), ["layers.0.depth_m=0.3"])
    assert err.value.issues[0][0] == "layers"


BAD_INPUTS = [
    # (description, text edit, field path the message must name, words of the reason)
    ("malformed yaml", lambda t: t.replace("{length_m: 0.2,", "{length_m: 0.2"), "line 2", "malformed YAML"),
    ("unknown key", lambda t: t.replace("end_s:", "end_time:"), "time.end_time", "unknown key"),
    (
        "negative spacing",
        lambda t: t.replace("spacing_m: 0.01", "spacing_m: -0.01"),
        "resolution.spacing_m",
        "greater than 0",
    ),
    ("zero spacing", lambda t: t.replace("spacing_m: 0.01", "spacing_m: 0"), "resolution.spacing_m", "greater than 0"),
    ("too coarse", lambda t: t.replace("spacing_m: 0.01", "spacing_m: 0.05"), "resolution.spacing_m", "at least 4"),
    ("layer above the lid", lambda t: t.replace("depth_m: 0.1", "depth_m: 0.25"), "layers", "tall tank"),
    (
        "block outside",
        lambda t: t + "blocks:\n  - {fluid: water, x_m: [0.1, 0.3], y_m: [0.0, 0.1]}\n",
        "blocks.0.x_m",
        "outside the tank",
    ),
    ("probe outside", lambda t: t.replace("y_m: 0.02", "y_m: 0.5"), "probes.0.y_m", "outside the tank"),
    ("unknown fluid", lambda t: t.replace("fluid: water", "fluid: mercury"), "layers.0.fluid", "unknown fluid"),
    ("end time zero", lambda t: t.replace("end_s: 0.05", "end_s: 0"), "time.end_s", "greater than 0"),
    ("duplicate probe", lambda t: t.replace("name: FS", "name: P"), "probes.1.name", "used twice"),
    (
        "probe interval zero",
        lambda t: t.replace("x_m: 0.1}\n", "x_m: 0.1, interval_s: 0}\n"),
        "probes.1.interval_s",
        "greater than 0",
    ),
    (
        "probe interval negative",
        lambda t: t.replace("y_m: 0.02}", "y_m: 0.02, interval_s: -0.01}"),
        "probes.0.interval_s",
        "greater than 0",
    ),
    (
        "roll without centre",
        lambda t: t + "motion:\n  - {dof: roll, amplitude_deg: 1.0, omega_rad_s: 1.83}\n",
        "motion.0.center_m",
        "missing",
    ),
    (
        "angle without unit",
        lambda t: t + "motion:\n  - {dof: roll, amplitude: 1.0, omega_rad_s: 1.83, center_m: [0.1, 0]}\n",
        "motion.0.amplitude",
        "amplitude_deg",
    ),
    ("boolean as number", lambda t: t.replace("depth_m: 0.1", "depth_m: yes"), "layers.0.depth_m", "number"),
    (
        "fixed step without dt",
        lambda t: t + "solver: {time_step: {rule: fixed}}\n",
        "solver.time_step",
        "needs dt_s",
    ),
    (
        "acceleration limit on a fixed step",
        lambda t: t + "solver: {time_step: {rule: fixed, dt_s: 0.001, acceleration_number: 0.25}}\n",
        "solver.time_step",
        "acceleration_number is for rule adaptive",
    ),
    (
        "smoothing by share and by rate",
        lambda t: t + "physics: {velocity_smoothing_epsilon: 0.2, velocity_smoothing_rate_per_s: 100}\n",
        "physics",
        "not both",
    ),
    (
        "projection at an unknown place",
        lambda t: t + "physics: {projection_positions: midway}\n",
        "physics.projection_positions",
        "'predicted' or 'start'",
    ),
    (
        "divergence relaxation neither a time nor auto",
        lambda t: t + "physics: {divergence_relaxation_time_s: -0.01}\n",
        "physics.divergence_relaxation_time_s",
        "a time in s (>= 0, 0 for off) or auto, got -0.01",
    ),
    (
        "missing table",
        lambda t: t + "motion:\n  - {dof: table, file: nowhere.csv}\n",
        "motion.0",
        "cannot read motion table",
    ),
    (
        "load probe on an unknown part",
        lambda t: t.replace("x_m: 0.1}\n", "x_m: 0.1}\n  - {name: L, kind: load, parts: [lid]}\n", 1),
        "probes.2.parts.0",
        "'left', 'right', 'bottom', 'roof' or 'baffles'",
    ),
    (
        "load probe's centre far outside the tank",
        lambda t: t.replace("x_m: 0.1}\n", "x_m: 0.1}\n  - {name: L, kind: load, about_m: [5.0, 0.0]}\n", 1),
        "probes.2.about_m",
        "outside [-0.2, 0.4] x [-0.2, 0.4] m",
    ),
    (
        "load probe on baffles in a tank without",
        lambda t: t.replace("x_m: 0.1}\n", "x_m: 0.1}\n  - {name: L, kind: load, parts: [baffles]}\n", 1),
        "probes.2.parts",
        "the tank has no baffles",
    ),
    (
        "pressure statistic unknown",
        lambda t: t.replace("y_m: 0.02}", "y_m: 0.02, statistic: peak}", 1),
        "probes.0.statistic",
        "'sample', 'max' or 'mean'",
    ),
    (
        "sensor of no size",
        lambda t: t.replace("x_m: 0.1, y_m: 0.02}", "x_m: 0.0, y_m: 0.02, size_m: 0}", 1),
        "probes.0.size_m",
        "greater than 0",
    ),
    (
        "sensor off the wall",
        lambda t: t.replace("y_m: 0.02}", "y_m: 0.02, size_m: 0.02}", 1),
        "probes.0.size_m",
        "a sensor lies on a wall",
    ),
]


@pytest.mark.parametrize(("what", "edit", "path", "reason"), BAD_INPUTS, ids=[b[0] for b in BAD_INPUTS])
def test_bad_input_exits_2_naming_the_field(write_case, tmp_path, what, edit, path, reason):
    case = write_case(edit(MINIMAL_CASE))
    result = run_slosh("run", str(case), cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr
    assert result.stderr.startswith(f"error: {case}: {path}"), result.stderr
    assert reason in result.stderr


ROLL = "{dof: roll, amplitude_deg: 1.0, omega_rad_s: 1.83, center_m: [0.1, 0.0]}"


@pytest.mark.parametrize(
    ("motion", "path", "reason"),
    [
        (
            f"motion=[{ROLL}, {{dof: roll, amplitude_deg: 1.0, omega_rad_s: 3.6, center_m: [0.0, 0.0]}}]",
            "motion.1.center_m",
            "every rolling component must turn about the same centre",
        ),
        ("ramp={duration_s: 1.0}", "ramp", "a ramp needs a motion to ramp"),
        ("motion=[{dof: sway, amplitude_m: 0.01}]", "motion.0", "give exactly one of omega_rad_s and frequency_hz"),
        ("motion=[{dof: roll, amplitude_deg: 1.0, omega_rad_s: 1.83}]", "motion.0.center_m", "required"),
        ("probes.0.name=tank_theta_rad", "probes.0.name", "reserved"),
    ],
    ids=["two_roll_centres", "ramp_without_motion", "no_frequency", "roll_without_centre", "reserved_probe_name"],
)
def test_bad_motion_exits_2_naming_the_field(write_case, tmp_path, motion, path, reason):
    case = write_case(MINIMAL_CASE)
    result = run_slosh("check", str(case), "--set", motion, cwd=tmp_path)
    assert result.returncode == 2 and "Traceback" not in result.stderr, result.stderr
    assert f"{path}: " in result.stderr and reason in result.stderr, result.stderr


SCENE_INPUTS = [
    # (description, text edit): checks across fields, which pydantic's field types cannot make
    ("a 0.9 m layer in a 0.2 m tank", lambda t: t.replace("depth_m: 0.1", "depth_m: 0.9")),
    ("too coarse", lambda t: t.replace("spacing_m: 0.01", "spacing_m: 0.05")),
    (
        "unknown fluid and a probe outside",
        lambda t: t.replace("fluid: water", "fluid: mercury").replace("0.02}", "0.5}"),
    ),
    ("sensor off the wall", lambda t: t.replace("y_m: 0.02}", "y_m: 0.02, size_m: 0.02}", 1)),
    ("ramp without motion", lambda t: t + "ramp: {duration_s: 1.0}\n"),
]


@pytest.mark.parametrize(("what", "edit"), SCENE_INPUTS, ids=[s[0] for s in SCENE_INPUTS])
def test_every_way_of_making_a_case_runs_the_scene_checks(write_case, what, edit):
    """`Case(**d)` and `Case.model_validate(d)` refuse what `load_case` refuses: a ValidationError with
    a line error per issue, at the field, with the YAML path's reason."""
    text = edit(MINIMAL_CASE)
    with pytest.raises(CaseError) as from_file:
        load_case(write_case(text))
    data = yaml.safe_load(text)
    for make in (lambda: Case(**data), lambda: Case.model_validate(data)):
        with pytest.raises(ValidationError) as made:
            make()
        issues = [(".".join(map(str, e["loc"])), e["msg"]) for e in made.value.errors()]
        assert issues == from_file.value.issues
        for path, reason in issues:
            assert f"{path}\n  {reason} [type=scene" in str(made.value)


def test_a_case_made_from_a_dict_validates_as_from_its_file(write_case):
    data = yaml.safe_load(MINIMAL_CASE)
    assert Case(**data).resolved() == load_case(write_case(MINIMAL_CASE)).resolved()


def test_ramp_in_periods_needs_a_harmonic_component(write_case):
    case = write_case(MINIMAL_CASE + "motion:\n  - {dof: table, file: motion.csv}\nramp: {periods: 2}\n")
    (case.parent / "motion.csv").write_text("t_s,x_m\n0,0\n1,0.01\n")
    with pytest.raises(CaseError) as err:
        load_case(case)
    assert err.value.issues == [("ramp.periods", "a table has no period: give ramp.duration_s instead")]


def test_bad_override_exits_2(write_case, tmp_path):
    case = write_case(MINIMAL_CASE)
    result = run_slosh("check", str(case), "--set", "layers.3.depth_m=0.1", cwd=tmp_path)
    assert result.returncode == 2 and "--set layers.3.depth_m=0.1" in result.stderr
    result = run_slosh("check", str(case), "--spacing", "-1", cwd=tmp_path)
    assert result.returncode == 2 and "resolution.spacing_m" in result.stderr


def test_missing_file_exits_2(tmp_path):
    result = run_slosh("run", "no_such_case.yaml", cwd=tmp_path)
    assert result.returncode == 2 and "no_such_case.yaml" in result.stderr and "Traceback" not in result.stderr


@pytest.mark.parametrize(
    ("table", "reason"),
    [
        ("t_s,theta_rad\n0,0\n1,0.01\n", "center_m (the roll axis) is required"),
        ("t_s,theta_deg\n0,0\n1,1\n", "header"),
        ("t_s,x_m\n0,0\n0,0.01\n", "strictly increase"),
        ("t_s,x_m\n0,0\n", "at least 2 rows"),
    ],
    ids=["roll_without_axis", "unknown_column", "time_not_increasing", "one_row"],
)
def test_bad_motion_tables(write_case, table, reason):
    case = write_case(MINIMAL_CASE + "motion:\n  - {dof: table, file: motion.csv}\n")
    (case.parent / "motion.csv").write_text(table)
    with pytest.raises(CaseError) as err:
        load_case(case)
    path, message = err.value.issues[0]
    assert path == "motion.0" and reason in message
