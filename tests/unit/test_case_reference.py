"""The case file's reference in Markdown (`slosh.case.reference`): a section per object of the case
file, a row per key with its type, default, range and description, and links that reach a section."""

from __future__ import annotations

import re

from pydantic import BaseModel, Field
from slosh import Case
from slosh.case.reference import reference_markdown

REFERENCE = reference_markdown(Case.model_json_schema())


def rows(section: str) -> dict[str, list[str]]:
    """The table of the section headed `section`, each row's cells by its key."""
    text = REFERENCE.split(f"## `{section}` ", 1)[1].split("\n## ", 1)[0]
    cells = [[c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]] for line in text.splitlines() if line[:3] == "| `"]
    return {row[0].strip("`"): row[1:] for row in cells}


def test_every_key_of_every_object_has_a_row():
    schema = Case.model_json_schema()
    headings = re.findall(r"^## (.*) \{#", REFERENCE, re.MULTILINE)
    assert len(headings) == 1 + len(schema["$defs"])  # the top level and each object once
    table = rows("physics")
    assert list(table) == list(schema["$defs"]["Physics"]["properties"])


def test_a_row_gives_the_type_default_range_and_description():
    assert rows("tank")["length_m"] == ["number", "required", "> 0", "inner length, m"]
    assert rows("time")["probe_interval_s"][:3] == ["number", "`0.01`", "> 0"]
    physics = rows("physics")
    assert physics["gamma"][:3] == ["number or null", "`null`", ">= 0, < 1"]
    assert physics["stabilisation"][:2] == ["`per_step` or `per_unit_time`", "`per_unit_time`"]
    assert physics["divergence_relaxation_time_s"][:3] == ["number or `auto` or null", "`null`", ">= 0"]
    assert rows("solver")["threads"][:3] == ["integer or null", "`null`", ">= 0"]
    assert rows("solver")["time_step"][:2] == ["[object](#solver-time-step)", "its keys' defaults"]
    # A union member's tag comes first, before the keys of its base class.
    assert list(rows("motion[] (dof: roll)"))[:2] == ["dof", "omega_rad_s"]


def test_a_union_lists_its_members_in_order_each_linking_to_its_section():
    motion = rows("motion[] (dof: sway)")
    assert motion["amplitude_m"][:3] == ["number", "required", "> 0"]
    top = REFERENCE.split("## `tank`", 1)[0]
    assert "list of object by `dof`: [sway](#motion-dof-sway), [heave](#motion-dof-heave), " in top


def test_every_link_reaches_a_section():
    anchors = set(re.findall(r"\{#([a-z0-9-]+)\}$", REFERENCE, re.MULTILINE))
    links = set(re.findall(r"\]\(#([^)]+)\)", REFERENCE))
    assert links and links <= anchors, links - anchors


def test_a_cell_keeps_its_bars_and_opens_no_html_tag():
    top = REFERENCE.split("## `tank`", 1)[0]
    assert "Antonov's rule \\|sigma_a - sigma_b\\|" in top
    assert "runs/&lt;name as a slug>" in top


class Point(BaseModel):
    x_m: float = Field(description="x, m")


class Segment(BaseModel):
    start: Point
    end: Point = Field(description="the other end")


def test_an_object_met_twice_has_one_section_which_both_link_to():
    text = reference_markdown(Segment.model_json_schema())
    assert text.count("## `start` {#start}") == 1 and "## `end`" not in text
    assert text.count("[object](#start)") == 2
