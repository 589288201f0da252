"""A run's progress: a bar on a terminal or in a notebook, plain lines elsewhere, and the pace
(steps per second, ETA) they and run.json report."""

from __future__ import annotations

import io

import pytest
import tqdm.auto
from slosh.run import progress
from slosh.run.progress import Pace, Progress


@pytest.fixture
def clock(monkeypatch):
    """The wall clock of slosh.run.progress, set by hand: `clock[0] = seconds`."""
    now = [100.0]
    monkeypatch.setattr(progress.time, "monotonic", lambda: now[0])
    return now


def test_the_pace_is_this_process_own_from_where_it_started(clock):
    pace = Pace(end_s=2.0, time_s=0.5, steps=400)  # a resumed run: 400 steps were taken before
    assert pace.eta_s(0.5) is None  # no simulated time has passed yet
    clock[0] = 110.0
    assert pace.steps_per_s(1400) == pytest.approx(100.0)
    assert pace.eta_s(1.0) == pytest.approx(20.0)  # 0.5 s in 10 s wall, 1 s to go
    assert pace.eta_s(2.0) == 0.0


def test_off_a_terminal_a_line_is_printed_every_interval(clock):
    out = io.StringIO()  # not a terminal: tqdm draws no bar
    with Progress(Pace(2.0, 0.0, 0), interval_s=5.0, file=out) as bar:
        clock[0] = 104.0
        bar.update(0.25, 400)  # 4 s after the start: not yet
        clock[0] = 110.0
        bar.update(0.5, 1000)
        clock[0] = 112.0
        bar.update(0.6, 1200)  # 2 s after the last line
    assert out.getvalue().splitlines() == ["t = 0.500/2.000 s (25%), 1,000 steps, 100 steps/s, ETA 00:30"]


def test_a_zero_interval_prints_at_every_update_and_disabled_prints_nothing(clock):
    out = io.StringIO()
    with Progress(Pace(1.0, 0.0, 0), interval_s=0.0, file=out) as bar:
        for k in range(1, 4):
            clock[0] += 1.0
            bar.update(0.25 * k, 10 * k)
    assert [line.split(",")[0] for line in out.getvalue().splitlines()] == [
        "t = 0.250/1.000 s (25%)", "t = 0.500/1.000 s (50%)", "t = 0.750/1.000 s (75%)",
    ]  # fmt: skip
    quiet = io.StringIO()
    with Progress(Pace(1.0, 0.0, 0), enabled=False, interval_s=0.0, file=quiet) as bar:
        clock[0] += 1.0
        bar.update(0.5, 10)
    assert quiet.getvalue() == ""


def test_the_bar_is_tqdm_auto_which_draws_a_widget_in_a_notebook():
    assert progress.tqdm is tqdm.auto.tqdm
