"""Off-resonant sway: the steady free-surface amplitude at the walls against linear potential
theory (`slosh modes`, docs/theory.md 2.4).

One layer of water, depth 0.2 m, in a tank 0.5 m long, swayed by x = 0.01 sin(4.3 t): omega is
0.6 omega_1, so damping changes the amplitude by well under 1% and the undamped theory holds.
In closed form each odd mode n obeys zeta_n'' + omega_n^2 zeta_n = -e_n (omega_n^2 / g) x'',
e_n = -4 L / (n pi)^2, omega_n^2 = g k_n tanh(k_n h), k_n = n pi / L, so the steady elevation at
x is sum_n e_n omega_n^2 omega^2 A / (g (omega_n^2 - omega^2)) cos(k_n x) sin(omega t), which
`slosh.theory.modes.steady_elevation` sums for any stack. The motion is ramped over RAMP_PERIODS; the
sin(omega t) coefficient of a least-squares fit from half a second after the ramp is compared.
The wall amplitude, 6.7 mm, is one spacing at 30 particles per depth; below that a particle probe
does not resolve it and the reading scatters by tens of percent.
"""

from __future__ import annotations

import math
from pathlib import Path

from ..analysis.signals import harmonic_fit
from ..case import Case, Sway
from ..theory.modes import stack, steady_elevation
from .spec import Check, Measurement, Run, probe_log, worst

LENGTH_M, DEPTH_M = 0.5, 0.2
AMPLITUDE_M, OMEGA_RAD_S = 0.01, 4.3
RAMP_PERIODS = 2
SETTLE_S = 0.5
"""Time after the ramp before the fit starts, s."""
END_S = 7.3
"""Five periods: 2.7 of them fitted."""
PROBES_X_M = {"FS_left": 0.01, "FS_right": 0.49}
LOAD_PROBE = "L"
"""The load probe every run carries: the loads check (`slosh.validation.loads`) reads the same runs."""


def scene(spacing_m: float, end_s: float) -> dict:
    return {
        "name": "off-resonant sway",
        "tank": {"length_m": LENGTH_M, "height_m": 0.4},
        "layers": [{"fluid": "water", "depth_m": DEPTH_M}],
        "motion": [{"dof": "sway", "amplitude_m": AMPLITUDE_M, "omega_rad_s": OMEGA_RAD_S}],
        "ramp": {"periods": RAMP_PERIODS},
        "resolution": {"spacing_m": spacing_m},
        "time": {"end_s": end_s, "probe_interval_s": 0.01, "snapshot_interval_s": end_s},
        "probes": [
            *({"name": name, "kind": "elevation", "x_m": x} for name, x in PROBES_X_M.items()),
            {"name": LOAD_PROBE, "kind": "load"},
        ],
    }


def steady_amplitude(case: Case, x_m: float) -> float:
    """Linear steady free-surface elevation at x per unit sin(omega t) of the case's sway, m (undamped)."""
    sway = next(c for c in case.motion if isinstance(c, Sway))
    return float(steady_elevation(stack(case), x_m, sway.omega, sway_m=sway.amplitude_m)[0].real)


def sin_coefficient(t, x, omega_rad_s: float) -> float:
    """The sin(omega t) coefficient of a least-squares fit of sin, cos and a constant."""
    fit = harmonic_fit(t, x, omega_rad_s)
    return fit.amplitude * math.cos(fit.phase_rad)


def runs(quick: bool) -> list[Run]:
    per_depth = (10, 13) if quick else (10, 20, 30)
    return [Run("sway", DEPTH_M / n, f"{n}/depth", END_S) for n in per_depth]


def measure(out_dir: Path, case: Case) -> Measurement:
    """The wall amplitudes' worst relative error."""
    log = probe_log(out_dir)
    window = log["t_s"] >= RAMP_PERIODS * 2 * math.pi / OMEGA_RAD_S + SETTLE_S
    detail = {}
    for name, x in PROBES_X_M.items():
        measured = sin_coefficient(log["t_s"][window], log[name][window], OMEGA_RAD_S)
        theory = steady_amplitude(case, x)
        detail[name] = {"measured_m": measured, "theory_m": theory, "error": measured / theory - 1}
    name, error = worst({k: v["error"] for k, v in detail.items()})
    return Measurement(detail[name]["measured_m"], detail[name]["theory_m"], error, detail)


CHECK = Check(
    "sway",
    "Off-resonant sway",
    "steady free-surface amplitude at the walls, m (worst wall)",
    "slosh modes (linear potential theory)",
    0.10,
    runs,
    lambda run: scene(run.spacing_m, run.end_s),
    measure,
)
