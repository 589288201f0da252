"""Every case key reaches the core, and the core takes nothing a case cannot set (issue 17's
parameter vocabulary). Both sides are read from themselves: the case keys and their ranges from the
pydantic schema, the core's parameters from `_core.default_params()`. Each key is set, in turn, to
values its schema allows, and the core parameters (or the `auto` decisions) it changes are
collected; no table of names is kept here."""

from __future__ import annotations

from typing import Any

import pytest
from slosh import CaseError, _core, load_case
from slosh.case import Physics, Solver, TimeStep
from slosh.scene import core_params

# Two layers, so that the multiphase parameters mean something.
TWO_LAYERS = """\
name: two layers
tank: {length_m: 0.4, height_m: 0.3}
layers:
  - {fluid: dichloromethane, depth_m: 0.05}
  - {fluid: water, depth_m: 0.05}
resolution: {spacing_m: 0.01}
time: {end_s: 0.05}
"""
BESIDE = {
    "solver.time_step.dt_s": ["solver.time_step.rule=fixed"],
    "solver.time_step.rule": ["solver.time_step.dt_s=0.001"],
}
"""Keys the schema takes only together with another: set with each candidate value."""
UNDER = {
    "physics.free_surface_tension": ["physics.surface_tension=on"],
    "physics.surface_tension_radius": ["physics.surface_tension=on"],
}
"""Keys that act only under another setting: it is in the base case as well."""


def candidates(prop: dict[str, Any]) -> list[str]:
    """Values the schema allows for one property, as override strings (`auto` and None aside)."""
    values: list[str] = []
    for branch in prop.get("anyOf", [prop]):
        if "enum" in branch:
            values += [str(v) for v in branch["enum"]]
        elif branch.get("const") is not None:
            values.append(str(branch["const"]))
        elif branch.get("type") in ("number", "integer"):
            low = branch.get("minimum", branch.get("exclusiveMinimum", 0.0))
            high = branch.get("maximum", branch.get("exclusiveMaximum", low + 10.0))
            inside = [low + share * (high - low) for share in (0.37, 0.81)]
            values += [str(round(v)) if branch["type"] == "integer" else f"{v:.6g}" for v in inside]
    return values


def case_keys() -> dict[str, dict[str, Any]]:
    """Every scalar key of the case's physics and solver sections, with its schema."""
    keys = {}
    for prefix, model in (("physics", Physics), ("solver", Solver), ("solver.time_step", TimeStep)):
        for name, prop in model.model_json_schema()["properties"].items():
            if "$ref" not in prop:
                keys[f"{prefix}.{name}"] = prop
    return keys


def reached(path, key: str, prop: dict[str, Any]) -> set[str]:
    """The core parameters (and `models.<name>` decisions) some allowed value of `key` changes."""
    base_overrides = UNDER.get(key, [])
    base_params, base_models = core_params(load_case(path, base_overrides), _core.default_params())
    changed: set[str] = set()
    for value in candidates(prop):
        try:
            case = load_case(path, [*base_overrides, *BESIDE.get(key, []), f"{key}={value}"])
        except CaseError:
            continue
        params, models = core_params(case, _core.default_params())
        changed |= {k for k in params if params[k] != base_params[k]}
        changed |= {f"models.{k}" for k in models if models[k].get("enabled") != base_models.get(k, {}).get("enabled")}
    return changed


@pytest.fixture(scope="module")
def reach(tmp_path_factory) -> dict[str, set[str]]:
    path = tmp_path_factory.mktemp("vocabulary") / "case.yaml"
    path.write_text(TWO_LAYERS)
    return {key: reached(path, key, prop) for key, prop in case_keys().items()}


def test_every_case_key_reaches_a_core_parameter(reach):
    assert len(reach) > 40
    assert not [key for key, changed in reach.items() if not changed]


def test_every_core_parameter_can_be_set_from_a_case(reach):
    core = set(_core.default_params())
    set_by_keys = set().union(*reach.values())
    # The liquid-liquid tensions come from the fluids (or the case's interfacial_tension_n_m):
    # a two-layer case always sets them.
    assert not sorted(core - set_by_keys - {"interfacial_tension_n_m"})
