"""The built-in cases (issue 20): the installed package carries every file of cases/ and the default,
and the case commands take a built-in name where no such file exists."""

from __future__ import annotations

import json

import pytest
import yaml
from helpers import CASES, MINIMAL_CASE, run_slosh
from slosh.case.builtin import DEFAULT, builtin_names, builtin_path

CASE_FILES = sorted(CASES.glob("*.yaml"))


def test_the_installed_package_carries_every_case_of_cases_unchanged():
    assert builtin_names() == sorted([*(c.stem for c in CASE_FILES), DEFAULT])
    for case in CASE_FILES:
        with builtin_path(case.stem) as shipped:
            assert shipped.read_bytes() == case.read_bytes(), f"copy cases/{case.name} into python/slosh/cases/"


@pytest.mark.parametrize("command", [["check"], ["modes", "--json"]])
def test_a_built_in_name_reads_that_case(tmp_path, command):
    by_name = run_slosh(*command, "three_layer_roll", cwd=tmp_path)
    by_path = run_slosh(*command, str(CASES / "three_layer_roll.yaml"), cwd=tmp_path)
    assert by_name.returncode == 0 == by_path.returncode, by_name.stderr
    assert by_name.stdout == by_path.stdout


def test_a_built_in_case_runs_by_name(tmp_path):
    result = run_slosh("run", "hydrostatic", "--end-time", "0.002", "--out", "out", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    record = json.loads((tmp_path / "out" / "run.json").read_text())
    assert record["status"] == "completed" and record["case"]["name"] == "hydrostatic"
    with builtin_path("hydrostatic") as shipped:
        assert record["case_file"] == str(shipped)


def test_a_file_of_that_name_comes_first_and_a_folder_does_not(tmp_path):
    (tmp_path / "dam_break").write_text(MINIMAL_CASE)
    result = run_slosh("check", "dam_break", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert yaml.safe_load(result.stdout)["name"] == "small tank"
    (tmp_path / "dam_break").unlink()
    (tmp_path / "dam_break").mkdir()  # e.g. the --out of an earlier run named after its case
    result = run_slosh("check", "dam_break", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert yaml.safe_load(result.stdout)["name"] == "dam break"


@pytest.mark.parametrize(
    "command", [["run"], ["check"], ["modes"], ["sweep", "--vary", "time.end_s=0.01,0.02"]], ids=lambda c: c[0]
)
def test_an_unknown_case_exits_2_naming_it_and_listing_the_built_in_cases(tmp_path, command):
    result = run_slosh(command[0], "dam_brake", *command[1:], cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr
    assert result.stderr.startswith("error: dam_brake: CASE: no such file, and no built-in case of that name")
    assert all(name in result.stderr for name in builtin_names()), result.stderr
    assert list(tmp_path.iterdir()) == []
