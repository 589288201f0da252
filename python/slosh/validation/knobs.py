"""The solver settings swept on a few checks, so that the chart shows which one buys accuracy
cheapest: the pressure solve's tolerance, the mixed-source blend gamma of eq. (9), and the
time-step rule (the Courant number of the adaptive rule, its acceleration number in proportion
and its cap lifted so that they rule, or a fixed step): where the runs diverge is the largest
stable step, which the report's time-step stability lines give.

Each sweep starts from one run of the check's spacing series, at the solver's defaults, and
changes one setting at a time; that default run is the sweep's reference point.
"""

from __future__ import annotations

from dataclasses import replace

from .spec import Run

LIFTED_DT_MAX_S = 0.05
"""The adaptive rule's cap while its Courant number is swept: far above every Courant step here."""
ACCELERATION_PER_COURANT = 0.25 / 0.15
"""C_a over C in the Courant sweep: the defaults' ratio, so that the acceleration limit, which rules
a slow flow, moves with the Courant number (`solver.time_step.acceleration_number`, at most 1: the
sweep ends at C 0.6)."""


def _courant(c: float) -> tuple[str, ...]:
    """The overrides of one point of the Courant sweep."""
    return (f"solver.time_step.courant={c:g}", f"solver.time_step.acceleration_number={c * ACCELERATION_PER_COURANT:.3g}",
            f"solver.time_step.dt_max_s={LIFTED_DT_MAX_S:g}")  # fmt: skip


FULL = {
    "ppe_tolerance": [(f"solver.ppe_tolerance={v:g}",) for v in (1e-3, 1e-5, 1e-9)],
    "gamma": [(f"physics.gamma={v:g}",) for v in (0.01, 0.03, 0.1)],
    "time_step": [
        *(_courant(c) for c in (0.05, 0.3, 0.5, 0.6)),
        *(("solver.time_step.rule=fixed", f"solver.time_step.dt_s={dt:g}") for dt in (5e-4, 1e-3, 2e-3, 5e-3)),
    ],
}
QUICK = {
    "ppe_tolerance": [("solver.ppe_tolerance=0.001",)],
    "gamma": [("physics.gamma=0.1",)],
    "time_step": [
        _courant(0.3),
        ("solver.time_step.rule=fixed", "solver.time_step.dt_s=0.001"),
    ],
}
KNOBS = tuple(FULL)
"""The settings swept, as the `sweep` of their runs."""
SWEPT = {"dam_break": 1, "free_surface_decay": 0}
"""The checks swept, and which run of their full spacing series (by index) is the reference; the
quick set sweeps its first, coarsest run."""


def knob_runs(spacing_runs: list[Run], quick: bool) -> list[Run]:
    """The sweeps of a check's reference run (none if the check is not swept)."""
    if not spacing_runs or spacing_runs[0].check not in SWEPT:
        return []
    base = spacing_runs[0 if quick else SWEPT[spacing_runs[0].check]]
    sweeps = QUICK if quick else FULL
    return [replace(base, sweep=knob, overrides=overrides) for knob, values in sweeps.items() for overrides in values]
