"""A typo must not take down a shared node (issue 19, items 6 and 7): every unbounded input is
bounded or refused with exit 2 naming it, and a motion table's errors never quote its content."""

from __future__ import annotations

import json
import os

import pytest
from helpers import CASES, MINIMAL_CASE, run_slosh
from slosh import load_case
from slosh.case.size import particle_estimate


def refused(result, *words: str) -> None:
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr and all(w in result.stderr for w in words), result.stderr


def test_a_motion_table_that_is_a_device_is_not_read(write_case, tmp_path):
    case = write_case(MINIMAL_CASE + "motion:\n  - {dof: table, file: /dev/zero}\n")
    refused(run_slosh("check", str(case), cwd=tmp_path, timeout=30), "motion.0", "not a regular file")


@pytest.mark.parametrize(
    ("table", "reason"),
    [("t_s,x_m\n0,hunter2\n1,0\n", "row 2 is not 2 numbers"), ("hunter2,x_m\n0,1\n1,0\n", "its header row must name")],
    ids=["a cell", "the header"],
)
def test_a_motion_tables_error_never_quotes_its_content(write_case, tmp_path, table, reason):
    (tmp_path / "motion.csv").write_text(table)
    case = write_case(MINIMAL_CASE + "motion:\n  - {dof: table, file: motion.csv}\n")
    result = run_slosh("check", str(case), cwd=tmp_path)
    refused(result, "motion.0", reason)
    assert "hunter2" not in result.stderr


def test_more_threads_than_cpus_are_capped_with_a_warning(write_case, tmp_path):
    case = write_case(MINIMAL_CASE)
    result = run_slosh("run", str(case), "--threads", "10000", "--out", "out", cwd=tmp_path, timeout=60)
    assert result.returncode == 0, result.stderr
    cpus = os.cpu_count()
    assert f"warning: solver.threads 10000: capped at the machine's {cpus} logical CPUs" in result.stderr
    assert json.loads((tmp_path / "out" / "run.json").read_text())["models"]["threads"]["used"] == cpus


def test_a_sweep_of_too_many_points_is_refused_at_once(write_case, tmp_path):
    case = write_case(MINIMAL_CASE)
    one = run_slosh("sweep", str(case), "--vary", "time.end_s=1:2:100000000", cwd=tmp_path, timeout=30)
    refused(one, "--vary time.end_s=1:2:100000000", "at most 10000 points")
    grid = ("--vary", "time.end_s=1:2:200", "--vary", "layers.0.depth_m=0.05:0.1:200")
    refused(run_slosh("sweep", str(case), *grid, cwd=tmp_path, timeout=30), "40000 points over the axes")


def test_too_many_modes_are_refused(write_case, tmp_path):
    result = run_slosh("modes", str(write_case(MINIMAL_CASE)), "--modes", "100000000", cwd=tmp_path, timeout=30)
    refused(result, "--modes", "at most 1000")


def test_a_problem_too_large_is_refused_naming_both_numbers(write_case, tmp_path):
    case = write_case(MINIMAL_CASE)
    for command in ("check", "run"):
        result = run_slosh(command, str(case), "--spacing", "1e-5", cwd=tmp_path, timeout=30)
        refused(result, "resolution.spacing_m", "about 200,320,064 particles, above the limit of 5,000,000")
    low = run_slosh("run", str(case), "--max-particles", "100", cwd=tmp_path, timeout=30)
    refused(low, "above the limit of 100 (--max-particles)")
    assert not (tmp_path / "runs").exists()
    check = run_slosh("check", str(case), cwd=tmp_path)
    assert check.returncode == 0 and "estimate: about 584 particles" in check.stderr


def test_the_estimate_is_the_particles_the_tank_builds(tmp_path):
    result = run_slosh("run", str(CASES / "hydrostatic.yaml"), "--end-time", "0.01", "--out", "out", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    built = json.loads((tmp_path / "out" / "run.json").read_text())["particles"]["total"]
    # Within 1% (exact for a layered tank at the default radii, whose walls are four layers deep).
    assert particle_estimate(load_case(CASES / "hydrostatic.yaml")) == pytest.approx(built, rel=0.01)


def test_a_fixed_step_beyond_the_flows_limit_and_a_drifting_volume_are_warned_of(write_case, tmp_path):
    # Issue 19, item 10: the earlier per-step scheme on a fixed step 1.3 times the flow's limit loses
    # 7% of the water's volume in 2 s, silently before.
    case = write_case(MINIMAL_CASE)
    sets = ["physics.stabilisation=per_step", "solver.time_step.rule=fixed", "solver.time_step.dt_s=0.01"]
    args = [arg for s in sets for arg in ("--set", s)]
    result = run_slosh("run", str(case), *args, "--end-time", "2.0", "--out", "out", cwd=tmp_path, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "warning: solver.time_step.dt_s 0.01 s is 1.3 times the longest step the flow allows" in result.stderr
    assert "warning: the water phase's volume has drifted by +7" in result.stderr
    record = json.loads((tmp_path / "out" / "run.json").read_text())
    assert record["drift"]["water"]["volume"] == pytest.approx(0.072, abs=0.01)
    assert record["fixed_step_check"]["stable_dt_s"] == pytest.approx(0.00798, rel=0.01)
    # At the defaults: no warning, and the volume within 0.5%.
    quiet = run_slosh("run", str(case), "--end-time", "1.0", "--out", "quiet", cwd=tmp_path, timeout=120)
    assert "warning" not in quiet.stderr
    assert abs(json.loads((tmp_path / "quiet" / "run.json").read_text())["drift"]["water"]["volume"]) < 0.005


def test_an_advances_solver_figures_are_its_own(tmp_path):
    # Issue 19: cg_iterations_max was the maximum since the start, not over the advance's steps.
    from slosh.case import parse_case
    from slosh.run.runner import simulation_of

    # Jacobi: the first solve, from zero pressure, takes many more iterations than the warm-started later ones.
    case = parse_case(MINIMAL_CASE, "case.yaml", tmp_path, ["solver.ppe_preconditioner=jacobi"])
    sim, _ = simulation_of(case)
    first = sim.advance(steps=3)
    one = sim.advance(steps=1)
    assert one["cg_iterations_max"] == one["cg_iterations_mean"] < first["cg_iterations_max"]
