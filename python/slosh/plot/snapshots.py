"""Particle images of a run's snapshots, as in the paper's figures: fluid particles coloured by
phase, walls grey, equal aspect, the time in the title; optionally a GIF or MP4 movie of them."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
from matplotlib import animation, colormaps
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..errors import OutputError
from ..kinds import FLUID
from ..run.rundir import RunDir
from .canvas import new_figure, save

WALL_GREY = "0.55"
MOVIE_WRITERS = {"gif": "pillow", "mp4": "ffmpeg"}
"""Movie format -> matplotlib animation writer (Pillow ships with matplotlib; ffmpeg is a program)."""
COLUMNS = ["t_s", "x_m", "y_m", "phase", "kind"]


def check_movie(movie: str | None) -> None:
    """Raise OutputError unless `movie` (None, gif or mp4) can be written."""
    if movie is not None and not animation.writers.is_available(MOVIE_WRITERS[movie]):
        raise OutputError(
            f"--movie {movie} needs matplotlib's {MOVIE_WRITERS[movie]} writer, which cannot run here: "
            "install the ffmpeg program (on the PATH), or use --movie gif"
        )


def plot_snapshots(run: RunDir, out_dir: Path, every: int, movie: str | None) -> list[Path]:
    """Write `snapshots/NNNNNN.png` for every `every`-th snapshot (and `snapshots.<movie>`); returns the files."""
    frames = run.snapshots[::every]
    if not frames:
        return []
    images = out_dir / "snapshots"
    images.mkdir(exist_ok=True)
    phases = run.record["phases"]
    palette = np.array([to_rgba(colormaps["tab10"](i % 10)) for i in range(len(phases))] + [to_rgba(WALL_GREY)])
    figure, draw = _particle_figure(pq.read_table(frames[0], columns=COLUMNS), phases, palette, run)
    interval_s = run.record["case"]["time"]["snapshot_interval_s"] * every
    movie_path = out_dir / f"snapshots.{movie}"
    written = []
    with _recorder(figure, movie, movie_path, fps=min(max(round(1 / interval_s), 1), 30)) as grab:
        for frame in frames:
            draw(pq.read_table(frame, columns=COLUMNS))
            written.append(save(figure, images / f"{frame.stem}.png"))
            grab()
    return written + ([movie_path] if movie else [])


def _particle_figure(first: pa.Table, phases: list[str], palette: np.ndarray, run: RunDir) -> tuple[Figure, Callable]:
    """The figure with the tank's extent (from the first frame) and a `draw(frame)` that shows a frame in it."""
    spacing = run.record["case"]["resolution"]["spacing_m"]
    x, y = first.column("x_m").to_numpy(), first.column("y_m").to_numpy()
    (x0, x1), (y0, y1) = (x.min() - spacing, x.max() + spacing), (y.min() - spacing, y.max() + spacing)
    scale = 7.0 / max(x1 - x0, y1 - y0)  # inches per metre: the longer side 7 in
    figure = new_figure((x1 - x0) * scale + 0.6, (y1 - y0) * scale + 1.2)
    axes = figure.add_subplot()
    axes.set(xlim=(x0, x1), ylim=(y0, y1), aspect="equal", xlabel="x (m)", ylabel="y (m)")
    legend = [
        Line2D([], [], marker="o", linestyle="", color=c, label=n)
        for c, n in zip(palette, [*phases, "wall"], strict=False)
    ]
    figure.legend(handles=legend, loc="outside upper center", ncols=len(legend), frameon=False)
    points = axes.scatter(x, y, s=1, linewidths=0)
    # Markers one spacing across: the axes' width in points over its width in metres.
    figure.draw_without_rendering()
    points_per_m = axes.get_window_extent().width * 72 / figure.dpi / (x1 - x0)
    points.set_sizes([(spacing * points_per_m) ** 2])

    def draw(frame: pa.Table) -> None:
        kind, phase = frame.column("kind").to_numpy(), frame.column("phase").to_numpy()
        points.set_offsets(np.column_stack([frame.column("x_m").to_numpy(), frame.column("y_m").to_numpy()]))
        points.set_facecolors(palette[np.where(kind == FLUID, phase, len(phases))])
        axes.set_title(f"{run.title}: t = {frame.column('t_s')[0].as_py():.3f} s")

    return figure, draw


@contextmanager
def _recorder(figure: Figure, movie: str | None, path: Path, fps: int) -> Iterator[Callable[[], None]]:
    """A function that adds the figure as it is now to the movie; it does nothing without one."""
    if movie is None:
        yield lambda: None
        return
    writer = animation.writers[MOVIE_WRITERS[movie]](fps=fps)
    with writer.saving(figure, str(path), dpi=figure.dpi):
        yield writer.grab_frame
