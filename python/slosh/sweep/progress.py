"""Progress of a sweep on stderr: points done out of all, running, failed, and the ETA.

As for a run, the bar is drawn only on a terminal or in a notebook (`tqdm.auto`, `disable=None`).
"""

from __future__ import annotations

import sys

from tqdm.auto import tqdm


class SweepProgress:
    """A bar over the sweep's points; `already` were finished by an earlier sweep. A context manager."""

    def __init__(self, total: int, already: int):
        self._bar = tqdm(
            total=total,
            initial=already,
            unit="point",
            file=sys.stderr,
            disable=None,
            dynamic_ncols=True,
            bar_format="{l_bar}{bar}| {n}/{total} points [{elapsed}<{remaining}{postfix}]",
        )

    def update(self, done: int, running: int, failed: int) -> None:
        """Show `done` points finished (this sweep and earlier ones), `running` and `failed` now."""
        self._bar.set_postfix_str(f"running {running}, failed {failed}", refresh=False)
        self._bar.update(done - self._bar.n)

    def note(self, line: str) -> None:
        """Print a line above the bar (or alone, off a terminal)."""
        self._bar.write(line, file=sys.stderr)

    def __enter__(self) -> SweepProgress:
        return self

    def __exit__(self, *exc: object) -> None:
        self._bar.close()
