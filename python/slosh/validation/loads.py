"""Off-resonant sway's load: the first harmonic of the liquid's horizontal force on the tank
against linear theory (`slosh.theory.modes.steady_force`, docs/theory.md 2.10), on the runs of
`slosh.validation.sway`.

At omega = 0.6 omega_1 the force is 1.37 times the rigid-body M omega^2 X (the first mode's share),
so the check reads the sloshing part as well as the liquid's mass. The sin(omega t) coefficient of
a least-squares fit from half a second after the ramp is compared, as for the elevations.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

from ..analysis.signals import harmonic_fit
from ..case import Case, LoadProbe, Sway
from ..run.loads import about_point
from ..theory.modes import stack, steady_force, wall_loads
from . import sway
from .spec import Check, Measurement, Run, probe_log

COLUMN = f"{sway.LOAD_PROBE}_fx_n_per_m"


def theory_force(case: Case) -> complex:
    """The undamped linear force amplitude of the case's sway, N/m (phase against the displacement)."""
    component = next(c for c in case.motion if isinstance(c, Sway))
    return steady_force(stack(case), component.omega, sway_m=component.amplitude_m)


def runs(quick: bool) -> list[Run]:
    """The sway check's spacings."""
    return [replace(run, check="loads") for run in sway.runs(quick)]


def measure(out_dir: Path, case: Case) -> Measurement:
    """The force's first-harmonic amplitude against theory; its phase error and the moment's
    amplitude error about the probe's centre (`slosh.theory.modes.wall_loads`) in the detail."""
    log = probe_log(out_dir)
    window = log["t_s"] >= sway.RAMP_PERIODS * 2 * math.pi / sway.OMEGA_RAD_S + sway.SETTLE_S
    fit = harmonic_fit(log["t_s"][window], log[COLUMN][window], sway.OMEGA_RAD_S)
    theory = theory_force(case)
    phase_error = math.remainder(fit.phase_rad - math.atan2(theory.imag, theory.real), 2 * math.pi)
    probe = next(p for p in case.probes if isinstance(p, LoadProbe))
    component = next(c for c in case.motion if isinstance(c, Sway))
    _, moment = wall_loads(stack(case), component.omega, about_point(probe, case), sway_m=component.amplitude_m)
    moment_fit = harmonic_fit(log["t_s"][window], log[f"{probe.name}_mz_nm_per_m"][window], sway.OMEGA_RAD_S)
    detail = {
        "measured_n_per_m": fit.amplitude,
        "theory_n_per_m": abs(theory),
        "phase_error_rad": phase_error,
        "moment_error": moment_fit.amplitude / abs(moment) - 1,
    }
    return Measurement(fit.amplitude, abs(theory), fit.amplitude / abs(theory) - 1, detail)


CHECK = Check(
    "loads",
    "Off-resonant sway's load",
    "first-harmonic horizontal force on the tank, N/m",
    "slosh modes (linear potential theory, the liquid's momentum)",
    0.10,
    runs,
    lambda run: sway.scene(run.spacing_m, run.end_s),
    measure,
)
