"""From a validated case to what the core takes: regions, phases, parameters and model choices.

Each `auto` switch is decided here from the scene, and the decision and its reason go to
run.json's `models`.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any

from ..case import STABILISER_RATES, Case
from ..case.fluids import FluidProperties, antonov_tension

SWITCHES = ("viscosity", "collision", "density_smoothing", "surface_tension")
"""The models a case switches `auto`, `on` or `off`: each decided here, into `models`."""
PER_UNIT_TIME = {
    "pressure_repulsion_head": 0.0,
    "gamma": 0.0,
    "particle_shifting": 0.0,
    "particle_shifting_rate_per_s": 20.0,
    "velocity_smoothing_epsilon": 0.0,
    "velocity_smoothing_rate_per_s": 100.0,
    "ppe_density": "pair",
    "projection_positions": "start",
    "divergence_relaxation_time_s": "auto",
    "free_surface_head": "uniform",
}
"""`physics.stabilisation: per_unit_time`: every stabiliser acts at a rate per second, none holds
the confining head, and the projection reads the step's start (docs/stabilisation.md,
"Stabilisers per unit time", for each value's measurement), with the density relaxation time of
`relaxation_time_s`; density smoothing is off under `auto` (`_smoothing_auto`). A key the case
sets wins."""
NO_GRAVITY_RELAXATION_S = 0.05
"""The density relaxation time of that scheme in a scene without gravity, s: the value the scheme
was first measured with, before the time was tied to gravity's (docs/stabilisation.md)."""


def relaxation_time_s(spacing_m: float, gravity_m_s2: float) -> float:
    """The per_unit_time scheme's density relaxation time: sqrt(l0 / g), the time in which gravity
    moves a particle from rest by half a spacing, so that the adaptive step's C_a sqrt(l0 / g)
    stays a quarter of it at any spacing and the volume is held within a few steps (22.6 ms at
    l0 = 5 mm: a three-layer rest tank's pressures within 0.4 / 1.4 / 2.5%, its surface 0.5 mm up
    in 3 s, against 1.7 / 3.5 / 7.4% and 2.8 mm at 0.05 s)."""
    return math.sqrt(spacing_m / gravity_m_s2) if gravity_m_s2 > 0 else NO_GRAVITY_RELAXATION_S


PER_UNIT_TIME_STEP = {"acceleration_number": 0.25, "dt_max_s": 0.02}
"""The adaptive step of that scheme: the body force's limit in place of the free-fall floor, and
a cap that leaves the step to the flow. A key the case sets wins."""
_RADII = ("radius_number_density", "radius_gradient", "radius_laplacian")

BOND_LIMIT = 1000.0
"""Surface tension is switched on by `auto` when an interface's Bond number is below this.

Bo = delta_rho g L^2 / sigma with L the tank length compares gravity with capillarity at the
scale of the tank's sloshing modes; at Bo = 1000 the capillary correction to a mode-1 wave's
frequency, about (pi^2 / Bo)^(1/2) relative, is 10%, so below it surface tension shapes the
flow and above it its cost buys nothing.
"""


@dataclass(frozen=True)
class Scene:
    """The core's inputs for a case.

    phases: fluid names, indexed by the particles' `phase`; phase_table: their properties
    for `Simulation`; regions: fluid rectangles with waved edges (see `Region`), later ones
    win; rest_regions: the same with every edge flat, the state rest heights refer to;
    baffles: (x_centre, height, thickness), m; domain_m: the tank interior (x0, x1, y0, y1);
    params: the full core parameter dict; models: what each `auto` switch became, and why.
    """

    phases: list[str]
    phase_table: list[dict[str, float]]
    regions: list[Region]
    rest_regions: list[Region]
    baffles: list[tuple[float, float, float]]
    wall_layers: int
    domain_m: tuple[float, float, float, float]
    params: dict[str, Any]
    models: dict[str, dict[str, Any]]


@dataclass(frozen=True)
class Interface:
    """Two phases whose regions touch, with what the `auto` decisions need."""

    name: str  # "upper/lower" for a boundary between layers, else the phases in table order
    phases: tuple[int, int]
    density_ratio: float  # heavier over lighter
    delta_rho_kg_m3: float
    sigma_n_m: float
    sigma_source: str
    bond_number: float  # delta_rho g L^2 / sigma, L the tank length; inf where sigma = 0
    atwood_number: float  # (rho_b - rho_a) / (rho_a + rho_b) for the name "a/b" (see `atwood_number`)


def bond_number(delta_rho_kg_m3: float, gravity_m_s2: float, length_m: float, sigma_n_m: float) -> float:
    """Bo = delta_rho g L^2 / sigma: gravity over capillarity at the tank's length L; inf where sigma = 0."""
    return delta_rho_kg_m3 * gravity_m_s2 * length_m**2 / sigma_n_m if sigma_n_m > 0 else math.inf


def atwood_number(rho_upper_kg_m3: float, rho_lower_kg_m3: float) -> float:
    """At = (rho_lower - rho_upper) / (rho_lower + rho_upper): positive for a stable stratification,
    negative for heavy over light (Rayleigh-Taylor); 1 at a free surface (no air phase is modelled)."""
    return (rho_lower_kg_m3 - rho_upper_kg_m3) / (rho_lower_kg_m3 + rho_upper_kg_m3)


def phase_names(case: Case) -> list[str]:
    """The phase table: the distinct fluids of the layers (bottom to top) then the blocks, in order of use."""
    return list(dict.fromkeys(region.fluid for region in (*case.layers, *case.blocks)))


Region = tuple[float, float, float, float, int, tuple[float, float], tuple[float, float]]
"""(x0, x1, y0, y1, phase, bottom wave, top wave): a fluid rectangle, m, whose bottom and top
edges are displaced by a cos(k x), each wave given as (a m, k rad/m); (0, 0) is flat."""

FLAT = (0.0, 0.0)


def regions(case: Case, phases: list[str], waves: bool = True) -> list[Region]:
    """The layers, bottom up, then the blocks; `waves=False` gives the flat rest state.

    A layer's wave displaces its top and the bottom of the layer above alike, so the two
    stay in contact.
    """
    out = []
    bottom, below = 0.0, FLAT
    for layer in case.layers:
        top = FLAT
        if waves and layer.wave is not None:
            top = (layer.wave.amplitude_m, layer.wave.wavenumber(case.tank.length_m))
        out.append((0.0, case.tank.length_m, bottom, bottom + layer.depth_m, phases.index(layer.fluid), below, top))
        bottom, below = bottom + layer.depth_m, top
    for block in case.blocks:
        out.append((*block.x_m, *block.y_m, phases.index(block.fluid), FLAT, FLAT))
    return out


def interfaces(case: Case, phases: list[str], gravity_m_s2: float) -> list[Interface]:
    """Every pair of phases that meet: in a layered scene the layers that share an edge; in a scene
    with blocks every pair, since blocks are liquid released to move (a drop falls into a pool, a
    dam breaks into another liquid) and two phases apart at the start may meet later."""
    fluids = case.fluid_table()
    layer_names = {frozenset((upper, lower)): f"{upper}/{lower}" for upper, lower, _ in case.layer_interfaces()}
    rects = regions(case, phases)
    present = sorted({r[4] for r in rects})
    if case.blocks:
        pairs = [(a, b) for k, a in enumerate(present) for b in present[k + 1 :]]
    else:
        pairs = sorted(
            {
                tuple(sorted((a[4], b[4])))
                for i, a in enumerate(rects)
                for b in rects[i + 1 :]
                if a[4] != b[4] and a[0] <= b[1] and b[0] <= a[1] and a[2] <= b[3] and b[2] <= a[3]
            }
        )
    return [_interface(case, phases[i], phases[j], (i, j), fluids, layer_names, gravity_m_s2) for i, j in pairs]


def _interface(
    case: Case,
    a: str,
    b: str,
    indices: tuple[int, int],
    fluids: dict[str, FluidProperties],
    layer_names: dict[frozenset[str], str],
    gravity_m_s2: float,
) -> Interface:
    fa, fb = fluids[a], fluids[b]
    sigma, source = pair_tension(case, a, b)
    delta_rho = abs(fa.density_kg_m3 - fb.density_kg_m3)
    light, heavy = sorted((a, b), key=lambda f: fluids[f].density_kg_m3)
    name = layer_names.get(frozenset((a, b)), f"{light}/{heavy}")  # upper/lower, as a layer interface
    upper, lower = name.split("/")
    return Interface(
        name=name,
        phases=indices,
        density_ratio=max(fa.density_kg_m3, fb.density_kg_m3) / min(fa.density_kg_m3, fb.density_kg_m3),
        delta_rho_kg_m3=delta_rho,
        sigma_n_m=sigma,
        sigma_source=source,
        bond_number=bond_number(delta_rho, gravity_m_s2, case.tank.length_m, sigma),
        atwood_number=atwood_number(fluids[upper].density_kg_m3, fluids[lower].density_kg_m3),
    )


def pair_tension(case: Case, a: str, b: str) -> tuple[float, str]:
    """Interfacial tension of fluids `a` and `b`, N/m, and where it comes from: the case, else Antonov's rule."""
    given = {frozenset(pair.split("/")): value for pair, value in case.interfacial_tension_n_m.items()}
    if frozenset((a, b)) in given:
        return given[frozenset((a, b))], "interfacial_tension_n_m in the case"
    fluids = case.fluid_table()
    sigma = antonov_tension(fluids[a].surface_tension_n_m, fluids[b].surface_tension_n_m)
    return sigma, "estimate |sigma_a - sigma_b| from the tensions against air (Antonov's rule)"


def core_params(case: Case, defaults: dict[str, Any]) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
    """The core's parameter dict (its `defaults` overridden by the case) and the `auto` decisions."""
    params = dict(defaults)
    physics, step = case.physics, case.solver.time_step
    if physics.stabilisation == "per_unit_time":
        for key, value in PER_UNIT_TIME.items():
            rate_of = dict(STABILISER_RATES).get(key)
            if rate_of is None or getattr(physics, rate_of) is None:
                params[key] = value
        if step.rule == "adaptive":
            params |= PER_UNIT_TIME_STEP
    # The case's keys are the core's names: each value it sets goes through as it is, but gravity,
    # a magnitude in the case, and the switches, decided below.
    given = {
        key: value
        for section in (physics, case.solver, step)
        for key, value in section
        if value is not None and key in params and key not in SWITCHES
    }
    if physics.gravity_m_s2 is not None:
        given["gravity_m_s2"] = [0.0, -physics.gravity_m_s2]
    params |= given
    # A stabiliser's rate per second stands in for its default share per step, and the reverse;
    # either set to 0 turns it off.
    for share, rate in STABILISER_RATES:
        if rate in given and share not in given:
            params[share] = 0.0
        if share in given and rate not in given:
            params[rate] = 0.0
    if physics.stabilisation == "per_unit_time" and physics.density_relaxation_time_s is None:
        g = math.hypot(*params["gravity_m_s2"])
        params["density_relaxation_time_s"] = relaxation_time_s(case.resolution.spacing_m, g)

    phases = phase_names(case)
    gravity = math.hypot(*params["gravity_m_s2"])
    contacts = interfaces(case, phases, gravity)
    models = {
        "viscosity": _decide(physics.viscosity, True, "the viscous term is cheap and every fluid has a viscosity"),
        "collision": _decide(physics.collision, True, "it keeps particles from clustering in splashes and near walls"),
        "density_smoothing": _decide(
            physics.density_smoothing, *_smoothing_auto(phases, contacts, physics.stabilisation)
        ),
        "surface_tension": _decide(physics.surface_tension, *_surface_tension_auto(case, contacts)),
        "viscosity_mean": {
            "setting": params["viscosity_mean"],
            "why": "set in the case" if physics.viscosity_mean else "the core's default (eq. 16, harmonic mean)",
        },
    }
    models["surface_tension"]["interfaces"] = [
        {
            "interface": c.name,
            "density_ratio": c.density_ratio,
            "delta_rho_kg_m3": c.delta_rho_kg_m3,
            "sigma_n_m": c.sigma_n_m,
            "sigma_source": c.sigma_source,
            "bond_number": c.bond_number,
        }
        for c in contacts
    ]
    for key in SWITCHES:
        params[key] = models[key]["enabled"]
    cpus = os.cpu_count() or 1
    if params.get("threads", 0) > cpus:
        # More threads than logical CPUs only contend, and thousands hang the pool's start.
        models["threads"] = {"setting": params["threads"], "used": cpus,
                             "why": f"capped at the machine's {cpus} logical CPUs"}  # fmt: skip
        params["threads"] = cpus

    fluids = case.fluid_table()
    # Every pair, touching or not: phases apart at the start may meet later.
    tension = [[0.0 if a == b else pair_tension(case, a, b)[0] for b in phases] for a in phases]
    free = [fluids[n].surface_tension_n_m if physics.free_surface_tension == "on" else 0.0 for n in phases]
    params["interfacial_tension_n_m"] = tension
    params["free_surface_tension_n_m"] = free
    return params, models


def _smoothing_auto(phases: list[str], contacts: list[Interface], stabilisation: str) -> tuple[bool, str]:
    if len(phases) == 1:
        return False, "one phase: there is no interface to smooth across"
    jumps = [c for c in contacts if c.density_ratio > 1.0]
    if not jumps:
        return False, "no two phases that meet differ in density"
    if stabilisation == "per_unit_time":
        return False, (
            "the pair PPE of physics.stabilisation per_unit_time carries the density jump: two layers at rest "
            "hold their bottom pressure within 1% up to a density ratio of 30 without it, and an internal wave "
            "keeps its frequency (docs/stabilisation.md)"
        )
    listed = ", ".join(f"{c.name} (density ratio {c.density_ratio:.4g})" for c in jumps)
    return True, f"the density jumps at {listed}"


def _surface_tension_auto(case: Case, contacts: list[Interface]) -> tuple[bool, str]:
    if case.physics.free_surface_tension == "on":
        return True, "physics.free_surface_tension is on"
    if not contacts:
        return False, "no liquid-liquid interface, and free-surface tension is off (physics.free_surface_tension)"
    bonds = ", ".join(f"{c.name} Bo = {c.bond_number:.3g}" for c in contacts)
    rule = f"Bond number delta_rho g L^2 / sigma (L = {case.tank.length_m:g} m, the tank length)"
    if any(c.bond_number < BOND_LIMIT for c in contacts):
        return True, f"an interface has {rule} below {BOND_LIMIT:g}: {bonds}"
    return False, f"every interface has {rule} of at least {BOND_LIMIT:g}: {bonds}"


def _decide(switch: str, auto_on: bool, why_auto: str) -> dict[str, Any]:
    if switch == "auto":
        return {"enabled": auto_on, "setting": "auto", "why": f"auto: {'on' if auto_on else 'off'}: {why_auto}"}
    return {"enabled": switch == "on", "setting": switch, "why": "set in the case"}


def threads_warning(scene: Scene) -> str | None:
    """The warning that the case's `solver.threads` was capped at the machine's CPUs, or None."""
    capped = scene.models.get("threads")
    if capped is None:
        return None
    return f"warning: solver.threads {capped['setting']}: {capped['why']}; running on {capped['used']}"


def resolved_case(case: Case, scene: Scene) -> dict[str, Any]:
    """`case.resolved()` with the physics and solver values the core runs with (`slosh check`'s
    output): each value the case leaves out as `scene.params` holds it (the core's default, or the
    stabilisation scheme's), each `auto` switch as its decision, on or off (`scene.models`), and
    gravity as its magnitude, all under the case's own keys, so that the result read as a case runs
    with the same settings. An `auto` the core decides as it runs (`divergence_relaxation_time_s`,
    `velocity_smoothing_scope`, `escaped_limit`) stays `auto`, and an adaptive step's `dt_s` null."""
    resolved = case.resolved()
    params = scene.params
    physics = resolved["physics"]
    for key in physics:
        if key in SWITCHES:
            physics[key] = "on" if scene.models[key]["enabled"] else "off"
        elif key == "gravity_m_s2":  # the core's is a vector, the case's the magnitude along -y
            physics[key] = math.hypot(*params[key])
        elif key in params:
            physics[key] = params[key]
    step = resolved["solver"]["time_step"]
    for section in (resolved["solver"], step):
        for key in section:
            if key in params and not (key == "dt_s" and step["rule"] == "adaptive"):
                section[key] = params[key]
    return resolved


def build_scene(case: Case, defaults: dict[str, Any]) -> Scene:
    """The core's inputs for `case`, with `defaults` the core's `default_params()`."""
    fluid_table = case.fluid_table()
    phases = phase_names(case)
    params, models = core_params(case, defaults)
    radii = [params[key] for key in _RADII]
    if params["surface_tension"]:
        radii.append(params["surface_tension_radius"])
    return Scene(
        phases=phases,
        phase_table=[
            {"density_kg_m3": fluid_table[n].density_kg_m3, "viscosity_pa_s": fluid_table[n].viscosity_pa_s}
            for n in phases
        ],
        regions=regions(case, phases),
        rest_regions=regions(case, phases, waves=False),
        baffles=[(b.x_m, b.height_m, b.thickness_m) for b in case.tank.baffles],
        wall_layers=math.ceil(max(radii) - 1e-9),
        domain_m=(0.0, case.tank.length_m, 0.0, case.tank.height_m),
        params=params,
        models=models,
    )
