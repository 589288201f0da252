"""The built-in cases (issue 20): the installed package carries every file of cases/ and the default;
`slosh cases` lists them, `slosh cases copy NAME [DIR]` writes one out to edit, and the case commands
take a built-in name where no such file exists."""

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


def test_cases_lists_each_built_in_case_with_its_title(tmp_path):
    result = run_slosh("cases", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    listed = dict(line.split(None, 1) for line in result.stdout.splitlines())
    titles = {c.stem: yaml.safe_load(c.read_text(encoding="utf-8"))["name"] for c in CASE_FILES}
    assert listed.pop(DEFAULT) == "default three-layer roll (coarse)"
    assert listed == titles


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


def test_copy_writes_the_case_out_to_edit(tmp_path):
    result = run_slosh("cases", "copy", "dam_break", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "dam_break.yaml").read_bytes() == (CASES / "dam_break.yaml").read_bytes()
    result = run_slosh("cases", "copy", DEFAULT, "my/cases", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "wrote my/cases/default.yaml" in result.stderr
    copied = tmp_path / "my" / "cases" / "default.yaml"
    assert yaml.safe_load(copied.read_text(encoding="utf-8"))["name"] == "default three-layer roll (coarse)"
    # The copy is a case file like any other.
    assert run_slosh("check", "my/cases/default.yaml", cwd=tmp_path).returncode == 0


def test_copy_refuses_to_overwrite_without_overwrite(tmp_path):
    edited = tmp_path / "hydrostatic.yaml"
    edited.write_text("# my edits\n")
    result = run_slosh("cases", "copy", "hydrostatic", cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert result.stderr == "error: hydrostatic.yaml exists; give --overwrite to replace it\n"
    assert edited.read_text() == "# my edits\n"
    result = run_slosh("cases", "copy", "hydrostatic", ".", "--overwrite", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert edited.read_bytes() == (CASES / "hydrostatic.yaml").read_bytes()


def test_copy_of_an_unknown_name_exits_2_listing_the_built_in_cases(tmp_path):
    result = run_slosh("cases", "copy", "dam_brake", "out", cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert result.stderr.startswith("error: dam_brake: NAME: no built-in case of that name; the built-in cases are")
    assert all(name in result.stderr for name in builtin_names()), result.stderr
    assert list(tmp_path.iterdir()) == []


def test_copy_into_a_file_exits_2(tmp_path):
    (tmp_path / "notes").write_text("mine\n")
    result = run_slosh("cases", "copy", "dam_break", "notes", cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert result.stderr == "error: notes is not a folder\n"
    assert (tmp_path / "notes").read_text() == "mine\n"
