"""What a validation check is, what one of its runs sets, and what a run measured."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow.parquet as pq
import yaml

from ..case import Case, parse_case
from ..errors import OutputError, SloshError
from ..run.rundir import open_run


@dataclass(frozen=True)
class Run:
    """One run of a check: its spacing, duration and the solver settings it changes.

    `resolution` says the spacing the way the physics counts it (particles per layer depth, per
    wavelength, per column width), `sweep` which setting this run varies ("spacing" for the
    convergence series, else the knob: "ppe_tolerance", "gamma", "time_step", "density_ratio"),
    `overrides` are case overrides (`dotted.key=value`) and `variant` scene parameters of the
    check (a density ratio, a density-smoothing switch).
    """

    check: str
    spacing_m: float
    resolution: str
    end_s: float
    sweep: str = "spacing"
    overrides: tuple[str, ...] = ()
    variant: dict[str, Any] = field(default_factory=dict)

    @property
    def label(self) -> str:
        """A short name of the run: check, resolution and what it changes."""
        changes = [*self.overrides, *(f"{k}={v}" for k, v in self.variant.items())]
        return " ".join([self.check, self.resolution, *changes])


@dataclass(frozen=True)
class Measurement:
    """What a run gave against theory.

    `error` is the signed relative error (measured / theory - 1) of the check's headline
    quantity; where the check reads several probes or times, it is the one of largest
    magnitude, and `detail` lists them all. `damping_ratio` is the measured modal damping of a
    free decay (reported, not checked). `broken` names what went wrong in a run that completed
    but whose state is unphysical (phases mixed), for the limit sweeps.
    """

    measured: float
    theory: float
    error: float
    detail: dict[str, Any] = field(default_factory=dict)
    damping_ratio: float | None = None
    broken: str | None = None


class MeasurementError(SloshError, ValueError):
    """A completed run whose outputs do not give the quantity (no decay, no linear window)."""


@dataclass(frozen=True)
class Check:
    """A verification case: how to set it up for a run and how to measure its error.

    `runs(quick)` lists the runs of the set (the quick set: coarse spacings, short times),
    `scene(run)` is the case-file content of one run (`case(run)` its case, with the run's
    overrides), `measure(out_dir, case)` reads the finished run in `out_dir`; `quantity` names
    the headline quantity, `theory` where its value comes from and `tolerance` the |error| the
    method is held to (that of the regression tests). `notes(series)`, where a check has more to
    say than its headline, gives Markdown lines for the report from its spacing series' rows.
    """

    name: str
    title: str
    quantity: str
    theory: str
    tolerance: float
    runs: Callable[[bool], list[Run]]
    scene: Callable[[Run], dict[str, Any]]
    measure: Callable[[Path, Case], Measurement]
    notes: Callable[[list[dict[str, Any]]], list[str]] | None = None

    def case(self, run: Run) -> Case:
        """The case of `run`."""
        return build_case(self.scene(run), run)


def build_case(scene: dict[str, Any], run: Run | None = None) -> Case:
    """The case of `scene` (a case file's content), with the run's overrides applied if one is given."""
    text = yaml.safe_dump(scene, sort_keys=False)
    source = f"<validation {scene['name'] if run is None else run.label}>"
    return parse_case(text, source, Path.cwd(), () if run is None else run.overrides)


def probe_log(out_dir: Path) -> dict[str, np.ndarray]:
    """The probe log of the run in `out_dir`, column name -> values (null samples as NaN)."""
    table = open_run(out_dir).probes
    if table is None:
        raise OutputError(f"{out_dir} has no probe log")
    return {name: table.column(name).to_numpy(zero_copy_only=False).astype(float) for name in table.column_names}


def snapshots(out_dir: Path) -> list[dict[str, np.ndarray]]:
    """The snapshots of the run in `out_dir` in frame order, each column name -> values."""
    return [{k: np.asarray(v) for k, v in pq.read_table(f).to_pydict().items()} for f in open_run(out_dir).snapshots]


def worst(errors: dict[str, float]) -> tuple[str, float]:
    """The entry of largest magnitude among signed relative errors."""
    name = max(errors, key=lambda k: abs(errors[k]))
    return name, errors[name]
