"""The advance loop stops on every probe and snapshot time, on independent grids, and lands on the end;
the diagnostics get the solve figures of every advance since their last sample."""

from __future__ import annotations

import pytest
from helpers import MINIMAL_CASE
from slosh import load_case
from slosh.run.diagnostics import accumulate_solves
from slosh.run.progress import Pace, Progress
from slosh.run.runner import _advance_all


class SteppingClock:
    """Stands in for `Simulation` in time only: fixed steps, the last one shortened to land on `until_s`."""

    def __init__(self, dt: float):
        self.dt, self.time_s, self.step_count = dt, 0.0, 0

    def advance(self, until_s: float) -> dict[str, float]:
        steps = 0
        while self.time_s < until_s - 1e-12:
            self.time_s = min(self.time_s + self.dt, until_s)
            steps += 1
        self.step_count += steps
        return {"steps": steps, "cg_iterations_mean": 1.0, "cg_iterations_max": 1}


def test_probe_and_snapshot_times_are_independent_grids(write_case):
    case = load_case(
        write_case(MINIMAL_CASE),
        ["time.end_s=0.16", "time.probe_interval_s=0.03", "time.snapshot_interval_s=0.05"],
    )
    clock = SteppingClock(dt=0.007)
    stops: list[tuple[float, list[bool]]] = []
    steps = []
    intervals = [case.time.probe_interval_s, case.time.snapshot_interval_s, 0.04]

    def stop(due: list[bool], info: dict[str, float]) -> None:
        stops.append((clock.time_s, due))
        steps.append(info["steps"])

    with Progress(Pace(case.time.end_s, 0.0, 0), enabled=False) as bar:
        _advance_all(case.time.end_s, clock, intervals, stop, bar)
    times = [[t for t, due in stops if due[i]] for i in range(len(intervals))]
    assert times[0] == pytest.approx([0.03, 0.06, 0.09, 0.12, 0.15], abs=1e-12)
    assert times[1] == pytest.approx([0.05, 0.10, 0.15], abs=1e-12)
    assert times[2] == pytest.approx([0.04, 0.08, 0.12, 0.16], abs=1e-12)
    # One stop per distinct time (0.12 and 0.15 are shared), then the end.
    assert [t for t, _ in stops] == pytest.approx(
        [0.03, 0.04, 0.05, 0.06, 0.08, 0.09, 0.10, 0.12, 0.15, 0.16], abs=1e-12
    )
    assert clock.time_s == pytest.approx(0.16, abs=1e-12)
    assert sum(steps) == clock.step_count  # every advance's figures reach the caller


def test_solve_figures_accumulate_over_the_advances_between_samples():
    since: dict[str, float] = {}
    accumulate_solves(since, {"steps": 3, "cg_iterations_mean": 10.0, "cg_iterations_max": 12})
    accumulate_solves(since, {"steps": 1, "cg_iterations_mean": 2.0, "cg_iterations_max": 2})
    accumulate_solves(since, {"steps": 0, "cg_iterations_mean": 0.0, "cg_iterations_max": 0})
    assert since == {"steps": 4, "cg_iterations_mean": 8.0, "cg_iterations_max": 12}
