"""The checks of the verification set, by name, in the order they run."""

from __future__ import annotations

from . import dam_break, density_ratio, free_decay, hydrostatic, laplace, loads, rayleigh_taylor, sway
from .spec import Check

CHECKS: dict[str, Check] = {
    c.name: c
    for c in (
        hydrostatic.CHECK, dam_break.CHECK, laplace.CHECK, rayleigh_taylor.CHECK,
        free_decay.FREE_SURFACE, free_decay.INTERNAL, free_decay.INTERNAL_DAMPING, free_decay.INTERNAL_STEP_HALVING,
        sway.CHECK, loads.CHECK, density_ratio.CHECK,
    )
}  # fmt: skip
