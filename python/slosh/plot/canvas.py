"""Figures drawn by matplotlib's Agg backend: no display needed, and no pyplot global state."""

from __future__ import annotations

from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

DPI = 120


def new_figure(width_in: float, height_in: float) -> Figure:
    """An empty figure of that size (inches) on an Agg canvas, laid out by constrained layout."""
    figure = Figure(figsize=(width_in, height_in), dpi=DPI, layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def save(figure: Figure, path: Path) -> Path:
    """Write `figure` as a PNG at `path`."""
    figure.savefig(path)
    return path
