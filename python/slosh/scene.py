"""From a validated case to what the core takes: regions, phases, parameters and model choices.

This is also where features the solver does not have yet are refused, by field path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from .case import Case, ElevationProbe
from .errors import CaseError

# Case physics keys that map one to one onto core parameters of the same name.
_PHYSICS_PARAMS = (
    "collision_distance",
    "collision_epsilon",
    "gamma",
    "radius_number_density",
    "radius_gradient",
    "radius_laplacian",
    "surface_alpha",
    "surface_beta1",
    "surface_beta2",
)
_RADII = ("radius_number_density", "radius_gradient", "radius_laplacian")


@dataclass(frozen=True)
class Scene:
    """The core's inputs for a case.

    phases: fluid names, indexed by the particles' `phase`; phase_table: their properties
    for `Simulation`; regions: (x0, x1, y0, y1, phase) rectangles, m, later ones win;
    baffles: (x_centre, height, thickness), m; domain_m: the tank interior (x0, x1, y0, y1);
    params: the full core parameter dict; models: what each `auto` switch became, and why.
    """

    phases: list[str]
    phase_table: list[dict[str, float]]
    regions: list[tuple[float, float, float, float, int]]
    baffles: list[tuple[float, float, float]]
    wall_layers: int
    domain_m: tuple[float, float, float, float]
    params: dict[str, Any]
    models: dict[str, dict[str, Any]]


def check_supported(case: Case) -> None:
    """Raise CaseError naming every feature of the case that the solver cannot run yet."""
    issues: list[tuple[str, str]] = []

    def refuse(path: str, what: str) -> None:
        issues.append((path, f"not supported yet: {path} ({what})"))

    fluids = {region.fluid for region in (*case.layers, *case.blocks)}
    if len(fluids) > 1:
        refuse("layers" if case.layers else "blocks", f"{len(fluids)} different fluids make a multiphase scene")
    if case.motion:
        refuse("motion", "a moving tank")
    if case.ramp is not None:
        refuse("ramp", "a ramp of the tank motion")
    if case.interfacial_tension_n_m:
        refuse("interfacial_tension_n_m", "interfacial tension between fluids")
    if case.physics.surface_tension == "on":
        refuse("physics.surface_tension", "a surface tension model")
    if case.physics.density_smoothing == "on":
        refuse("physics.density_smoothing", "density smoothing across interfaces")
    if case.physics.viscosity_mean is not None:
        refuse("physics.viscosity_mean", "the viscosity mean across interfaces")
    for i, probe in enumerate(case.probes):
        if isinstance(probe, ElevationProbe) and probe.interface != "free_surface":
            refuse(f"probes.{i}.interface", "elevation of an interface between fluids")
    if issues:
        raise CaseError(case.source, issues)


def core_params(case: Case, defaults: dict[str, Any]) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
    """The core's parameter dict (its `defaults` overridden by the case) and the `auto` decisions."""
    params = dict(defaults)
    physics, solver, step = case.physics, case.solver, case.solver.time_step

    def put(key: str, value: Any) -> None:
        if key not in params:
            raise RuntimeError(f"the core has no parameter {key!r}; the front-end and slosh._core disagree")
        if value is not None:
            params[key] = value

    for key in _PHYSICS_PARAMS:
        put(key, getattr(physics, key))
    put("gravity_m_s2", None if physics.gravity_m_s2 is None else [0.0, -physics.gravity_m_s2])
    put("ppe_rel_tolerance", solver.ppe_tolerance)
    put("ppe_max_iterations", solver.ppe_max_iterations)
    put("neighbour_skin", solver.neighbour_skin)
    put("threads", solver.threads)
    put("dt_s", step.dt_s if step.rule == "fixed" else 0.0)
    put("courant", step.courant)
    put("viscous_number", step.viscous_number)
    put("dt_max_s", step.dt_max_s)

    models = {
        "viscosity": _decide(physics.viscosity, "the viscous term is cheap and every fluid has a viscosity"),
        "collision": _decide(physics.collision, "it keeps particles from clustering in splashes and near walls"),
    }
    for key, decision in models.items():
        put(key, decision["enabled"])
    return params, models


def _decide(switch: str, why_on: str) -> dict[str, Any]:
    if switch == "auto":
        return {"enabled": True, "setting": "auto", "why": f"auto: on, as {why_on}"}
    return {"enabled": switch == "on", "setting": switch, "why": "set in the case"}


def build_scene(case: Case, defaults: dict[str, Any]) -> Scene:
    """The core's inputs for `case`, with `defaults` the core's `default_params()`; CaseError if unsupported."""
    check_supported(case)
    fluid_table = case.fluid_table()
    phases: list[str] = []
    for region in (*case.layers, *case.blocks):
        if region.fluid not in phases:
            phases.append(region.fluid)
    length, height = case.tank.length_m, case.tank.height_m
    regions = []
    bottom = 0.0
    for layer in case.layers:
        regions.append((0.0, length, bottom, bottom + layer.depth_m, phases.index(layer.fluid)))
        bottom += layer.depth_m
    for block in case.blocks:
        regions.append((*block.x_m, *block.y_m, phases.index(block.fluid)))
    params, models = core_params(case, defaults)
    return Scene(
        phases=phases,
        phase_table=[
            {"density_kg_m3": fluid_table[n].density_kg_m3, "viscosity_pa_s": fluid_table[n].viscosity_pa_s}
            for n in phases
        ],
        regions=regions,
        baffles=[(b.x_m, b.height_m, b.thickness_m) for b in case.tank.baffles],
        wall_layers=math.ceil(max(params[key] for key in _RADII) - 1e-9),
        domain_m=(0.0, length, 0.0, height),
        params=params,
        models=models,
    )
