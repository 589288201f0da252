"""The advance loop stops on every probe and snapshot time, on independent grids, and lands on the end."""

from __future__ import annotations

import pytest
from conftest import MINIMAL_CASE
from slosh import load_case
from slosh.runner import _advance_all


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
    samples, frames, solves = [], [], {}
    _advance_all(
        case, clock, lambda: frames.append(clock.time_s), lambda: samples.append(clock.time_s), False, solves
    )
    assert samples == pytest.approx([0.03, 0.06, 0.09, 0.12, 0.15], abs=1e-12)
    assert frames == pytest.approx([0.05, 0.10, 0.15], abs=1e-12)
    assert clock.time_s == pytest.approx(0.16, abs=1e-12)
    assert solves["steps"] >= 1  # the figures of the last advance, for the diagnostics log
