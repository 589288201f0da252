"""The linear theory of a sweep's point (`slosh.theory.modes`): natural frequencies and the steady response
of each layer-interface elevation probe to the excitation, per unit excitation amplitude.

The excitation is the component that `slosh.analysis.analyze` measures the first harmonics against;
its amplitude is counted in the unit of `slosh.analysis.analyze.rao_amplitude` (a roll's in degrees, a
sway's in metres), and phases are the lead over the excitation's own phase in both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..analysis.analyze import excitation_of, rao_amplitude
from ..case import Case, LoadProbe, Roll, Sway
from ..errors import CaseError
from ..run.loads import about_point
from ..theory.modes import DEFAULT_DAMPING, component_loads, natural_modes, probe_responses, stack

THEORY_MODES = 5
"""Wave numbers n = 1..5 of the natural frequencies in the results, as `slosh modes` prints by default."""


@dataclass(frozen=True)
class Theory:
    """A point's linear theory: natural frequencies by (n, branch), rad/s, and per probe the steady
    amplitude (m) and phase (rad, relative to the excitation's displacement) of its interface."""

    natural_rad_s: dict[tuple[int, int], float]
    response: dict[str, tuple[float, float]]
    damping: float
    loads: dict[str, dict[str, tuple[float, float]]] = field(default_factory=dict)
    """Per load probe, its force and moment (`slosh.theory.modes.component_loads`): amplitude, phase (rad)."""


def excitation(case: Case) -> Sway | Roll | None:
    """The component a sweep's response is read against (`excitation_of`), None unless it is a sway or
    a roll (linear theory has no response to heave)."""
    chosen = excitation_of(case.resolved()["motion"], case.physics.gravity_m_s2)
    key = (chosen["dof"], chosen["omega_rad_s"])
    return next((c for c in case.motion if isinstance(c, (Sway, Roll)) and (c.dof, c.omega) == key), None)


def linear_theory(case: Case, damping: float = DEFAULT_DAMPING) -> Theory | None:
    """The case's linear theory, None where it does not apply (no layers, blocks, unstable stacking)."""
    try:
        modes = natural_modes(stack(case), THEORY_MODES)
    except CaseError:
        return None
    natural = {(m.n, m.branch): m.omega_rad_s for m in modes}
    return Theory(natural, _response(case, damping), damping, _loads(case, damping))


def _loads(case: Case, damping: float) -> dict[str, dict[str, tuple[float, float]]]:
    component = excitation(case)
    if component is None:
        return {}
    return {
        probe.name: {
            load: (value["amplitude"], math.radians(value["phase_deg"]))
            for load, value in component_loads(case, component, about_point(probe, case), damping).items()
        }
        for probe in case.probes
        if isinstance(probe, LoadProbe)
    }


def _response(case: Case, damping: float) -> dict[str, tuple[float, float]]:
    component = excitation(case)
    if component is None:
        return {}
    return {
        r.probe: (r.amplitude_m, math.radians(r.phase_deg))
        for r in probe_responses(case, damping)
        if r.dof == component.dof and r.omega_rad_s == component.omega
    }


def rao_curves(case: Case, omegas_rad_s: np.ndarray, damping: float = DEFAULT_DAMPING) -> dict[str, np.ndarray]:
    """Amplitude per unit excitation of each probe's linear response at each excitation frequency
    (the case with only the excitation's frequency changed), a load probe's under `<name>_force_x_n_per_m`
    and `<name>_moment_nm_per_m`; empty without an excitation or theory."""
    component = excitation(case)
    if component is None or linear_theory(case, damping) is None:
        return {}
    curves: dict[str, list[float]] = {}
    for omega in omegas_rad_s:
        moved = component.model_copy(update={"omega_rad_s": float(omega), "frequency_hz": None})
        moved_case = case.model_copy(update={"motion": [moved if c is component else c for c in case.motion]})
        for probe, (amplitude_m, _) in _response(moved_case, damping).items():
            curves.setdefault(probe, []).append(amplitude_m / rao_amplitude(component)[0])
        for probe, loads in _loads(moved_case, damping).items():
            for load, (amplitude, _) in loads.items():
                curves.setdefault(f"{probe}_{load}", []).append(amplitude / rao_amplitude(component)[0])
    return {probe: np.array(values) for probe, values in curves.items()}
