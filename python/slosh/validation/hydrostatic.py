"""Hydrostatic layers: the seed paper's three liquids at rest, bottom and interface pressures
against p(y) = sum over the layers above y of rho_i g h_i (docs/theory.md 3.2).

The stack of `cases/three_layer_rest.yaml`: dichloromethane, water and cyclohexane
(1300 / 1000 / 780 kg/m^3), 0.05 m each, in a 0.2 m x 0.2 m tank. The probes sit midway
between lattice rows and columns at every spacing that divides the layer depth. A probe fits
the phase at its point (`slosh.run.probes.PRESSURE_METHOD`), so at an interface it does not
average across the kink of p(y); a plain average over its disc reads 1.2 / 2.0% high
(water/dichloromethane, cyclohexane/water) on the rest lattice at 5 per layer, 0.6 / 1.0% at 10.
The mean over the second half of the run is compared: the start-up settling is over by then.
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import numpy as np

from ..case import Case, gravity_or_default
from ..run.rundir import open_run
from .spec import Check, Measurement, Run, probe_log, worst

LENGTH_M = 0.2
LAYER_M = 0.05
STACK = ("dichloromethane", "water", "cyclohexane")
"""Bottom to top."""
MIXED_FRACTION = 0.005
"""A run whose particles past their interfaces (run.json's wrong_side) exceed this fraction of
the fluid has mixed its phases: the limit of tests/physics/test_physics.py."""


def layered_pressure(case: Case, y: float) -> float:
    """Hydrostatic gauge pressure at height y under the case's layers, Pa: sum of rho_i g h_i above y."""
    fluids = case.fluid_table()
    g = gravity_or_default(case.physics.gravity_m_s2)
    bottom, p = 0.0, 0.0
    for layer in case.layers:
        top = bottom + layer.depth_m
        p += fluids[layer.fluid].density_kg_m3 * g * max(0.0, top - max(bottom, y))
        bottom = top
    return p


def stack_scene(
    fluids: tuple[str, ...], spacing_m: float, end_s: float, extra: dict[str, Any] | None = None
) -> dict[str, Any]:
    """Layers of `fluids` (bottom to top), LAYER_M each, at rest, with a pressure probe near the
    bottom (two spacings up) and one at each interface, mid-tank."""
    depth = LAYER_M * len(fluids)
    probes = [{"name": "P_bottom", "kind": "pressure", "x_m": LENGTH_M / 2, "y_m": 2 * spacing_m}]
    probes += [
        {"name": f"P_{upper}/{lower}", "kind": "pressure", "x_m": LENGTH_M / 2, "y_m": LAYER_M * (k + 1)}
        for k, (lower, upper) in enumerate(itertools.pairwise(fluids))
    ]
    return {
        "name": "hydrostatic layers",
        "tank": {"length_m": LENGTH_M, "height_m": depth + 0.05},
        "layers": [{"fluid": f, "depth_m": LAYER_M} for f in fluids],
        "resolution": {"spacing_m": spacing_m},
        "time": {"end_s": end_s, "probe_interval_s": 0.01, "snapshot_interval_s": end_s},
        "probes": probes,
    } | (extra or {})


def runs(quick: bool) -> list[Run]:
    per_layer, end = ((5, 8), 1.0) if quick else ((5, 10, 15), 2.0)
    return [Run("hydrostatic", LAYER_M / n, f"{n}/layer", end) for n in per_layer]


def measure(out_dir: Path, case: Case, only: tuple[str, ...] = ()) -> Measurement:
    """Worst relative error of the probes' means (of those named in `only`, if given) over the second
    half of the run; phases mixed are `broken`."""
    log = probe_log(out_dir)
    window = log["t_s"] >= case.time.end_s / 2 - 1e-9
    detail = {}
    for probe in case.probes:
        if only and probe.name not in only:
            continue
        theory = layered_pressure(case, probe.y_m)
        mean = float(np.nanmean(log[probe.name][window]))
        detail[probe.name] = {"measured_pa": mean, "theory_pa": theory, "error": mean / theory - 1}
    name, error = worst({k: v["error"] for k, v in detail.items()})
    record = open_run(out_dir).record
    wrong_side = sum((record.get("wrong_side") or {}).values())
    fluid = record["particles"]["by_kind"]["fluid"]
    detail["wrong_side"] = wrong_side
    broken = f"{wrong_side} of {fluid} particles past their interfaces" if wrong_side > MIXED_FRACTION * fluid else None
    return Measurement(detail[name]["measured_pa"], detail[name]["theory_pa"], error, detail, broken=broken)


CHECK = Check(
    "hydrostatic",
    "Hydrostatic layers",
    "pressure at the bottom and the interfaces, Pa (worst probe)",
    "sum of rho_i g h_i above the probe",
    0.02,
    runs,
    lambda run: stack_scene(STACK, run.spacing_m, run.end_s),
    measure,
)
