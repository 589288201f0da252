"""The pre-run report's warnings: what in a case will keep its results from meaning what they are read for.

Each warning names the field to change and why, goes to stderr (`slosh run`, `slosh check`) and into
run.json's `pre_run.warnings`, and never stops a run:

- steady state: the run ends inside the motion's ramp; or fewer than STEADY_PERIODS periods of the
  slowest harmonic component after it, too few for `slosh analyze` to find a steady window; or,
  under sway or roll, before the free oscillation the start leaves in a forced mode has decayed
  within `slosh analyze`'s steady tolerance at the mode's 2-D laminar damping (`slosh.theory.damping`,
  the floor of any damping; see `slowest_transient`);
- a probe at a wall: an elevation or pressure probe (not a wall sensor, `size_m`) within
  WALL_CLEARANCE spacings of a wall, in the first particle column or row;
- a thin layer: under a motion or an initial wave, a layer of a stable stack with liquid-liquid
  interfaces fewer than INTERNAL_MODE_PARTICLES particles deep.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..analysis.signals import STEADY_PERIODS, STEADY_TOLERANCE
from ..case import Case, ElevationProbe, Heave, PressureProbe, Roll, Sway, wall_distance_m
from ..errors import CaseError
from ..scene.motion import ramp_duration
from .damping import laminar_damping_ratio
from .modes import Mode, stack, wave_modes

INTERNAL_MODE_PARTICLES = 8
"""Fewest particles across a layer for its internal modes: docs/validation.md ("Internal mode, free
decay") measures the n = 1 internal mode's frequency 2.7% low at 8 particles per layer, 3.7% at 6,
4.2% at 5 and 4.9% at 4. Within 5% holds from 4, which the case already requires
(MIN_PARTICLES_ACROSS), and with no margin there; within 3% from 8."""

WALL_CLEARANCE = 1.0
"""Fewest spacings from a probe to a wall: nearer, it reads the first particle column or row, where
the wall cuts the kernel and the wall particles' pressures enter a pressure probe's fit, and its
readings stray more (three_layer_roll at spacing 0.025 m over 30 s: a pressure probe at the corner,
(0.01, 0.01) m, strays from its running median by up to +490 / -3700 Pa, one at two spacings by
+110 / -2400 Pa). The three-layer cases here keep two."""


def pre_run_warnings(case: Case) -> list[dict[str, str]]:
    """The warnings, each {"check": "steady_state" | "probe_at_wall" | "thin_layer", "field", "message"}."""
    return [*_steady_state(case), *_probes_at_walls(case), *_thin_layers(case)]


def warning_line(warning: dict[str, str]) -> str:
    """A warning as `slosh run` and `slosh check` print it."""
    return f"warning: {warning['field']}: {warning['message']}"


def shortest_wave_mode(case: Case) -> int:
    """The highest wave number n the particles carry: a wavelength 2 L / n of two spacings."""
    return max(1, math.floor(case.tank.length_m / case.resolution.spacing_m + 1e-9))


def ramp_leftover(detuning_rad_s: float, ramp_s: float) -> float:
    """The free oscillation a ramped start leaves in a mode, over the mode's forced response.

    For the drive's part near the mode, omega_n - omega = d, a start behind the ramp r(t) leaves
    |R(d)|, R(d) the integral of r'(t) exp(i d t): an abrupt start (no ramp) leaves 1, the
    half-cosine ramp r(t) = (1 - cos(pi t / T)) / 2 leaves pi^2 |cos(x / 2)| / |pi^2 - x^2|,
    x = |d| T, which falls as (pi / x)^2 once the ramp is long against the beat period 2 pi / |d|.
    """
    x = abs(detuning_rad_s) * ramp_s
    # cos(x / 2) / (pi - x) = sin(y) / (2 y), y = (pi - x) / 2: no 0 / 0 at x = pi.
    return math.pi**2 / 2 * abs(float(np.sinc((math.pi - x) / (2 * math.pi)))) / (math.pi + x)


@dataclass(frozen=True)
class Transient:
    """The free oscillation of one forced mode after the ramp, and how long it takes to settle."""

    mode: Mode
    drive_rad_s: float
    leftover: float  # over the mode's forced response, at the ramp's end (`ramp_leftover`)
    damping_ratio: float  # laminar
    decay_s: float  # 1 / (zeta omega_n), the e-folding time of its amplitude; inf undamped
    settling_s: float  # after the ramp, to fall within STEADY_TOLERANCE: decay_s ln(leftover / tolerance)


def slowest_transient(case: Case) -> Transient | None:
    """The forced mode whose free oscillation settles last after the ramp, over every sway and roll
    component and the odd modes n <= `shortest_wave_mode` of every branch, each at its laminar
    damping ratio; None where linear theory does not apply (blocks, heavy over light, no gravity)
    or there is nothing to settle."""
    drives = [c.omega for c in case.motion if isinstance(c, (Sway, Roll))]
    try:
        layers = stack(case)
    except CaseError:
        return None
    if not drives or layers.gravity_m_s2 <= 0:
        return None
    ramp_s = ramp_duration(case)
    slowest = None
    for n in range(1, shortest_wave_mode(case) + 1, 2):  # sway and roll force the odd modes
        for mode in wave_modes(layers, n):
            zeta = laminar_damping_ratio(layers, mode)
            decay_s = 1 / (zeta * mode.omega_rad_s) if zeta > 0 else math.inf  # NaN: inviscid layers
            for drive in drives:
                leftover = ramp_leftover(mode.omega_rad_s - drive, ramp_s)
                if leftover <= STEADY_TOLERANCE:
                    continue
                settling = decay_s * math.log(leftover / STEADY_TOLERANCE)
                if slowest is None or settling > slowest.settling_s:
                    slowest = Transient(mode, drive, leftover, zeta, decay_s, settling)
    return slowest


def _warning(check: str, field: str, message: str) -> dict[str, str]:
    return {"check": check, "field": field, "message": message}


def _steady_state(case: Case) -> list[dict[str, str]]:
    if not case.motion:
        return []
    end_s, ramp_s = case.time.end_s, ramp_duration(case)
    if end_s <= ramp_s:
        return [_warning("steady_state", "time.end_s", (
            f"the run ends at {end_s:g} s, inside the motion's ramp (until {ramp_s:.4g} s): the motion never "
            "reaches its full amplitude and no response is steady"
        ))]  # fmt: skip
    harmonics = [c for c in case.motion if isinstance(c, (Sway, Heave, Roll))]
    if not harmonics:
        return []  # a table has no period to be steady over
    after_s = end_s - ramp_s
    since = f"after the motion's ramp (until {ramp_s:.4g} s)" if ramp_s > 0 else "after the motion starts"
    period_s = max(2 * math.pi / c.omega for c in harmonics)
    if after_s < STEADY_PERIODS * period_s:
        return [_warning("steady_state", "time.end_s", (
            f"the run ends {after_s:.3g} s {since}, {after_s / period_s:.2g} periods of its slowest component "
            f"({period_s:.4g} s); `slosh analyze` reads a steady state over at least {STEADY_PERIODS} periods: "
            f"give time.end_s >= {ramp_s + STEADY_PERIODS * period_s:.4g}"
        ))]  # fmt: skip
    slowest = slowest_transient(case)
    if slowest is None or after_s >= slowest.settling_s:
        return []
    m = slowest.mode
    mode = f"the n = {m.n} mode of branch {m.branch} ({m.omega_rad_s:.4g} rad/s, driven at {slowest.drive_rad_s:.4g})"
    if math.isinf(slowest.decay_s):
        return [_warning("steady_state", "time.end_s", (
            f"{mode} has no laminar damping (its liquids have no viscosity): the free oscillation the start "
            "leaves in it never decays, and no response is steady"
        ))]  # fmt: skip
    return [_warning("steady_state", "time.end_s", (
        f"the run ends {after_s:.3g} s {since}; the start leaves {mode} a free oscillation {slowest.leftover:.0%} of "
        f"its forced response, which decays at its laminar damping ratio {slowest.damping_ratio:.2g} by 1/e "
        f"every {slowest.decay_s:.3g} s and falls within {STEADY_TOLERANCE:.0%} (`slosh analyze`'s steady "
        f"tolerance) only at t = {ramp_s + slowest.settling_s:.4g} s; until then the response beats (a real tank's "
        "front and back walls damp more than this 2-D floor)"
    ))]  # fmt: skip


def _probes_at_walls(case: Case) -> list[dict[str, str]]:
    spacing = case.resolution.spacing_m
    out = []
    for i, probe in enumerate(case.probes):
        if isinstance(probe, ElevationProbe):
            clearance, where, remedy = _column_clearance_m(case, probe.x_m), "column", ""
        elif isinstance(probe, PressureProbe) and probe.size_m is None:
            clearance, where = wall_distance_m(case, probe.x_m, probe.y_m), "row or column"
            remedy = ", or make it a sensor on the wall (size_m)"
        else:
            continue
        if clearance < WALL_CLEARANCE * spacing * (1 - 1e-9):
            out.append(_warning("probe_at_wall", f"probes.{i}", (
                f"{probe.kind} probe {probe.name!r} is {clearance:.3g} m from a wall, in the first particle {where} "
                f"at spacing {spacing:g} m, where the wall cuts the kernel and readings are noisy: move it at least "
                f"one spacing ({WALL_CLEARANCE * spacing:g} m) off the wall{remedy}"
            )))  # fmt: skip
    return out


def _column_clearance_m(case: Case, x_m: float) -> float:
    """Horizontal distance (m) from the vertical line x = x_m to the side walls and the baffles' faces."""
    faces = [max(abs(x_m - b.x_m) - b.thickness_m / 2, 0.0) for b in case.tank.baffles]
    return min(x_m, case.tank.length_m - x_m, *faces)


def _thin_layers(case: Case) -> list[dict[str, str]]:
    if not case.motion and not any(layer.wave for layer in case.layers):
        return []  # nothing moves: no internal wave to resolve
    try:
        layers = stack(case)
    except CaseError:
        return []
    if len(layers.names) < 2:
        return []  # one liquid: no internal mode
    spacing = case.resolution.spacing_m
    out = []
    first = 0
    # Adjacent layers of one fluid are one layer of the stack.
    for fluid, run in itertools.groupby(case.layers, key=lambda layer: layer.fluid):
        run = list(run)
        depth = sum(layer.depth_m for layer in run)
        if depth / spacing < INTERNAL_MODE_PARTICLES * (1 - 1e-9):
            out.append(_warning("thin_layer", f"layers.{first}.depth_m", (
                f"the {fluid} layer ({depth:g} m) is {depth / spacing:.3g} particles deep at spacing {spacing:g} m; "
                f"an internal mode's frequency is within 3% from {INTERNAL_MODE_PARTICLES} particles per layer "
                f"(docs/validation.md, \"Internal mode, free decay\": 2.7% low at 8, 4.9% at 4): use spacing_m <= "
                f"{depth / INTERNAL_MODE_PARTICLES:.3g}"
            )))  # fmt: skip
        first += len(run)
    return out
