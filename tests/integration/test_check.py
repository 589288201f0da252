"""`slosh check` prints the case with the physics and solver values the core will run with, every
`auto` switch decided, and that output read back as a case runs with the same settings."""

from __future__ import annotations

import math
import os
import sys

import pytest
import slosh
import yaml
from helpers import MINIMAL_CASE, run_slosh
from slosh import _core
from slosh.case import load_case, parse_case
from slosh.cli import main
from slosh.run.runner import simulation_of
from slosh.scene import SWITCHES, build_scene

PER_STEP_FIXED = (
    "--set", "physics.stabilisation=per_step", "--set", "solver.time_step.rule=fixed",
    "--set", "solver.time_step.dt_s=0.001",
)  # fmt: skip


def check(capsys, *args: str) -> tuple[dict, str]:
    """`slosh check ARGS`, in this process: the printed case and stderr."""
    assert main(["check", *args]) == 0
    printed = capsys.readouterr()
    return yaml.safe_load(printed.out), printed.err


def keys(tree: object) -> object:
    """The nested keys of a mapping, in order (lists by their items' keys)."""
    if isinstance(tree, dict):
        return [(k, keys(v)) for k, v in tree.items()]
    if isinstance(tree, list):
        return [keys(v) for v in tree]
    return None


@pytest.mark.parametrize("settings", [(), PER_STEP_FIXED], ids=["defaults", "per_step_fixed"])
def test_every_physics_and_solver_value_is_the_one_the_core_runs_with(write_case, capsys, settings):
    path = write_case(MINIMAL_CASE)
    printed, _ = check(capsys, str(path), *settings)
    case = load_case(path, [s for s in settings if s != "--set"])
    assert keys(printed) == keys(case.resolved())  # the structure and the keys as before
    physics, solver, step = printed["physics"], printed["solver"], printed["solver"]["time_step"]
    sim, _ = simulation_of(case)
    core = sim.stats()["params"]  # the settings the core's simulation holds
    for section in (physics, solver, step):
        for key, value in section.items():
            if key == "gravity_m_s2":
                assert value == math.hypot(*core[key]) == 9.81
            elif key in SWITCHES:
                assert value == ("on" if core[key] else "off"), key
            elif key in core and not (key == "dt_s" and step["rule"] == "adaptive"):
                assert value == core[key], key
    nulls = [f"{name}.{k}" for name, s in (("physics", physics), ("solver", solver), ("step", step)) for k in s
             if s[k] is None]  # fmt: skip
    assert nulls == ([] if settings else ["step.dt_s"])  # an adaptive step has no dt_s
    assert (physics["viscosity"], physics["density_smoothing"], physics["surface_tension"]) == ("on", "off", "off")
    if settings:
        assert step["dt_s"] == 0.001 and physics["gamma"] == 0.01 and physics["velocity_smoothing_epsilon"] == 0.2
    else:
        assert physics["particle_shifting_rate_per_s"] == 20.0 and step["acceleration_number"] == 0.25


@pytest.mark.parametrize("settings", [(), PER_STEP_FIXED], ids=["defaults", "per_step_fixed"])
def test_the_output_read_as_a_case_runs_with_the_same_settings(write_case, capsys, tmp_path, settings):
    path = write_case(MINIMAL_CASE)
    printed, _ = check(capsys, str(path), *settings)
    again = parse_case(yaml.safe_dump(printed, sort_keys=False), "checked.yaml", tmp_path)
    before = build_scene(load_case(path, [s for s in settings if s != "--set"]), _core.default_params())
    after = build_scene(again, _core.default_params())
    assert after.params == before.params
    assert {k: after.models[k]["enabled"] for k in SWITCHES} == {k: before.models[k]["enabled"] for k in SWITCHES}


def test_stderr_says_why_each_auto_switch_went_its_way(write_case, tmp_path):
    result = run_slosh("check", str(write_case(MINIMAL_CASE)), "--set", "physics.collision=off", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "physics.viscosity: auto: on: " in result.stderr
    assert "physics.density_smoothing: auto: off: one phase" in result.stderr
    assert "physics.collision" not in result.stderr  # set in the case: no decision to explain
    assert yaml.safe_load(result.stdout)["physics"]["collision"] == "off"
    assert "estimate: about 584 particles" in result.stderr


def test_threads_beyond_the_cpus_print_as_capped(write_case, capsys):
    printed, err = check(capsys, str(write_case(MINIMAL_CASE)), "--threads", "10000")
    cpus = os.cpu_count()
    assert printed["solver"]["threads"] == cpus
    assert f"warning: solver.threads 10000: capped at the machine's {cpus} logical CPUs" in err


def test_without_the_core_the_case_still_checks_and_says_what_is_left_unfilled(write_case, capsys, monkeypatch):
    monkeypatch.delattr(slosh, "_core")
    monkeypatch.setitem(sys.modules, "slosh._core", None)  # import slosh._core now fails
    printed, err = check(capsys, str(write_case(MINIMAL_CASE)))
    assert printed["physics"]["viscosity"] == "auto" and printed["solver"]["ppe_tolerance"] is None
    assert "warning: the compiled solver slosh._core cannot be loaded" in err and "left null" in err
