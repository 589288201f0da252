"""`slosh schema` prints the case file's JSON Schema, Case's own, with its ranges in JSON Schema's
keywords; `--markdown` prints the reference the documentation site's case-file page shows."""

from __future__ import annotations

import json

from helpers import run_slosh
from slosh import Case
from slosh.case.reference import reference_markdown

PYDANTIC_BOUNDS = {"gt", "ge", "lt", "le"}
"""pydantic's names for the bounds, which a schema reader does not know (it reads exclusiveMinimum, ...)."""


def keys_in(node):
    """Every key of every mapping in a JSON document, nested ones included, with its value."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield key, value
            yield from keys_in(value)
    elif isinstance(node, list):
        for value in node:
            yield from keys_in(value)


def test_schema_prints_the_case_files_json_schema(tmp_path):
    result = run_slosh("schema", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    schema = json.loads(result.stdout)
    assert schema == Case.model_json_schema()
    assert schema["title"] == "Case" and schema["additionalProperties"] is False
    assert schema["required"] == ["name", "tank", "resolution", "time"]
    tank = schema["$defs"]["Tank"]["properties"]
    assert tank["length_m"] == {"description": "inner length, m", "exclusiveMinimum": 0, "type": "number",
                                "title": "Length M"}  # fmt: skip
    assert schema["$defs"]["Time"]["properties"]["probe_interval_s"]["default"] == 0.01
    gamma = schema["$defs"]["Physics"]["properties"]["gamma"]["anyOf"][0]
    assert (gamma["minimum"], gamma["exclusiveMaximum"]) == (0, 1)
    assert not PYDANTIC_BOUNDS & {key for key, value in keys_in(schema["$defs"]) if not isinstance(value, dict)}


def test_every_key_of_the_case_file_has_a_description():
    # The reference page's description column: each key but a union member's tag (`dof`, `kind`).
    schema = Case.model_json_schema()
    missing = [
        f"{name}.{key}"
        for name, model in [("Case", schema), *schema["$defs"].items()]
        for key, prop in model["properties"].items()
        if "const" not in prop and not prop.get("description")
    ]
    assert not missing, missing


def test_schema_markdown_prints_the_reference(tmp_path):
    result = run_slosh("schema", "--markdown", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout == reference_markdown(Case.model_json_schema())
    assert "| `spacing_m` | number | required | > 0 | initial particle spacing l0, m;" in result.stdout
