"""`slosh plot`: PNG figures of a run into `<run>/plots/`: probe and motion time histories,
particle images of the snapshots, optionally a movie of them; of a sweep into `<sweep>/plots/`:
its RAO curves.

matplotlib is imported here, not at `slosh` import time: running a case does not need it.
"""

from __future__ import annotations

from pathlib import Path

from ..run.output import PLOTS_DIR
from ..run.owned import PLOT_FILES, remove_owned
from ..run.rundir import RunDir
from ..sweep.dataset import read_results
from ..sweep.store import read_sweep
from .histories import plot_histories
from .rao import plot_rao
from .snapshots import check_movie, plot_snapshots


def plot_run(run: RunDir, every: int = 1, movie: str | None = None) -> list[Path]:
    """Replace `<run>/plots/` by the figures of `run` (every `every`-th snapshot); returns the files written."""
    check_movie(movie)
    out_dir = _empty(run.path / PLOTS_DIR)
    written = []
    if run.probes is not None and run.probes.num_rows:
        written += plot_histories(run.probes, run.title, out_dir)
    return written + plot_snapshots(run, out_dir, every, movie)


def plot_sweep(sweep_dir: Path) -> list[Path]:
    """Replace `<sweep>/plots/` by the RAO figure of the sweep in `sweep_dir`; returns the files written."""
    record = read_sweep(sweep_dir)
    results = read_results(sweep_dir)
    return plot_rao(results, record, f"{record['case']['name']}: RAO", _empty(sweep_dir / PLOTS_DIR))


def _empty(out_dir: Path) -> Path:
    """`out_dir`, emptied of the figures slosh drew there before (a user's own files are kept)."""
    if out_dir.is_dir():
        remove_owned(out_dir, PLOT_FILES)
    out_dir.mkdir(exist_ok=True)
    return out_dir
