"""Every case file shipped in cases/, and the built-in default, loads and takes its first steps.

A few steps only (the suite must stay short): each run must complete with its particles
still in the tank on the right side of their interfaces and every probe reading finite.
"""

from __future__ import annotations

import json

import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import CASES, run_slosh

SOLVED_UNITS = {b"Pa", b"N/m", b"N m/m"}
"""The units of the columns the pressure solve gives: pressures and loads."""
CASE_FILES = sorted(CASES.glob("*.yaml"))
SMOKE_END_S = "0.002"  # about ten steps at the finest spacing shipped (0.002 m)


@pytest.mark.parametrize("case", [*CASE_FILES, None], ids=[*(c.stem for c in CASE_FILES), "built-in default"])
def test_case_takes_its_first_steps(tmp_path, case):
    args = ["run"] + ([str(case)] if case else []) + ["--out", str(tmp_path / "out"), "--end-time", SMOKE_END_S]
    result = run_slosh(*args, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    record = json.loads((tmp_path / "out" / "run.json").read_text())
    assert record["status"] == "completed" and record["steps"] >= 1
    assert all(count == 0 for count in (record["wrong_side"] or {}).values()), record["wrong_side"]
    log = pq.read_table(tmp_path / "out" / "probes.parquet")
    last = {name: values[-1] for name, values in log.to_pydict().items()}
    # Pressures and loads read NaN before the first pressure solve (the log's `before_first_solve`):
    # at t = 0, the only row of a smoke run shorter than the probe interval.
    solved = {f.name: f.metadata[b"unit"] not in SOLVED_UNITS or last["t_s"] > 0.0 for f in log.schema}
    assert all(np.isfinite(v) for c, v in last.items() if solved[c]), last


PAPER_CASES = [
    "two_layer_xue", "three_layer_roll", "three_layer_sway", "three_layer_violent",
    "three_layer_baffle_075", "three_layer_baffle_225", "three_layer_baffle_490",
]  # fmt: skip


def test_the_seed_papers_cases_are_shipped():
    assert set(PAPER_CASES) <= {c.stem for c in CASE_FILES}
