"""Progress bar of a run on stderr: simulated time, steps per second and ETA.

The bar is drawn only on a terminal (tqdm's `disable=None`), so logs and CI stay clean.
"""

from __future__ import annotations

import sys
import time

from tqdm import tqdm


class Progress:
    """Progress over simulated time [0, end_s]; use as a context manager."""

    def __init__(self, end_s: float, enabled: bool = True):
        self._bar = tqdm(
            total=end_s,
            unit="s",
            unit_scale=False,
            file=sys.stderr,
            disable=None if enabled else True,
            dynamic_ncols=True,
            bar_format="{l_bar}{bar}| t = {n:.3f}/{total:.3f} s [{elapsed}<{remaining}{postfix}]",
        )
        self._start = time.monotonic()

    def update(self, time_s: float, steps: int) -> None:
        """Show simulated time `time_s` reached after `steps` steps in all."""
        elapsed = max(time.monotonic() - self._start, 1e-9)
        self._bar.set_postfix_str(f"{steps / elapsed:.0f} steps/s", refresh=False)
        self._bar.update(time_s - self._bar.n)

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self._bar.close()
