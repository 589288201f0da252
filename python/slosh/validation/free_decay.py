"""Free decay of one standing mode, n = 1, against the natural frequency of linear theory
(`slosh modes`, docs/theory.md 2.2): the free-surface mode of one water layer, and the internal mode
of water over dichloromethane (the seed paper's lower interface).

The layers start at rest with every interface displaced by a v_i cos(pi x / L), v the mode's
shape from `slosh.theory.modes`, so only that mode is excited (to within the lattice's staircase). The
probe near the left wall reads the displaced interface; its decay gives the damped frequency
omega_d and the damping ratio zeta by the logarithmic decrement (`slosh.analysis.signals.free_decay`),
so the undamped omega_n = omega_d / sqrt(1 - zeta^2) is what is compared with the inviscid
theory; zeta is reported beside the mode's laminar damping ratio (`slosh.theory.damping`, docs/theory.md
2.7). When the oscillation dies too fast for a decrement, a least-squares damped cosine gives
both, if it is an oscillation at all (FIT_MIN_R2, MAX_DAMPING, MIN_PERIODS).

Two more checks read the internal decay: its damping (INTERNAL_DAMPING, the amplitude kept over
the record against the laminar decay's, at 8 and 16 per layer) and its independence of the step
(INTERNAL_STEP_HALVING, fixed steps of 2.5 and 1.25 ms, the change of frequency and damping in
the notes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..analysis.signals import damped_fit, free_decay
from ..case import Case
from ..theory.damping import laminar_damping_ratio
from ..theory.modes import Mode, stack, wave_modes
from .results import detail
from .spec import Check, Measurement, MeasurementError, Run, build_case, probe_log

LENGTH_M = 0.4
FREE_SURFACE_DEPTH_M = 0.1
FREE_SURFACE_AMPLITUDE = 0.1
"""Initial amplitude over the depth: k a = 0.08, linear, and one spacing at 10 particles per depth."""
INTERNAL_LENGTH_M = 0.2
INTERNAL_LAYER_M = 0.05
INTERNAL_AMPLITUDE = 0.25
"""The interface's initial amplitude over the layer depth: one spacing at 4 particles per layer
(a smaller wave moves no particle of the lattice), k a = 0.2."""
FREQUENCY_TOLERANCE = 0.05
"""The natural frequency within 5%: the resolution limit the issue asks for."""
FIT_MIN_R2 = 0.5
MAX_DAMPING = 0.5
MIN_PERIODS = 1.5
"""Without a clean decrement, a damped fit counts as the mode's oscillation only if it explains
FIT_MIN_R2 of the signal's variance with a damping ratio of at most MAX_DAMPING and MIN_PERIODS
periods in the record: a layer creeping back to rest is fitted well by a slow, heavily damped
cosine, and that is no frequency."""
PROBE_AT = 0.1
"""The probe's distance from the left wall over the tank length: near the crest, cos(0.1 pi) = 0.95."""
DAMPING_PERIODS = 3.5
"""The internal damping check's record, in natural periods."""
DAMPING_TOLERANCE = 0.25
"""The amplitude the internal mode keeps over DAMPING_PERIODS within 25% of the laminar decay's:
a damping ratio at most 0.013 above the laminar one (issue 16 asks 0.02 in all at 8 per layer,
0.01 at 16; `damping_notes` sets each run beside its limit)."""
DAMPING_LIMITS = {8: 0.02, 16: 0.01}
"""Issue 16's damping ratio limits of the internal mode, by particles per layer."""
HALVED_STEPS_S = (0.0025, 0.00125)
"""The fixed steps of the step-halving check, s: about the adaptive rule's mean at 8 per layer and half of it."""
HALVING_FREQUENCY_SPREAD = 0.01
HALVING_DAMPING_SPREAD = 0.2
"""Halving the step changes the internal mode's frequency by less than 1% and its damping ratio by
less than 20% (issue 16's dt independence)."""


def layers_scene(
    name: str, length_m: float, layers: list[tuple[str, float]], probe: str, spacing_m: float, end_s: float
) -> dict[str, Any]:
    """Flat layers (fluid, depth) bottom to top with an elevation probe on `probe` ("free_surface"
    or "upper/lower") near the left wall."""
    return {
        "name": name,
        "tank": {"length_m": length_m, "height_m": 2 * sum(d for _, d in layers)},
        "layers": [{"fluid": f, "depth_m": d} for f, d in layers],
        "resolution": {"spacing_m": spacing_m},
        "time": {"end_s": end_s, "probe_interval_s": 0.005, "snapshot_interval_s": end_s},
        "probes": [{"name": "eta", "kind": "elevation", "x_m": PROBE_AT * length_m, "interface": probe}],
    }


def mode_of(case: Case, branch: int) -> Mode:
    """The case's n = 1 mode of `branch` (0: free surface, 1: the first interface)."""
    return wave_modes(stack(case), 1)[branch]


def excited(scene: dict[str, Any], branch: int, amplitude_m: float) -> dict[str, Any]:
    """`scene` with every layer top displaced by amplitude_m times the mode's shape there."""
    shape = mode_of(build_case(scene), branch).shape
    # Interfaces of the shape run top first; layer k's top is interface len(layers) - 1 - k.
    tops = list(shape.values())[::-1]
    layers = [
        layer | {"wave": {"mode": 1, "amplitude_m": amplitude_m * v}}
        for layer, v in zip(scene["layers"], tops, strict=True)
    ]
    return scene | {"layers": layers}


def free_surface_scene(spacing_m: float, end_s: float) -> dict[str, Any]:
    layers = [("water", FREE_SURFACE_DEPTH_M)]
    flat = layers_scene("free-surface decay", LENGTH_M, layers, "free_surface", spacing_m, end_s)
    return excited(flat, 0, FREE_SURFACE_AMPLITUDE * FREE_SURFACE_DEPTH_M)


def internal_flat_scene(spacing_m: float, end_s: float) -> dict[str, Any]:
    """The internal decay's two layers at rest, flat."""
    layers = [("dichloromethane", INTERNAL_LAYER_M), ("water", INTERNAL_LAYER_M)]
    return layers_scene("internal decay", INTERNAL_LENGTH_M, layers, "water/dichloromethane", spacing_m, end_s)


def internal_scene(spacing_m: float, end_s: float) -> dict[str, Any]:
    return excited(internal_flat_scene(spacing_m, end_s), 1, INTERNAL_AMPLITUDE * INTERNAL_LAYER_M)


@dataclass(frozen=True)
class TwoLayerStack:
    """Water over a heavier liquid of `density_kg_m3` (water's viscosity, assumed) in a tank
    `length_m` long: two layers unlike the validation stack's in density ratio and depth ratio."""

    density_kg_m3: float
    lower_m: float
    upper_m: float
    length_m: float

    def scene(self, per_layer: int, end_s: float) -> dict[str, Any]:
        """The stack at `per_layer` particles across its thinner layer, its interface displaced by
        INTERNAL_AMPLITUDE of that layer in the internal mode's shape."""
        thinner = min(self.lower_m, self.upper_m)
        layers = [("heavy", self.lower_m), ("water", self.upper_m)]
        flat = layers_scene(
            "internal decay, another stack", self.length_m, layers, "water/heavy", thinner / per_layer, end_s
        )
        flat["fluids"] = {
            "heavy": {"density_kg_m3": self.density_kg_m3, "viscosity_pa_s": 1.0e-3, "surface_tension_n_m": 0.03}
        }
        return excited(flat, 1, INTERNAL_AMPLITUDE * thinner)


OTHER_STACKS = {
    "light_deep": TwoLayerStack(1150.0, 0.08, 0.04, 0.4),
    "heavy_shallow": TwoLayerStack(1450.0, 0.04, 0.08, 0.4),
}
"""Issue 16's two stacks beside the validation stack (density ratio 1.3, equal layers): ratio
1.15 with the lower layer twice the upper, and 1.45 with it half."""


def period_s(scene: dict[str, Any], branch: int) -> float:
    """The natural period of the scene's n = 1 mode of `branch`, s: the runs last a few of them."""
    return mode_of(build_case(scene), branch).period_s


def decay_measure(branch: int):
    """The measurement of a free decay of the n = 1 mode of `branch`."""

    def measure(out_dir: Path, case: Case) -> Measurement:
        log = probe_log(out_dir)
        t, eta = log["t_s"], log["eta"]
        mode = mode_of(case, branch)
        theory = mode.omega_rad_s
        decay = free_decay(t, eta)
        if decay is not None:
            method, how = "log decrement", {"half_waves": decay.half_waves}
        else:
            fitted = damped_fit(t, eta, theory)
            if fitted is None:
                raise MeasurementError("too few probe samples")
            decay, r2 = fitted
            periods = decay.omega_rad_s * (t[-1] - t[0]) / (2 * math.pi)
            if r2 < FIT_MIN_R2 or decay.damping_ratio > MAX_DAMPING or periods < MIN_PERIODS:
                raise MeasurementError(
                    f"no oscillation to measure: the best damped fit (R^2 {r2:.2f}) has damping ratio "
                    f"{decay.damping_ratio:.2f} and {periods:.1f} periods in the record (overdamped or creeping)"
                )
            method, how = "damped fit", {"r2": r2}
        omega = decay.omega_rad_s / math.sqrt(1 - decay.damping_ratio**2)
        laminar = laminar_damping_ratio(stack(case), mode)
        facts = {"method": method, "omega_d_rad_s": decay.omega_rad_s, "laminar_damping_ratio": laminar} | how
        return Measurement(omega, theory, omega / theory - 1, facts, damping_ratio=decay.damping_ratio)

    return measure


def laminar_notes(series: list[dict[str, Any]]) -> list[str]:
    """The report's line on the measured damping against the mode's laminar damping."""
    pairs = [(r["resolution"], r["damping_ratio"], laminar) for r in series
             if r.get("damping_ratio") is not None and (laminar := detail(r).get("laminar_damping_ratio"))]  # fmt: skip
    if not pairs:
        return []
    ratios = ", ".join(f"{zeta / laminar:.1f} at {name}" for name, zeta, laminar in pairs)
    return [
        f"The mode's 2-D laminar damping ratio (`slosh modes`' zeta_BL, docs/theory.md 2.7) is {pairs[0][2]:.4f}; "
        f"the runs' damping ratios are {ratios} times it."
    ]


def damping_measure(out_dir: Path, case: Case) -> Measurement:
    """The share of its amplitude the internal mode keeps over the record, exp(-zeta omega t),
    against the share the laminar damping ratio keeps."""
    decay = decay_measure(1)(out_dir, case)
    laminar = decay.detail["laminar_damping_ratio"]
    omega_t = decay.measured * case.time.end_s
    kept, theory = math.exp(-decay.damping_ratio * omega_t), math.exp(-laminar * omega_t)
    facts = decay.detail | {"frequency_error": decay.error}
    return Measurement(kept, theory, kept / theory - 1, facts, damping_ratio=decay.damping_ratio)


def _damping_record_s() -> float:
    """The record of the damping and step-halving checks: DAMPING_PERIODS natural periods, s."""
    return DAMPING_PERIODS * period_s(internal_scene(INTERNAL_LAYER_M / 8, 1.0), 1)


def damping_runs(quick: bool) -> list[Run]:
    end = _damping_record_s()
    return [
        Run("internal_damping", INTERNAL_LAYER_M / n, f"{n}/layer", end)
        for n in ((8,) if quick else tuple(DAMPING_LIMITS))
    ]


def damping_notes(series: list[dict[str, Any]]) -> list[str]:
    """Each run's damping ratio beside the laminar one and issue 16's limit at its resolution."""
    cells, laminar = [], None
    for r in series:
        laminar = detail(r).get("laminar_damping_ratio")
        if r.get("damping_ratio") is None or laminar is None:
            continue
        limit = DAMPING_LIMITS.get(round(INTERNAL_LAYER_M / r["spacing_m"]))
        verdict = (
            "" if limit is None else f", limit {limit:g}: {'within' if r['damping_ratio'] <= limit else 'outside'}"
        )
        cells.append(
            f"{r['resolution']} {r['damping_ratio']:.4f} ({r['damping_ratio'] / laminar:.1f} times laminar{verdict})"
        )
    if not cells:
        return []
    return [f"Damping ratio of each run (the laminar one {laminar:.4f}): " + "; ".join(cells) + "."]


def halving_runs(quick: bool) -> list[Run]:
    spacing, end = INTERNAL_LAYER_M / 8, _damping_record_s()
    fixed = lambda dt: ("solver.time_step.rule=fixed", f"solver.time_step.dt_s={dt:g}")  # noqa: E731
    return [
        Run("internal_step_halving", spacing, f"8/layer, dt {dt * 1e3:g} ms", end, overrides=fixed(dt))
        for dt in HALVED_STEPS_S
    ]


def halving_notes(series: list[dict[str, Any]]) -> list[str]:
    """How much halving the step moved the frequency and the damping ratio, against the limits."""
    measured = [r for r in series if r.get("measured") is not None and r.get("damping_ratio") is not None]
    if len(measured) != 2:
        return ["Halving the step: not measured on both steps."]
    coarse, fine = sorted(measured, key=lambda r: -r["dt_s"])
    frequency = fine["measured"] / coarse["measured"] - 1
    damping = fine["damping_ratio"] / coarse["damping_ratio"] - 1 if coarse["damping_ratio"] > 0 else math.inf
    verdict = lambda x, limit: "within" if abs(x) < limit else "outside"  # noqa: E731
    return [
        f"Halving the step from {coarse['dt_s'] * 1e3:g} ms to {fine['dt_s'] * 1e3:g} ms moves the "
        f"frequency by {frequency:+.2%} ({verdict(frequency, HALVING_FREQUENCY_SPREAD)} {HALVING_FREQUENCY_SPREAD:.0%}) and "
        f"the damping ratio by {damping:+.0%} ({verdict(damping, HALVING_DAMPING_SPREAD)} {HALVING_DAMPING_SPREAD:.0%})."
    ]


def free_surface_runs(quick: bool) -> list[Run]:
    per_depth, periods = ((10, 13), 4) if quick else ((10, 15, 20), 6)
    end = periods * period_s(free_surface_scene(0.01, 1.0), 0)
    return [Run("free_surface_decay", FREE_SURFACE_DEPTH_M / n, f"{n}/depth", end) for n in per_depth]


def internal_runs(quick: bool) -> list[Run]:
    per_layer, periods = ((5, 8), 3.5) if quick else ((4, 5, 6, 8, 10), 5)
    end = periods * period_s(internal_scene(INTERNAL_LAYER_M / 5, 1.0), 1)
    return [Run("internal_decay", INTERNAL_LAYER_M / n, f"{n}/layer", end) for n in per_layer]


FREE_SURFACE = Check(
    "free_surface_decay",
    "Free-surface mode, free decay",
    "natural frequency omega_1, rad/s",
    "slosh modes, branch 0",
    FREQUENCY_TOLERANCE,
    free_surface_runs,
    lambda run: free_surface_scene(run.spacing_m, run.end_s),
    decay_measure(0),
    laminar_notes,
)
INTERNAL = Check(
    "internal_decay",
    "Internal mode, free decay",
    "natural frequency of the water/dichloromethane mode n = 1, rad/s",
    "slosh modes, branch 1",
    FREQUENCY_TOLERANCE,
    internal_runs,
    lambda run: internal_scene(run.spacing_m, run.end_s),
    decay_measure(1),
    laminar_notes,
)
INTERNAL_DAMPING = Check(
    "internal_damping",
    "Internal mode, damping",
    f"amplitude the water/dichloromethane mode n = 1 keeps over {DAMPING_PERIODS:g} periods, exp(-zeta omega t)",
    "its laminar damping ratio (slosh.theory.damping)",
    DAMPING_TOLERANCE,
    damping_runs,
    lambda run: internal_scene(run.spacing_m, run.end_s),
    damping_measure,
    damping_notes,
)
INTERNAL_STEP_HALVING = Check(
    "internal_step_halving",
    "Internal mode, step halved",
    "natural frequency of the water/dichloromethane mode n = 1 on two fixed steps, rad/s",
    "slosh modes, branch 1",
    FREQUENCY_TOLERANCE,
    halving_runs,
    lambda run: internal_scene(run.spacing_m, run.end_s),
    decay_measure(1),
    halving_notes,
)
