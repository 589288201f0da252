"""`slosh plot`: PNG figures of a run into `<run>/plots/`: probe and motion time histories,
particle images of the snapshots, optionally a movie of them; of a sweep into `<sweep>/plots/`:
its RAO curves.

matplotlib is imported here, not at `slosh` import time: running a case does not need it.
"""

from __future__ import annotations

from pathlib import Path

from ..run.output import PLOTS_DIR
from ..run.owned import PLOT_FILES, fresh_folder
from ..run.rundir import RunDir
from ..sweep.dataset import read_results
from ..sweep.store import read_sweep
from .histories import plot_histories
from .rao import plot_rao
from .snapshots import check_movie, plot_snapshots


def plot_run(
    run: RunDir, every: int = 1, movie: str | None = None, frame: str = "earth", colour: str = "phase"
) -> list[Path]:
    """Replace `<run>/plots/` by the figures of `run` (every `every`-th snapshot, in `frame`, coloured
    by `colour`: see `snapshots.FRAMES` and `snapshots.COLOURINGS`); returns the files written."""
    check_movie(movie)
    out_dir = fresh_folder(run.path / PLOTS_DIR, PLOT_FILES)
    written = []
    if run.probes is not None and run.probes.num_rows:
        written += plot_histories(run.probes, run.title, out_dir)
    return written + plot_snapshots(run, out_dir, every, movie, frame, colour)


def plot_sweep(sweep_dir: Path) -> list[Path]:
    """Replace `<sweep>/plots/` by the RAO figure of the sweep in `sweep_dir`; returns the files written."""
    record = read_sweep(sweep_dir)
    results = read_results(sweep_dir)
    out_dir = fresh_folder(sweep_dir / PLOTS_DIR, PLOT_FILES)
    return plot_rao(results, record, f"{record['case']['name']}: RAO", out_dir)
