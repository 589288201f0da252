"""`solver.escaped` on the seed's violent case (three layers, bichromatic sway and roll), driven
past stability: sway 0.25 m under a roof 5 cm above the liquid, on a fixed 4 ms step (the adaptive
rule takes about a third of that in the impacts, and `slosh run` warns), at 0.02 m and on one
thread, so that what happens is the same on every machine. Near t = 0.8 s (measured) the flow
blows up and throws cyclohexane particles through the wall: `stop`, the default, ends the run at
the first; `remove` takes them out of the flow and goes on, and ends the run with reason
`escaped` once more have left than `solver.escaped_limit` allows (a blow-up is not hidden). The
figures of a removal agree wherever the run writes them, and a state saved after one resumes
bitwise."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from helpers import run_slosh
from slosh import _core
from slosh.case import load_case
from slosh.case.builtin import builtin_path
from slosh.kinds import ESCAPED, FLUID
from slosh.run.checkpoint import read_checkpoint, write_checkpoint
from slosh.run.runner import simulation_of
from slosh.scene.motion import motion_plan

OVERRIDES = (
    "resolution.spacing_m=0.02", "solver.threads=1", "motion.0.amplitude_m=0.25", "tank.height_m=0.65",
    "ramp.periods=0.5", "solver.time_step.rule=fixed", "solver.time_step.dt_s=0.004", "time.end_s=2.0",
)  # fmt: skip
PHASES = ["dichloromethane", "water", "cyclohexane"]


def violent_run(tmp_path: Path, name: str, *extra: str) -> tuple[int, str, dict]:
    out = tmp_path / name
    sets = [arg for o in OVERRIDES for arg in ("--set", o)]
    result = run_slosh("run", "three_layer_violent", *sets, "--out", str(out), *extra, cwd=tmp_path)
    return result.returncode, result.stderr, json.loads((out / "run.json").read_text())


@pytest.fixture(scope="module")
def removed(tmp_path_factory) -> tuple[Path, str, dict]:
    """The violent run under `remove`, with the default limit."""
    tmp_path = tmp_path_factory.mktemp("escaped")
    rc, stderr, record = violent_run(
        tmp_path, "removed", "--set", "solver.escaped=remove", "--set", "time.snapshot_interval_s=0.01"
    )
    assert rc == 3, stderr
    return tmp_path / "removed", stderr, record


@pytest.mark.slow
def test_stop_ends_the_run_at_the_step_remove_takes_the_first_particle_out(tmp_path, removed):
    rc, stderr, record = violent_run(tmp_path, "stopped")
    assert rc == 3 and "[reason: left_domain]" in stderr, stderr
    assert record["status"] == "diverged" and record["diagnostic"]["reason"] == "left_domain"
    assert record["escaped"] == {"policy": "stop", "limit": None, "total": 0, "by_phase": dict.fromkeys(PHASES, 0)}
    # Both runs take the same steps up to there: the first snapshot holding a removed particle (one
    # each 0.01 s, and the last good state) follows the state this run stopped in.
    snapshots = [pq.read_table(p, columns=["t_s", "kind"]).to_pydict() for p in sorted(removed[0].glob("snapshots/*"))]
    first = next(s["t_s"][0] for s in snapshots if ESCAPED in s["kind"])
    assert record["diagnostic"]["time_s"] < first <= record["diagnostic"]["time_s"] + 0.01 + 1e-9
    assert removed[2]["simulated_s"] > record["diagnostic"]["time_s"]


@pytest.mark.slow
def test_remove_goes_on_until_more_have_left_than_the_limit_and_counts_them(removed):
    out, stderr, record = removed
    fluid = record["particles"]["by_kind"]["fluid"]
    escaped = record["escaped"]
    # The default limit, 0.1% of the 1,500 fluid particles, rounded up; the step that would pass
    # it fails and is not taken, so the last good state holds at most that many removed.
    assert escaped["policy"] == "remove" and escaped["limit"] == -(-fluid // 1000) == 2
    assert record["status"] == "diverged" and record["diagnostic"]["reason"] == "escaped"
    assert "more than escaped_limit 2" in stderr and "[reason: escaped]" in stderr
    assert 1 <= escaped["total"] <= escaped["limit"] and escaped["total"] == sum(escaped["by_phase"].values())
    assert f"warning: {escaped['total']} fluid particles left the tank" in stderr
    # The last snapshot (the last good state) and run.json tell the same count, phase by phase, and
    # every particle is accounted for, in the flow or removed; the diagnostics never count more.
    last = pq.read_table(sorted((out / "snapshots").glob("*.parquet"))[-1]).to_pydict()
    kind, phase = np.asarray(last["kind"]), np.asarray(last["phase"])
    health = pq.read_table(out / "diagnostics.parquet").to_pydict()
    for i, name in enumerate(PHASES):
        gone = int(np.sum((kind == ESCAPED) & (phase == i)))
        assert gone == escaped["by_phase"][name] >= max(health[f"escaped_{name}"]), name
        assert gone + int(np.sum((kind == FLUID) & (phase == i))) == record["particles"]["by_phase"][name], name
    # A removed particle is at rest, without pressure, outside the tank's interior (1.0 x 0.65 m,
    # widened by half a spacing), where it left.
    gone = kind == ESCAPED
    x, y = np.asarray(last["x_m"])[gone], np.asarray(last["y_m"])[gone]
    assert np.all((x < -0.01) | (x > 1.01) | (y < -0.01) | (y > 0.66))
    assert np.all(np.asarray(last["u_m_s"])[gone] == 0) and np.all(np.asarray(last["p_pa"])[gone] == 0)


def state(sim) -> tuple[bytes, ...]:
    return tuple(np.asarray(getattr(sim, name)).tobytes() for name in ("position", "velocity", "pressure", "kind"))


@pytest.mark.slow
def test_a_checkpoint_after_a_removal_resumes_bitwise(tmp_path):
    """A checkpoint written after the first removal, read back into a fresh simulation, goes on
    as the simulation it was taken from, step for step, through the next removals (limit 20)."""
    with builtin_path("three_layer_violent") as path:
        case = load_case(path, [*OVERRIDES, "solver.escaped=remove", "solver.escaped_limit=20"])

    def built():
        sim, tank = simulation_of(case)
        motion_plan(case).apply(sim)
        return sim, tank

    sim, tank = built()
    while sim.escaped_count == 0 and sim.time_s < 1.5:
        sim.advance(steps=1)
    assert sim.escaped_count >= 1, "the flow blew up later than measured: nothing to resume from"
    # The snapshot a checkpoint is checked against: here only its time.
    (tmp_path / "snapshots").mkdir()
    pq.write_table(pa.table({"t_s": [sim.time_s]}), tmp_path / "snapshots" / "000000.parquet")
    write_checkpoint(tmp_path, sim, frames=1, wall_s=0.0)
    resumed, _ = built()
    read_checkpoint(tmp_path, tank["position"], tank["kind"], case.resolution.spacing_m).apply(resumed)
    assert resumed.escaped_count == sim.escaped_count and state(resumed) == state(sim)
    for _ in range(4):
        outcomes = []
        for s in (sim, resumed):
            try:
                s.advance(steps=1)
                outcomes.append(("ok", s.escaped_count))
            except _core.DivergedError as e:
                outcomes.append((e.reason, e.step))
        assert outcomes[0] == outcomes[1] and state(sim) == state(resumed)
