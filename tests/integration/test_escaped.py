"""`solver.escaped` on the seed's violent case (three layers, bichromatic sway and roll), driven
harder than the paper: sway 0.25 m under a roof 5 cm above the liquid, on a fixed 2.5 ms step,
longer than the adaptive rule would take in the impacts, at 0.02 m and on one thread (so that what
happens is the same on every machine). A cyclohexane particle is driven through the wall near
t = 3.5 s (measured): `stop`, the default, ends the run there; `remove` takes it out of the flow
and the run goes on to the end, counting it, and a run resumed after the removal goes on bitwise
as the one never stopped."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import run_slosh
from slosh.kinds import ESCAPED, FLUID

VIOLENT = (
    "three_layer_violent", "--spacing", "0.02", "--threads", "1",
    "--set", "motion.0.amplitude_m=0.25", "--set", "tank.height_m=0.65", "--set", "ramp.periods=0.5",
    "--set", "solver.time_step.rule=fixed", "--set", "solver.time_step.dt_s=0.0025",
    "--set", "time.snapshot_interval_s=0.25",
)  # fmt: skip
END_S = 4.0
PHASES = ["dichloromethane", "water", "cyclohexane"]


def violent_run(tmp_path: Path, name: str, *extra: str) -> tuple[int, str, dict]:
    out = tmp_path / name
    result = run_slosh("run", *VIOLENT, "--out", str(out), *extra, cwd=tmp_path)
    return result.returncode, result.stderr, json.loads((out / "run.json").read_text())


@pytest.fixture(scope="module")
def removed(tmp_path_factory) -> tuple[Path, str, dict]:
    """The violent run under `remove`, to END_S."""
    tmp_path = tmp_path_factory.mktemp("escaped")
    rc, stderr, record = violent_run(tmp_path, "removed", "--end-time", str(END_S), "--set", "solver.escaped=remove")
    assert rc == 0, stderr
    return tmp_path / "removed", stderr, record


@pytest.mark.slow
def test_stop_ends_the_run_on_the_first_particle_out(tmp_path, removed):
    rc, stderr, record = violent_run(tmp_path, "stopped", "--end-time", str(END_S))
    assert rc == 3 and "[reason: left_domain]" in stderr, stderr
    assert record["status"] == "diverged" and record["diagnostic"]["reason"] == "left_domain"
    assert record["escaped"] == {"policy": "stop", "limit": None, "total": 0, "by_phase": dict.fromkeys(PHASES, 0)}
    # The step that stops this run is the one that removes the particle in the other.
    health = pq.read_table(removed[0] / "diagnostics.parquet").to_pydict()
    counts = np.sum([health[f"escaped_{p}"] for p in PHASES], axis=0)
    first = np.asarray(health["t_s"])[counts > 0][0]
    assert record["diagnostic"]["time_s"] < first <= record["diagnostic"]["time_s"] + 0.01 + 1e-9


@pytest.mark.slow
def test_remove_goes_on_to_the_end_and_counts_what_left(removed):
    out, stderr, record = removed
    assert record["status"] == "completed" and record["simulated_s"] == pytest.approx(END_S)
    escaped = record["escaped"]
    fluid = record["particles"]["by_kind"]["fluid"]
    # The default limit, 0.1% of the fluid particles.
    assert escaped["policy"] == "remove" and escaped["limit"] == fluid // 1000
    assert 1 <= escaped["total"] <= escaped["limit"] and escaped["total"] == sum(escaped["by_phase"].values())
    assert f"warning: {escaped['total']} fluid particles left the tank" in stderr
    # The last snapshot, the diagnostics' last row and run.json tell the same count, phase by phase;
    # every particle is accounted for, in the flow or removed.
    last = pq.read_table(sorted((out / "snapshots").glob("*.parquet"))[-1]).to_pydict()
    kind, phase = np.asarray(last["kind"]), np.asarray(last["phase"])
    health = pq.read_table(out / "diagnostics.parquet").to_pydict()
    for i, name in enumerate(PHASES):
        gone = int(np.sum((kind == ESCAPED) & (phase == i)))
        assert gone == escaped["by_phase"][name] == health[f"escaped_{name}"][-1], name
        assert gone + int(np.sum((kind == FLUID) & (phase == i))) == record["particles"]["by_phase"][name], name
    # A removed particle is at rest, without pressure, outside the tank's interior (1.0 x 0.65 m,
    # widened by half a spacing), where it left.
    gone = kind == ESCAPED
    x, y = np.asarray(last["x_m"])[gone], np.asarray(last["y_m"])[gone]
    assert np.all((x < -0.01) | (x > 1.01) | (y < -0.01) | (y > 0.66))
    assert np.all(np.asarray(last["u_m_s"])[gone] == 0) and np.all(np.asarray(last["p_pa"])[gone] == 0)


@pytest.mark.slow
def test_a_run_resumed_after_a_removal_goes_on_bitwise(tmp_path, removed):
    rc, stderr, _ = violent_run(tmp_path, "resumed", "--end-time", "3.75", "--set", "solver.escaped=remove")
    assert rc == 0, stderr
    with np.load(tmp_path / "resumed" / "checkpoint.npz") as checkpoint:
        assert checkpoint["escaped"].size >= 1, "the checkpoint is taken after the removal"
    result = run_slosh("run", "--resume", str(tmp_path / "resumed"), "--end-time", str(END_S), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    reference = removed[0]
    names = [
        "probes.parquet",
        "diagnostics.parquet",
        *(f"snapshots/{p.name}" for p in (reference / "snapshots").glob("*")),
    ]
    for name in names:
        expected, got = pq.read_table(reference / name), pq.read_table(tmp_path / "resumed" / name)
        assert got.column_names == expected.column_names, name
        for column in expected.column_names:
            want, have = expected.column(column).to_numpy(), got.column(column).to_numpy()
            assert np.array_equal(have, want, equal_nan=True), (name, column)
