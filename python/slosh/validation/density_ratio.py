"""The stability limit of density contrast: two liquids at rest, heavy under water, at growing
density ratios, with the density smoothing of eq. (14) off and on.

The scene and the measurement are those of the hydrostatic check (`hydrostatic.stack_scene`,
`hydrostatic.measure`) with two layers, read at the bottom probe only, the requirement of the
multiphase issue. A ratio breaks the method when its run
diverges, mixes its phases (`hydrostatic.MIXED_FRACTION`) or misses the hydrostatic bottom
pressure by more than BREAK_ERROR.
"""

from __future__ import annotations

from ..case.fluids import BUILTIN_FLUIDS
from . import hydrostatic
from .spec import Check, Run

BREAK_ERROR = 0.05
"""Hydrostatic pressure error beyond which a ratio counts as broken."""
PER_LAYER = 8
"""Particles per layer depth."""
HEAVY_SURFACE_TENSION_N_M = 0.03
"""The heavy liquid's tension against air: with water's 0.0727, Antonov's rule gives the pair
0.043 N/m, and the interface's Bond number keeps surface tension off."""


def scene(run: Run) -> dict:
    water = BUILTIN_FLUIDS["water"]
    heavy = {
        "density_kg_m3": run.variant["density_ratio"] * water.density_kg_m3,
        "viscosity_pa_s": water.viscosity_pa_s,
        "surface_tension_n_m": HEAVY_SURFACE_TENSION_N_M,
    }
    extra = {"fluids": {"heavy": heavy}, "physics": {"density_smoothing": run.variant["density_smoothing"]}}
    return hydrostatic.stack_scene(("heavy", "water"), run.spacing_m, run.end_s, extra) | {"name": "density ratio"}


def runs(quick: bool) -> list[Run]:
    per_layer, end = (5, 1.0) if quick else (PER_LAYER, 1.5)
    if quick:
        variants = [(r, "off") for r in (2.0, 10.0)]
    else:
        variants = [(r, s) for s in ("off", "on") for r in (1.3, 2.0, 3.0, 5.0, 10.0, 30.0, 100.0)]
    return [
        Run("density_ratio", hydrostatic.LAYER_M / per_layer, f"{per_layer}/layer", end, "density_ratio",
            variant={"density_ratio": r, "density_smoothing": s})
        for r, s in variants
    ]  # fmt: skip


CHECK = Check(
    "density_ratio",
    "Density ratio at rest",
    "pressure near the bottom, Pa",
    "sum of rho_i g h_i above the probe",
    BREAK_ERROR,
    runs,
    scene,
    lambda out_dir, case: hydrostatic.measure(out_dir, case, only=("P_bottom",)),
)
