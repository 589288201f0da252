"""The pre-run report: what a case is about to simulate, in the numbers an engineer checks first.

Printed by `slosh run` before it steps and kept in run.json under `pre_run`:

- per harmonic motion component, the linear mode of each branch nearest its resonance
  (`slosh.theory.modes`): sway and roll force the odd modes n = 1, 3, 5, ... at omega = omega_n;
  heave forces no linear wave, and its principal parametric resonance is omega = 2 omega_n,
  any n. Modes are searched up to n = L / spacing (a wavelength of two spacings, the
  shortest wave the particles carry);
- per interface, the free surface and each liquid/liquid interface, the Bond number
  Bo = delta_rho g L^2 / sigma (L the tank length; gravity over capillarity at the scale of
  the sloshing modes) and the Atwood number At = (rho_lower - rho_upper) / (rho_lower + rho_upper)
  (1 at the free surface, where no air phase is modelled; negative for heavy over light);
- the particles across the thinnest layer, depth / spacing;
- what each `auto` model switch became, and why, exactly as `slosh.scene` decided it;
- the warnings of `slosh.theory.pre_run_checks`: a run too short for a steady state, a probe at a
  wall, a layer too thin for its internal modes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..case import Case, Heave, Roll, Sway
from ..errors import CaseError
from ..scene import Scene, atwood_number, bond_number, interfaces
from .modes import Mode, Stack, stack, wave_modes
from .pre_run_checks import pre_run_warnings, shortest_wave_mode, warning_line


@dataclass(frozen=True)
class Resonance:
    """Where a kind of motion resonates: omega = multiple * omega_n, for the wave numbers n it forces."""

    multiple: float
    forces: Callable[[int], bool]
    rule: str


ANTISYMMETRIC = Resonance(1.0, lambda n: n % 2 == 1, "omega = omega_n, odd n")
RESONANCES = {
    "sway": ANTISYMMETRIC,
    "roll": ANTISYMMETRIC,
    "heave": Resonance(2.0, lambda n: True, "omega = 2 omega_n, any n (parametric)"),
}


def pre_run_report(case: Case, scene: Scene) -> dict[str, Any]:
    """The report as JSON-able data (see the module docstring); a Bond number without tension is inf (null in run.json)."""
    try:
        layers = stack(case)
        linear_theory = None
    except CaseError as e:
        layers, linear_theory = None, "; ".join(reason for _, reason in e.issues)
    return {
        "excitation": [_excitation(i, c, layers, case) for i, c in enumerate(case.motion) if c.dof in RESONANCES],
        "linear_theory": linear_theory,
        "interfaces": _interfaces(case, scene),
        "thinnest_layer": _thinnest_layer(case),
        "auto_models": {
            key: {"enabled": decision["enabled"], "why": decision["why"]}
            for key, decision in scene.models.items()
            if decision["setting"] == "auto"
        },
        "warnings": pre_run_warnings(case),
    }


def nearest_modes(layers: Stack, omega: float, resonance: Resonance, n_max: int) -> list[Mode]:
    """Per branch, the mode with multiple * omega_n nearest `omega` among the forced n <= n_max.

    Every branch's frequency grows with n, so the search stops at the first forced n whose
    lowest branch is already past resonance: every later mode is farther.
    """
    target = omega / resonance.multiple
    best: dict[int, Mode] = {}
    for n in filter(resonance.forces, range(1, n_max + 1)):
        modes = wave_modes(layers, n)
        for mode in modes:
            if mode.branch not in best or abs(mode.omega_rad_s - target) < abs(best[mode.branch].omega_rad_s - target):
                best[mode.branch] = mode
        if modes[-1].omega_rad_s > target:
            break
    return [best[branch] for branch in sorted(best)]


def _excitation(index: int, component: Sway | Heave | Roll, layers: Stack | None, case: Case) -> dict[str, Any]:
    resonance = RESONANCES[component.dof]
    modes = [] if layers is None else nearest_modes(layers, component.omega, resonance, shortest_wave_mode(case))
    return {
        "component": index,
        "dof": component.dof,
        "omega_rad_s": component.omega,
        "resonance": resonance.rule,
        "nearest_modes": [
            {
                "n": m.n,
                "branch": m.branch,
                "omega_n_rad_s": m.omega_rad_s,
                "omega_over_omega_n": component.omega / m.omega_rad_s,
            }
            for m in modes
        ],
    }


def _interfaces(case: Case, scene: Scene) -> list[dict[str, Any]]:
    """The free surface of each fluid that meets the air, then every pair of phases that meet (`scene.interfaces`)."""
    fluids = case.fluid_table()
    gravity = math.hypot(*scene.params["gravity_m_s2"])
    out = []
    for fluid in _fluids_under_air(case):
        props = fluids[fluid]
        out.append({
            "interface": "free_surface",
            "fluid": fluid,
            "delta_rho_kg_m3": props.density_kg_m3,
            "sigma_n_m": props.surface_tension_n_m,
            "bond_number": bond_number(props.density_kg_m3, gravity, case.tank.length_m, props.surface_tension_n_m),
            "atwood_number": atwood_number(0.0, props.density_kg_m3),
        })  # fmt: skip
    for contact in interfaces(case, scene.phases, gravity):
        out.append({
            "interface": contact.name,
            "delta_rho_kg_m3": contact.delta_rho_kg_m3,
            "sigma_n_m": contact.sigma_n_m,
            "bond_number": contact.bond_number,
            "atwood_number": contact.atwood_number,
        })  # fmt: skip
    return out


def _fluids_under_air(case: Case) -> list[str]:
    """The top layer's fluid, and the fluid of every block reaching above the layers."""
    top = sum(layer.depth_m for layer in case.layers)
    under_air = [case.layers[-1].fluid] if case.layers else []
    under_air += [block.fluid for block in case.blocks if block.y_m[1] > top]
    return list(dict.fromkeys(under_air))


def _thinnest_layer(case: Case) -> dict[str, Any] | None:
    if not case.layers:
        return None
    i, layer = min(enumerate(case.layers), key=lambda item: item[1].depth_m)
    return {
        "layer": i,
        "fluid": layer.fluid,
        "depth_m": layer.depth_m,
        "particles_across": layer.depth_m / case.resolution.spacing_m,
    }


def pre_run_text(report: dict[str, Any]) -> str:
    """The report as the few lines `slosh run` prints before it steps."""
    lines = []
    for e in report["excitation"]:
        modes = ", ".join(
            f"n={m['n']} branch {m['branch']} {m['omega_n_rad_s']:.4g} rad/s (omega/omega_n {m['omega_over_omega_n']:.3f})"
            for m in e["nearest_modes"]
        )
        modes = modes or f"no linear modes ({report['linear_theory']})"
        excitation = f"{e['dof']} {e['omega_rad_s']:.4g} rad/s, resonant at {e['resonance']}"
        lines.append(f"{excitation}; nearest per branch: {modes}")
    lines.append(
        "interfaces: "
        + "; ".join(
            f"{i['interface']}{' (' + i['fluid'] + ')' if 'fluid' in i else ''} "
            f"Bo = {i['bond_number']:.3g}, At = {i['atwood_number']:.4g}"
            for i in report["interfaces"]
        )
    )
    thinnest = report["thinnest_layer"]
    if thinnest is not None:
        lines.append(
            f"thinnest layer: layers.{thinnest['layer']} ({thinnest['fluid']}, {thinnest['depth_m']:g} m), "
            f"{thinnest['particles_across']:.3g} particles across"
        )
    lines += [f"{key}: {decision['why']}" for key, decision in report["auto_models"].items()]
    lines += [warning_line(w) for w in report["warnings"]]
    return "\n".join(lines)
