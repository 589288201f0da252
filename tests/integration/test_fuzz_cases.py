"""Fuzzed case files (issue 19): every mutation of a valid case either runs a few steps or exits 2
with a message, with no traceback, no panic and no file written outside --out. 200 examples, in
process (`slosh.cli.main`), each case capped at --max-particles 20000 so that a mutated spacing
is refused rather than run."""

from __future__ import annotations

import contextlib
import io
import os
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from slosh.cli import main

BASE: dict[str, Any] = {
    "name": "fuzzed",
    "tank": {"length_m": 0.2, "height_m": 0.2, "baffles": [{"x_m": 0.1, "height_m": 0.05, "thickness_m": 0.02}]},
    "fluids": {"oil": {"density_kg_m3": 800.0, "viscosity_pa_s": 0.01, "surface_tension_n_m": 0.03}},
    "layers": [{"fluid": "water", "depth_m": 0.06}, {"fluid": "oil", "depth_m": 0.04}],
    "motion": [{"dof": "sway", "amplitude_m": 0.005, "omega_rad_s": 6.0}],
    "ramp": {"periods": 1},
    "resolution": {"spacing_m": 0.01},
    "time": {"end_s": 0.01, "probe_interval_s": 0.005, "snapshot_interval_s": 0.005},
    "physics": {"viscosity": "auto"},
    "solver": {"ppe_tolerance": 1.0e-6},
    "probes": [
        {"name": "FS", "kind": "elevation", "x_m": 0.05},
        {"name": "P", "kind": "pressure", "x_m": 0.0, "y_m": 0.02, "size_m": 0.02, "statistic": "max"},
        {"name": "L", "kind": "load", "parts": ["left", "baffles"]},
    ],
}

VALUES = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12), st.lists(st.floats(-1.0, 1.0), max_size=3), st.sampled_from(["auto", "on", "off", "max", "left"]),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
)  # fmt: skip


def paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every path to a value in the case tree."""
    found = [prefix] if prefix else []
    if isinstance(node, dict):
        for key, value in node.items():
            found += paths(value, (*prefix, key))
    elif isinstance(node, list):
        for index, value in enumerate(node):
            found += paths(value, (*prefix, index))
    return found


@st.composite
def mutated(draw) -> dict[str, Any]:
    """BASE with one to three values replaced, removed, or a key added."""
    case = yaml.safe_load(yaml.safe_dump(BASE))
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(paths(case)))
        *parents, last = path
        node = case
        try:
            for key in parents:
                node = node[key]
            action = draw(st.sampled_from(["replace", "remove", "add"]))
            if action == "replace":
                node[last] = draw(VALUES)
            elif action == "remove" and isinstance(node, dict):
                del node[last]
            elif isinstance(node, dict):
                node[draw(st.text(min_size=1, max_size=8))] = draw(VALUES)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation removed or replaced the way there
    return case


@pytest.mark.slow
@settings(
    max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow]
)
@given(case=mutated())
def test_a_mutated_case_runs_or_exits_2_with_no_traceback(tmp_path_factory, case):
    folder = tmp_path_factory.mktemp("fuzz")
    path = folder / "case.yaml"
    try:
        path.write_text(yaml.safe_dump(case, allow_unicode=True), encoding="utf-8")
    except (yaml.YAMLError, UnicodeEncodeError):
        return  # not writable as YAML: nothing to feed
    before = set(folder.iterdir())
    stderr = io.StringIO()
    cwd = Path.cwd()
    os.chdir(folder)
    try:
        with contextlib.redirect_stderr(stderr), contextlib.redirect_stdout(io.StringIO()):
            code = main(["run", str(path), "--out", str(folder / "out"), "--max-particles", "20000"])
    finally:
        os.chdir(cwd)
    message = stderr.getvalue()
    assert code in (0, 2, 3), message
    assert "Traceback" not in message and "panicked" not in message, message
    if code == 2:
        assert message.strip().startswith("error") or "error:" in message, message
    assert set(folder.iterdir()) - before <= {folder / "out", folder / "runs"}, sorted(set(folder.iterdir()) - before)
