"""Particle images of a run's snapshots, as in the paper's figures: the fluid coloured by phase or
by pressure, walls grey, equal aspect, in the earth frame (the tank drawn where it was, at its roll
angle) or the tank frame, the time and the tank's motion in the title; optionally a GIF or MP4
movie of them."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
from matplotlib import animation, colormaps
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize, to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..errors import OutputError
from ..kinds import FLUID
from ..run.rundir import RunDir, snapshot_pose
from ..scene.motion import TankPose
from .canvas import new_figure, save

WALL_GREY = "0.55"
MOVIE_WRITERS = {"gif": "pillow", "mp4": "ffmpeg"}
"""Movie format -> matplotlib animation writer (Pillow ships with matplotlib; ffmpeg is a program)."""
PRESSURE_MAP = "viridis"
PRESSURE_PERCENTILES = (1.0, 99.0)
"""The colour bar spans these percentiles of the fluid's pressures over the drawn frames, the same
in every image, so that a spike at one particle does not wash the colours out; beyond them the
colours saturate (the bar's arrows)."""
COLUMNS = ["t_s", "x_m", "y_m", "p_pa", "phase", "kind"]


def check_movie(movie: str | None) -> None:
    """Raise OutputError unless `movie` (None, gif or mp4) can be written."""
    if movie is not None and not animation.writers.is_available(MOVIE_WRITERS[movie]):
        raise OutputError(
            f"--movie {movie} needs matplotlib's {MOVIE_WRITERS[movie]} writer, which cannot run here: "
            "install the ffmpeg program (on the PATH), or use --movie gif"
        )


def plot_snapshots(
    run: RunDir, out_dir: Path, every: int, movie: str | None, frame: str = "earth", colour: str = "phase"
) -> list[Path]:
    """Write `snapshots/NNNNNN.png` for every `every`-th snapshot (and `snapshots.<movie>`); returns the files.

    `frame` is `earth`, the tank where it was, at its roll angle, as a camera beside a shaking table
    sees it, the free surface against the true horizontal (the default of `slosh plot`), or `tank`,
    the particles as the solver and the probes see them; snapshots written before they recorded the
    tank's pose are drawn in the tank frame, which the axes then name. `colour` is `phase` or
    `pressure` (the fluid's gauge pressure on a colour bar in Pa); walls are grey in both."""
    files = run.snapshots[::every]
    if not files:
        return []
    images = out_dir / "snapshots"
    images.mkdir(exist_ok=True)
    poses = [snapshot_pose(f) for f in files]
    if any(pose is None for pose in poses):
        poses, frame = [None] * len(files), "tank"
    painter = _painter(colour, run.record["phases"], files)
    image = ParticleImage(pq.read_table(files[0], columns=COLUMNS), poses, frame, painter, run)
    interval_s = run.record["case"]["time"]["snapshot_interval_s"] * every
    movie_path = out_dir / f"snapshots.{movie}"
    written = []
    with _recorder(image.figure, movie, movie_path, fps=min(max(round(1 / interval_s), 1), 30)) as grab:
        for path, pose in zip(files, poses, strict=True):
            image.draw(pq.read_table(path, columns=COLUMNS), pose)
            written.append(save(image.figure, images / f"{path.stem}.png"))
            grab()
    return written + ([movie_path] if movie else [])


@dataclass(frozen=True)
class Painter:
    """How particles are coloured: `colours(frame)` gives each particle's RGBA, `legend` names the
    colours a legend shows, `bar` is the colour bar's scale (None without one)."""

    colours: Callable[[pa.Table], np.ndarray]
    legend: list[tuple[np.ndarray, str]]
    bar: ScalarMappable | None


def _painter(colour: str, phases: list[str], files: list[Path]) -> Painter:
    """The colouring `colour` of a run with these phases, over the snapshot files drawn."""
    wall = np.array(to_rgba(WALL_GREY))

    def fluid(frame: pa.Table) -> np.ndarray:
        return frame.column("kind").to_numpy() == FLUID

    if colour != "pressure":
        palette = np.array([to_rgba(colormaps["tab10"](i % 10)) for i in range(len(phases))] + [wall])

        def by_phase(frame: pa.Table) -> np.ndarray:
            return palette[np.where(fluid(frame), frame.column("phase").to_numpy(), len(phases))]

        return Painter(by_phase, list(zip(palette, [*phases, "wall"], strict=True)), None)
    bar = ScalarMappable(_pressure_range(files), colormaps[PRESSURE_MAP])

    def by_pressure(frame: pa.Table) -> np.ndarray:
        rgba = bar.to_rgba(frame.column("p_pa").to_numpy())
        rgba[~fluid(frame)] = wall
        return rgba

    return Painter(by_pressure, [(wall, "wall")], bar)


def _pressure_range(files: list[Path]) -> Normalize:
    """The colour scale of the fluid's pressures (Pa) in these snapshots, see PRESSURE_PERCENTILES."""
    low, high = math.inf, -math.inf
    for path in files:
        frame = pq.read_table(path, columns=["p_pa", "kind"])
        p = frame.column("p_pa").to_numpy()[frame.column("kind").to_numpy() == FLUID]
        p = p[np.isfinite(p)]
        if p.size:
            lo, hi = np.percentile(p, PRESSURE_PERCENTILES)
            low, high = min(low, lo), max(high, hi)
    if not low < high:  # one uniform field (the 0 Pa before the first solve), or none
        low = 0.0 if math.isinf(low) else low
        high = low + 1.0
    return Normalize(low, high)


class ParticleImage:
    """The figure the frames are drawn into, one after another: fixed axes spanning every drawn frame
    (in the earth frame, the tank wherever `poses` put it), markers one spacing across."""

    def __init__(self, first: pa.Table, poses: list[TankPose | None], frame: str, painter: Painter, run: RunDir):
        self._frame, self._painter, self._title = frame, painter, run.title
        self._moving = _moving_axes(poses)
        spacing = run.record["case"]["resolution"]["spacing_m"]
        x, y = first.column("x_m").to_numpy(), first.column("y_m").to_numpy()
        box_x = np.array([x.min(), x.max(), x.max(), x.min()]) + spacing * np.array([-1, 1, 1, -1])
        box_y = np.array([y.min(), y.min(), y.max(), y.max()]) + spacing * np.array([-1, -1, 1, 1])
        corners = [pose.to_earth(box_x, box_y) for pose in poses] if frame == "earth" else [(box_x, box_y)]
        xs, ys = np.concatenate([c[0] for c in corners]), np.concatenate([c[1] for c in corners])
        (x0, x1), (y0, y1) = (xs.min(), xs.max()), (ys.min(), ys.max())
        scale = 7.0 / max(x1 - x0, y1 - y0)  # inches per metre: the longer side 7 in
        bar_in = 1.2 if painter.bar is not None else 0.0
        self.figure = new_figure((x1 - x0) * scale + 0.6 + bar_in, (y1 - y0) * scale + 1.4)
        self._axes = self.figure.add_subplot()
        self._axes.set(
            xlim=(x0, x1), ylim=(y0, y1), aspect="equal", xlabel=f"x (m), {frame} frame", ylabel=f"y (m), {frame} frame"
        )
        legend = [Line2D([], [], marker="o", linestyle="", color=c, label=n) for c, n in painter.legend]
        self.figure.legend(handles=legend, loc="outside upper center", ncols=len(legend), frameon=False)
        if painter.bar is not None:
            self.figure.colorbar(painter.bar, ax=self._axes, label="gauge pressure (Pa)", extend="both")
        self._points = self._axes.scatter(x, y, s=1, linewidths=0)
        # Markers one spacing across: the axes' width in points over its width in metres.
        self.figure.draw_without_rendering()
        points_per_m = self._axes.get_window_extent().width * 72 / self.figure.dpi / (x1 - x0)
        self._points.set_sizes([(spacing * points_per_m) ** 2])

    def draw(self, frame: pa.Table, pose: TankPose | None) -> None:
        """Show the snapshot `frame`, the tank at `pose` (None: not recorded, drawn in the tank frame)."""
        x, y = frame.column("x_m").to_numpy(), frame.column("y_m").to_numpy()
        if self._frame == "earth" and pose is not None:
            x, y = pose.to_earth(x, y)
        self._points.set_offsets(np.column_stack([x, y]))
        self._points.set_facecolors(self._painter.colours(frame))
        t_s = frame.column("t_s")[0].as_py()
        self._axes.set_title(", ".join([f"{self._title}: t = {t_s:.3f} s", *_motion_text(pose, self._moving)]))


MOTION_TEXT = {
    "x_m": ("x", 1e3, "mm", ".2f"),
    "y_m": ("y", 1e3, "mm", ".2f"),
    "theta_rad": ("theta", 180 / math.pi, "deg", ".3f"),
}
"""TankPose field -> (symbol, factor from SI, unit, format) of the motion in a frame's title."""


def _moving_axes(poses: list[TankPose | None]) -> list[str]:
    """The TankPose fields that are not zero in some pose: those the title shows."""
    return [name for name in MOTION_TEXT if any(pose is not None and getattr(pose, name) != 0 for pose in poses)]


def _motion_text(pose: TankPose | None, moving: list[str]) -> list[str]:
    """The tank's displacement and roll at `pose`, e.g. `x = 3.10 mm`, `theta = -0.512 deg`."""
    if pose is None:
        return []
    parts = []
    for name in moving:
        symbol, factor, unit, form = MOTION_TEXT[name]
        parts.append(f"{symbol} = {factor * getattr(pose, name):{form}} {unit}")
    return parts


@contextmanager
def _recorder(figure: Figure, movie: str | None, path: Path, fps: int) -> Iterator[Callable[[], None]]:
    """A function that adds the figure as it is now to the movie; it does nothing without one."""
    if movie is None:
        yield lambda: None
        return
    writer = animation.writers[MOVIE_WRITERS[movie]](fps=fps)
    with writer.saving(figure, str(path), dpi=figure.dpi):
        yield writer.grab_frame
