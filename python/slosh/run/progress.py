"""Progress of a run on stderr: simulated time, steps, steps per second and ETA.

On a terminal the progress is a bar, and in a notebook a widget (`tqdm.auto` picks it); anywhere
else (a log file, a pipe, CI) a bar would be noise, so a plain line is printed every `interval_s`
wall seconds instead: a long run in a batch job still says how far it got.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

from tqdm.auto import tqdm

PROGRESS_INTERVAL_S = 10.0
"""Wall seconds between two progress lines off a terminal: often enough to see a run move in a
log, rarely enough that an hour's run writes a few hundred lines."""


class Pace:
    """How fast a run goes in this process: simulated seconds and steps since it started here (a
    resumed run's earlier steps are not this process's pace), against wall time."""

    def __init__(self, end_s: float, time_s: float, steps: int):
        self.end_s = end_s
        self.start_s = time_s
        self.start_steps = steps
        self._start = time.monotonic()

    def elapsed_s(self) -> float:
        """Wall seconds since the run started in this process."""
        return time.monotonic() - self._start

    def steps_per_s(self, steps: int) -> float:
        """Steps per wall second, `steps` being the run's count now (all of them, from t = 0)."""
        return (steps - self.start_steps) / max(self.elapsed_s(), 1e-9)

    def eta_s(self, time_s: float) -> float | None:
        """Wall seconds still needed to reach `end_s` from simulated time `time_s`, at the pace so
        far; None before any simulated time has passed here."""
        if time_s >= self.end_s:
            return 0.0
        done = time_s - self.start_s
        return None if done <= 0 else (self.end_s - time_s) * self.elapsed_s() / done


class Progress:
    """Progress of `pace`'s run over simulated time, up to its `end_s`; use as a context manager.

    `enabled` False shows nothing; otherwise a bar where `file` is a terminal or a notebook's
    output, else a line every `interval_s` wall seconds (0: at every update).
    """

    def __init__(
        self, pace: Pace, enabled: bool = True, interval_s: float = PROGRESS_INTERVAL_S, file: TextIO | None = None
    ):
        self._pace = pace
        self._file = sys.stderr if file is None else file
        self._bar = tqdm(
            total=pace.end_s,
            initial=pace.start_s,
            unit="s",
            unit_scale=False,
            file=self._file,
            disable=None if enabled else True,
            dynamic_ncols=True,
            bar_format="{l_bar}{bar}| t = {n:.3f}/{total:.3f} s [{elapsed}<{remaining}{postfix}]",
        )
        # tqdm leaves the bar out where `file` is no terminal (and draws it in a notebook, which is none).
        self._lines = enabled and self._bar.disable
        self._interval_s = interval_s
        self._last_line = time.monotonic()

    def update(self, time_s: float, steps: int) -> None:
        """Show simulated time `time_s` reached after `steps` steps in all."""
        rate = self._pace.steps_per_s(steps)
        self._bar.set_postfix_str(f"{rate:.0f} steps/s", refresh=False)
        self._bar.update(time_s - self._bar.n)
        now = time.monotonic()
        if self._lines and now - self._last_line >= self._interval_s:
            self._last_line = now
            print(self.line(time_s, steps), file=self._file, flush=True)

    def line(self, time_s: float, steps: int) -> str:
        """The plain progress line: `t = 1.250/15.000 s (8%), 2,400 steps, 310 steps/s, ETA 01:58`."""
        end_s = self._pace.end_s
        eta = self._pace.eta_s(time_s)
        share = time_s / end_s if end_s > 0 else 1.0
        return (
            f"t = {time_s:.3f}/{end_s:.3f} s ({share:.0%}), {steps:,} steps, "
            f"{self._pace.steps_per_s(steps):.0f} steps/s, ETA {'?' if eta is None else tqdm.format_interval(eta)}"
        )

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self._bar.close()
