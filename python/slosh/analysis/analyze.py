"""`slosh analyze`: the probe log of a run directory turned into frequencies, damping and an RAO point.

`analyze_run(run_dir)` returns, and writes to `run_dir/analysis.json` (non-finite numbers null):

    {"excitation": {"dof", "omega_rad_s", "amplitude", "amplitude_unit", "phase_rad", "note"},
     "steady_tolerance": float,
     "probes": {name: {"quantity": "elevation" | "pressure" | "force" | "moment",
                       "unit": "m" | "Pa" | "N/m" | "N m/m",
                       "dominant": [{"omega_rad_s", "amplitude"}, ...],
                       "free_decay": {"omega_rad_s", "damping_ratio", "half_waves"} | None,
                       "steady_from_s": float | None,
                       "first_harmonic": {"amplitude", "phase_rad"} | None,
                       "peak": {"value", "t_s"} | None,
                       "missing": {key: why}}}}

Every column of a load probe is an entry of its own (`L_fx_n_per_m`, ...). `peak` is the reading of
largest magnitude and its time (None for an empty log). `missing` says, for each of `dominant`,
`free_decay`, `steady_from_s`, `first_harmonic` and `peak` that is empty or None, why (no readings,
no harmonic excitation, the run ending too soon after the ramp, ...).

The excitation is the case's harmonic motion component A sin(omega t + phase) (sway and heave
A in m, roll A in deg); with several, the one that forces the liquid most (see
`excitation_of`). A probe's first harmonic is x = c + amplitude sin(omega t + phase + phase_rad):
`phase_rad` in (-pi, pi] is the lead of the probe over the excitation's own phase, the
convention of `slosh modes`. Front probes are not oscillations and are left out; there is no
free decay under a harmonic excitation. How each number is measured is in `slosh.analysis.signals`.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError

from ..case import Heave, Ramp, Roll, Sway, gravity_or_default
from ..errors import OutputError
from ..run.output import PARTS_DIR, PROBES_FILE, RUN_FILE, write_json
from ..run.rundir import open_run
from ..scene.motion import ramp_length_s
from .signals import (
    NO_READINGS,
    NO_TONE,
    NOT_A_DECAY,
    STEADY_PERIODS,
    STEADY_TOLERANCE,
    dominant_frequencies,
    free_decay,
    steady_harmonic,
    steady_window,
)

ANALYSIS_FILE = "analysis.json"
MIN_SAMPLES = 16
"""Fewest probe samples worth analysing: a shorter log resolves no tone."""

HARMONIC_DOFS = {"sway": Sway, "heave": Heave, "roll": Roll}
ANALYSED_KINDS = {"elevation": "m", "pressure": "Pa", "load": None}
"""The probe kinds analysed and their unit (a load probe's columns carry their own: N/m or N m/m)."""
LOAD_QUANTITIES = {"N/m": "force", "N m/m": "moment"}


def analyze_run(run_dir: Path, *, steady_tolerance: float = STEADY_TOLERANCE) -> dict[str, Any]:
    """Analyse the probe log of the run in `run_dir` (finished or not) and write analysis.json.

    `steady_tolerance` is the relative scatter of the one-period first harmonics allowed in
    the steady state (`slosh.analysis.signals.steady_from`); a coarse run's noisy probes may need more.

    Raises OutputError when `run_dir` is not a run, has no probe samples or too few of them.
    """
    run_dir = Path(run_dir)
    run = open_run(run_dir)
    if run.probes is None:
        raise OutputError(f"{run_dir} has no probe log: neither {PROBES_FILE} nor parts in {PARTS_DIR}/")
    t = run.probes.column("t_s").to_numpy()
    if t.size < MIN_SAMPLES:
        raise OutputError(
            f"{run_dir / PROBES_FILE}: {t.size} probe samples, too short a log to analyse (at least {MIN_SAMPLES})"
        )
    case = run.record.get("case") or {}
    excitation = excitation_of(case.get("motion") or [], (case.get("physics") or {}).get("gravity_m_s2"))
    ramp_s = _ramp_s(case)
    kinds = _probe_kinds(run.probes.schema.metadata or {})
    probes = {}
    for name, kind in kinds.items():
        if name not in run.probes.column_names:
            continue
        unit = ANALYSED_KINDS[kind] or run.probes.schema.field(name).metadata[b"unit"].decode()
        quantity = LOAD_QUANTITIES[unit] if kind == "load" else kind
        x = run.probes.column(name).to_numpy(zero_copy_only=False).astype(float)
        probes[name] = analyze_probe(t, x, quantity, excitation, steady_tolerance, unit, ramp_s)
    report = {"excitation": excitation, "steady_tolerance": steady_tolerance, "probes": probes}
    write_json(run_dir / ANALYSIS_FILE, report)
    return report


def excitation_of(motion: list[dict[str, Any]], gravity_m_s2: float | None = None) -> dict[str, Any]:
    """The harmonic component of a resolved case's `motion` that the first harmonics are measured against.

    With several, the one of the largest amplitude in the sense that compares metres with
    degrees: the acceleration it imposes on the liquid, A omega^2 for sway and heave, g A (A in
    rad) for roll; `note` then says so. A table or no motion gives nulls. Raises OutputError
    for components this version cannot read.
    """
    harmonics = _harmonics(motion)
    has_table = len(harmonics) < len(motion)
    if not harmonics:
        note = "the motion is a table: no harmonic excitation" if has_table else "the tank is at rest"
        return {"dof": None, "omega_rad_s": None, "amplitude": None, "amplitude_unit": None, "phase_rad": None,
                "note": note}  # fmt: skip
    g = gravity_or_default(gravity_m_s2)
    chosen = max(harmonics, key=lambda c: _forcing_m_s2(c, g))
    notes = []
    if len(harmonics) > 1:
        notes.append(f"the strongest of {len(harmonics)} harmonic components (by imposed acceleration)")
    if has_table:
        notes.append("the table's motion is not analysed")
    amplitude, unit = rao_amplitude(chosen)
    return {"dof": chosen.dof, "omega_rad_s": chosen.omega, "amplitude": amplitude, "amplitude_unit": unit,
            "phase_rad": chosen.phase_rad, "note": "; ".join(notes) or None}  # fmt: skip


def rao_amplitude(component: Sway | Heave | Roll) -> tuple[float, str]:
    """The component's amplitude in the unit an RAO is per, and that unit: deg for a roll, m for sway and heave."""
    if isinstance(component, Roll):
        return component.amplitude_in_deg, "deg"
    return component.amplitude_m, "m"


def analyze_probe(
    t: np.ndarray,
    x: np.ndarray,
    quantity: str,
    excitation: dict[str, Any],
    steady_tolerance: float,
    unit: str,
    ramp_s: float = 0.0,
) -> dict[str, Any]:
    """One probe's entry of the report (see the module docstring); `ramp_s` is the motion's ramp, s.

    Under a harmonic excitation there is no free decay: a decreasing stretch is a beat or a
    transient on top of the forced response.
    """
    omega = excitation["omega_rad_s"]
    read = np.flatnonzero(np.isfinite(x))
    decay = steady = first = None
    if omega is None:
        decay = free_decay(t, x)
        no_decay = NO_READINGS if read.size == 0 else NOT_A_DECAY
        unsteady = "no harmonic excitation"
    else:
        window = steady_window(t, x, omega, steady_tolerance)
        steady = window.from_s
        no_decay = "no free decay under a harmonic excitation"
        unsteady = _unsteady(window.why_not, t[read], omega, ramp_s)
    if steady is not None:
        fit = steady_harmonic(t, x, omega, steady)
        first = {"amplitude": fit.amplitude, "phase_rad": _wrapped(fit.phase_rad - excitation["phase_rad"])}
    peak = None if read.size == 0 else int(read[np.argmax(np.abs(x[read]))])
    entry = {
        "quantity": quantity,
        "unit": unit,
        "dominant": [{"omega_rad_s": p.omega_rad_s, "amplitude": p.amplitude} for p in dominant_frequencies(t, x)],
        "free_decay": None if decay is None else asdict(decay),
        "steady_from_s": steady,
        "first_harmonic": first,
        "peak": None if peak is None else {"value": float(x[peak]), "t_s": float(t[peak])},
    }
    why = {"dominant": NO_READINGS if read.size == 0 else NO_TONE, "free_decay": no_decay,
           "steady_from_s": unsteady, "first_harmonic": unsteady, "peak": NO_READINGS}  # fmt: skip
    entry["missing"] = {key: reason for key, reason in why.items() if entry[key] in (None, [])}
    return entry


def _unsteady(why_not: str | None, t_read: np.ndarray, omega: float, ramp_s: float) -> str | None:
    """Why a probe has no steady state: the run ending inside the ramp or too soon after it, where it
    does, else `signals.steady_window`'s reason (None where it has one)."""
    if why_not is None or t_read.size == 0:
        return why_not
    end_s, window_s = float(t_read[-1]), STEADY_PERIODS * 2 * math.pi / omega
    if ramp_s > 0 and end_s <= ramp_s:
        return f"no steady window: the run ends at {end_s:.4g} s, inside the ramp (until {ramp_s:.4g} s)"
    if ramp_s > 0 and end_s - ramp_s < window_s:
        return (
            f"no steady window: the run ends {end_s - ramp_s:.3g} s after the ramp (until {ramp_s:.4g} s), "
            f"under {STEADY_PERIODS} excitation periods ({window_s:.3g} s)"
        )
    return why_not


def _harmonics(motion: list[dict[str, Any]]) -> list[Sway | Heave | Roll]:
    """The harmonic components of a resolved case's `motion`; OutputError for ones this version cannot read."""
    try:
        return [HARMONIC_DOFS[c["dof"]].model_validate(c) for c in motion if c.get("dof") in HARMONIC_DOFS]
    except ValidationError as e:
        reason = e.errors()[0]["msg"].removeprefix("Value error, ")
        raise OutputError(f"the case's motion in {RUN_FILE} is not one this slosh reads: {reason}") from None


def _ramp_s(case: dict[str, Any]) -> float:
    """The ramp of a resolved case, s (`slosh.scene.motion.ramp_length_s`); 0 for none."""
    if not case.get("ramp"):
        return 0.0
    try:
        ramp = Ramp.model_validate(case["ramp"])
    except ValidationError as e:
        reason = e.errors()[0]["msg"].removeprefix("Value error, ")
        raise OutputError(f"the case's ramp in {RUN_FILE} is not one this slosh reads: {reason}") from None
    return ramp_length_s(ramp, _harmonics(case.get("motion") or []))


def _forcing_m_s2(component: Sway | Heave | Roll, g: float) -> float:
    if isinstance(component, Roll):
        return g * component.amplitude_in_rad
    return component.amplitude_m * component.omega**2


def _probe_kinds(metadata: dict[bytes, bytes]) -> dict[str, str]:
    """Column name -> kind of the analysed probes' columns, from the probe log's metadata."""
    described = json.loads(metadata.get(b"probes", b"{}"))
    return {name: d["kind"] for name, d in described.items() if d.get("kind") in ANALYSED_KINDS}


def _wrapped(angle: float) -> float:
    """The angle in (-pi, pi]."""
    wrapped = math.remainder(angle, 2 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped
