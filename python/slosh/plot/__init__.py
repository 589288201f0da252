"""`slosh plot`: PNG figures of a run into `<run>/plots/`: probe and motion time histories,
particle images of the snapshots, optionally a movie of them.

matplotlib is imported here, not at `slosh` import time: running a case does not need it.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from ..output import PLOTS_DIR
from ..rundir import RunDir
from .histories import plot_histories
from .snapshots import check_movie, plot_snapshots


def plot_run(run: RunDir, every: int = 1, movie: str | None = None) -> list[Path]:
    """Replace `<run>/plots/` by the figures of `run` (every `every`-th snapshot); returns the files written."""
    check_movie(movie)
    out_dir = run.path / PLOTS_DIR
    shutil.rmtree(out_dir, ignore_errors=True)
    out_dir.mkdir()
    written = []
    if run.probes is not None and run.probes.num_rows:
        written += plot_histories(run.probes, run.title, out_dir)
    return written + plot_snapshots(run, out_dir, every, movie)
