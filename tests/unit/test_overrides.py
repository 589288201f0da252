"""`--set dotted.key=value` overrides on raw case data."""

from __future__ import annotations

import pytest
from slosh.case.overrides import apply_overrides
from slosh.errors import CaseError

DATA = {"layers": [{"fluid": "water", "depth_m": 0.1}], "time": {"end_s": 1.0}}


def test_values_are_yaml_and_paths_reach_into_lists():
    out = apply_overrides(DATA, ["layers.0.depth_m=0.3", "time.end_s=2.0e-1", "physics.viscosity=off",
                                 "probes=[{name: a, kind: front}]"], "case.yaml")  # fmt: skip
    assert out["layers"][0]["depth_m"] == 0.3
    assert out["time"]["end_s"] == 0.2
    assert out["physics"] == {"viscosity": False}  # YAML 1.1 boolean; the schema reads it as "off"
    assert out["probes"] == [{"name": "a", "kind": "front"}]
    assert DATA["layers"][0]["depth_m"] == 0.1  # the input is not modified


@pytest.mark.parametrize("text", ["layers.1.depth_m=0.3", "layers.x=1", "time.end_s.more=1", "novalue", "=3", "a=[1,"])
def test_bad_overrides_name_themselves(text):
    with pytest.raises(CaseError) as err:
        apply_overrides(DATA, [text], "case.yaml")
    assert err.value.issues[0][0] == f"--set {text}"
    assert str(err.value).startswith(f"error: case.yaml: --set {text}: ")
