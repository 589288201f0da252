"""The case file: a YAML scene parsed into strict pydantic models.

Every length is in metres, time in seconds, angle in the unit its key names. Positions
are in the tank-fixed frame: origin at the bottom-left inner corner of the tank, x along
the bottom, y up the tank's vertical. Unknown keys are rejected; every error names the
file, the field path and the reason (see `slosh.errors.CaseError`).
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import yaml
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    PrivateAttr,
    ValidationError,
    ValidationInfo,
    field_validator,
    model_validator,
)
from pydantic_core import InitErrorDetails, PydanticCustomError

from ..errors import CaseError
from .fluids import BUILTIN_FLUIDS, FluidProperties
from .motion_table import read_motion_table
from .overrides import apply_overrides

RESERVED_COLUMNS = ("t_s", "tank_x_m", "tank_y_m", "tank_theta_rad")
"""Probe-log columns that are not probes: time and the tank's motion."""

MIN_PARTICLES_ACROSS = 4
"""Fewest particles allowed across the smallest fluid dimension (a layer's depth, a block's side)."""


def _reject_bool(value: Any) -> Any:
    # YAML 1.1 reads bare yes/no/on/off as booleans; a number field must not take them as 1/0.
    if isinstance(value, bool):
        raise PydanticCustomError("not_a_number", "expected a number, got a yes/no (boolean) value")
    return value


def _switch(value: Any) -> Any:
    # YAML 1.1 turns bare on/off/yes/no/true/false into booleans; map them back to words.
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, str) and value.lower() in {"yes", "true"}:
        return "on"
    if isinstance(value, str) and value.lower() in {"no", "false"}:
        return "off"
    return value


def _seconds_or_auto(value: Any) -> Any:
    # One message for a field that takes a time or the word auto, instead of one per member.
    if value == "auto":
        return value
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    if not (number and math.isfinite(value) and value >= 0):
        raise PydanticCustomError(
            "seconds_or_auto", "expected a time in s (>= 0, 0 for off) or auto, got {value}", {"value": repr(value)}
        )
    return float(value)


def _count_or_auto(value: Any) -> Any:
    # As _seconds_or_auto, for a count of particles.
    if value == "auto":
        return value
    if not (isinstance(value, int) and not isinstance(value, bool) and value >= 0):
        raise PydanticCustomError(
            "count_or_auto", "expected a count of particles (>= 0) or auto, got {value}", {"value": repr(value)}
        )
    return value


def real(**bounds: float) -> Any:
    """A finite number, not a yes/no, within `bounds` (pydantic's gt, ge, lt, le).

    The bounds sit on the number itself, inside the yes/no check, so that the JSON Schema gives them
    as its own keywords (exclusiveMinimum, maximum, ...); put outside it, pydantic writes them under
    its own names, which no schema reader knows.
    """
    return Annotated[float, Field(allow_inf_nan=False, **bounds), BeforeValidator(_reject_bool)]


def whole(**bounds: int) -> Any:
    """A whole number, not a yes/no, within `bounds`, which the JSON Schema gives as for `real`."""
    return Annotated[int, Field(**bounds), BeforeValidator(_reject_bool)]


Real = real()
Positive = real(gt=0)
NonNegative = real(ge=0)
Fraction = real(gt=0, le=1)
Radius = real(gt=1)  # an interaction radius, ratio of the spacing
Count = whole(gt=0)
Point = tuple[Real, Real]
Switch = Annotated[Literal["auto", "on", "off"], BeforeValidator(_switch)]
"""A model switch: `auto` lets the front-end decide from the scene (recorded in run.json)."""
OnOff = Annotated[Literal["on", "off"], BeforeValidator(_switch)]
"""A switch without `auto`: the scene cannot tell whether the user wants it."""
SecondsOrAuto = Annotated[NonNegative | Literal["auto"], BeforeValidator(_seconds_or_auto)]
CountOrAuto = Annotated[whole(ge=0) | Literal["auto"], BeforeValidator(_count_or_auto)]
"""A time in s, 0 for off, or `auto` for the one the scene gives."""


class StrictModel(BaseModel):
    """Base of every case model: unknown keys are errors, with a suggestion."""

    model_config = ConfigDict(extra="forbid")

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data: Any) -> Any:
        if isinstance(data, dict):
            allowed = list(cls.model_fields)
            unknown = [k for k in data if k not in allowed]
            if unknown:
                key = str(unknown[0])
                close = difflib.get_close_matches(key, allowed, n=2, cutoff=0.6)
                hint = f"did you mean {' or '.join(close)}?" if close else f"allowed: {', '.join(allowed)}"
                raise PydanticCustomError("unknown_key", "unknown key; {hint}", {"key": key, "hint": hint})
        return data


class Baffle(StrictModel):
    """A vertical plate standing on the tank bottom."""

    x_m: Real = Field(description="its centre line, m from the left wall")
    height_m: Positive = Field(description="height above the bottom, m; below the tank's")
    thickness_m: Positive = Field(description="thickness, m")


class Tank(StrictModel):
    """A closed rectangular tank [0, length_m] x [0, height_m] (inner dimensions)."""

    length_m: Positive = Field(description="inner length, m")
    height_m: Positive = Field(description="inner height, m")
    baffles: list[Baffle] = Field([], description="vertical plates standing on the bottom")


class Wave(StrictModel):
    """An initial standing wave on the top of a layer: displaced by a cos(n pi x / L).

    n = `mode`, a = `amplitude_m` (negative: a trough at the left wall), L the tank length,
    x from the left wall: the n-th standing mode of the tank, which leaves it from rest.
    """

    mode: whole(ge=1) = Field(description="n, the standing mode: n half wavelengths across the tank")
    amplitude_m: Real = Field(
        description="a, m (negative: a trough at the left wall); |a| less than half the depth of this layer and of "
        "the one above"
    )

    def wavenumber(self, length_m: float) -> float:
        """k = n pi / L, rad/m."""
        return self.mode * math.pi / length_m


class Layer(StrictModel):
    """A fluid layer spanning the tank's length; layers stack from the bottom up.

    `wave` displaces the layer's top (its interface with the layer above, or the free
    surface) at the start; the rest height stays the flat one.
    """

    fluid: str = Field(
        description="a built-in fluid (water, diesel, cyclohexane, dichloromethane) or one of the case's `fluids`"
    )
    depth_m: Positive = Field(description="depth at rest, m")
    wave: Wave | None = Field(None, description="an initial standing wave on the layer's top")


class Block(StrictModel):
    """A fluid rectangle, e.g. a dam-break column; drawn after the layers, so it replaces them."""

    fluid: str = Field(
        description="a built-in fluid (water, diesel, cyclohexane, dichloromethane) or one of the case's `fluids`"
    )
    x_m: Point = Field(description="[x0, x1], m, x0 < x1, inside the tank")
    y_m: Point = Field(description="[y0, y1], m, y0 < y1, inside the tank")

    @field_validator("x_m", "y_m")
    @classmethod
    def _ordered(cls, value: Point) -> Point:
        if not value[0] < value[1]:
            raise ValueError(f"range {list(value)} must be [low, high] with low < high")
        return value


class Fluid(StrictModel):
    """A user fluid (added to, or replacing one of, the built-in library)."""

    density_kg_m3: Positive = Field(description="density, kg/m^3")
    viscosity_pa_s: NonNegative = Field(description="dynamic viscosity, Pa s")
    surface_tension_n_m: NonNegative = Field(description="surface tension against air, N/m")

    def properties(self) -> FluidProperties:
        return FluidProperties(self.density_kg_m3, self.viscosity_pa_s, self.surface_tension_n_m)


class _Periodic(StrictModel):
    """A harmonic component A sin(omega t + phase); give omega_rad_s or frequency_hz."""

    omega_rad_s: Positive | None = Field(None, description="angular frequency omega, rad/s (or frequency_hz)")
    frequency_hz: Positive | None = Field(None, description="frequency f, Hz: omega = 2 pi f (or omega_rad_s)")
    phase_rad: Real = Field(0.0, description="phase, rad")

    @model_validator(mode="after")
    def _one_frequency(self) -> _Periodic:
        if (self.omega_rad_s is None) == (self.frequency_hz is None):
            raise ValueError("give exactly one of omega_rad_s and frequency_hz")
        return self

    @property
    def omega(self) -> float:
        """Angular frequency, rad/s."""
        return self.omega_rad_s if self.omega_rad_s is not None else 2 * math.pi * self.frequency_hz


class Sway(_Periodic):
    """Horizontal displacement x(t) = amplitude_m sin(omega t + phase_rad)."""

    dof: Literal["sway"]
    amplitude_m: Positive = Field(description="amplitude of x, m")


class Heave(_Periodic):
    """Vertical displacement y(t) = amplitude_m sin(omega t + phase_rad)."""

    dof: Literal["heave"]
    amplitude_m: Positive = Field(description="amplitude of y, m")


class Roll(_Periodic):
    """Rotation theta(t) = amplitude sin(omega t + phase_rad) about `center_m`, counter-clockwise positive."""

    dof: Literal["roll"]
    amplitude_deg: Positive | None = Field(None, description="amplitude of theta, deg (or amplitude_rad)")
    amplitude_rad: Positive | None = Field(None, description="amplitude of theta, rad (or amplitude_deg)")
    center_m: Point = Field(
        description="the roll axis [x, y], m, in the tank frame at rest; every rolling component turns about the same"
    )

    @model_validator(mode="after")
    def _one_amplitude(self) -> Roll:
        if (self.amplitude_deg is None) == (self.amplitude_rad is None):
            raise ValueError("give exactly one of amplitude_deg and amplitude_rad")
        return self

    @property
    def amplitude_in_rad(self) -> float:
        """The amplitude in radians, whichever of the two units the case gave it in."""
        return self.amplitude_rad or math.radians(self.amplitude_deg)

    @property
    def amplitude_in_deg(self) -> float:
        """The amplitude in degrees, whichever of the two units the case gave it in."""
        return self.amplitude_deg or math.degrees(self.amplitude_rad)


class Table(StrictModel):
    """Tabulated motion from a CSV file (see `slosh.case.motion_table`), path relative to the case file."""

    dof: Literal["table"]
    file: str = Field(description="CSV of t_s and any of x_m, y_m, theta_rad; its path relative to the case file")
    center_m: Point | None = Field(None, description="the roll axis [x, y], m; required when the table has theta_rad")

    _columns: dict[str, np.ndarray] = PrivateAttr(default_factory=dict)
    _path: Path = PrivateAttr(default=Path())

    @model_validator(mode="after")
    def _readable(self, info: ValidationInfo) -> Table:
        base = (info.context or {}).get("base_dir", Path.cwd())
        self._path = (Path(base) / self.file).absolute()
        self._columns = read_motion_table(self._path)
        if "theta_rad" in self._columns and self.center_m is None:
            raise ValueError("center_m (the roll axis) is required with a theta_rad column")
        return self

    @property
    def columns(self) -> dict[str, np.ndarray]:
        """The table's columns as read: t_s and any of x_m, y_m, theta_rad."""
        return self._columns

    @property
    def path(self) -> Path:
        """The file the table was read from, absolute (`file` is relative to the case file's folder)."""
        return self._path

    @property
    def rolls(self) -> bool:
        """Whether the table turns the tank."""
        return "theta_rad" in self._columns


Motion = Annotated[Sway | Heave | Roll | Table, Discriminator("dof")]


class Ramp(StrictModel):
    """Smooth start of the excitation over `periods` of the slowest component or `duration_s`."""

    periods: Positive | None = Field(None, description="T in periods of the slowest harmonic component")
    duration_s: Positive | None = Field(None, description="T, s")

    @model_validator(mode="after")
    def _one_length(self) -> Ramp:
        if (self.periods is None) == (self.duration_s is None):
            raise ValueError("give exactly one of periods and duration_s")
        return self


class Resolution(StrictModel):
    """The particle lattice."""

    spacing_m: Positive = Field(
        description="initial particle spacing l0, m; at least 4 particles must fit across every layer and block"
    )


class Time(StrictModel):
    """How long the run goes and how often it writes."""

    end_s: Positive = Field(description="simulated time the run ends at, s")
    probe_interval_s: Positive = Field(
        0.01, description="sampling interval of the diagnostics and of every probe without its own interval_s, s"
    )
    snapshot_interval_s: Positive = Field(
        0.1,
        description="interval of the snapshots, each with a checkpoint (and of the ParaView files of "
        "slosh run --vtk), s",
    )


GRAVITY_M_S2 = 9.81
"""The solver's default gravity, m/s^2: what a case that does not set physics.gravity_m_s2 runs with."""


def gravity_or_default(gravity_m_s2: float | None) -> float:
    """The gravity a case runs with, m/s^2, from its physics.gravity_m_s2 (None where it sets none)."""
    return GRAVITY_M_S2 if gravity_m_s2 is None else gravity_m_s2


STABILISER_RATES = (
    ("velocity_smoothing_epsilon", "velocity_smoothing_rate_per_s"),
    ("particle_shifting", "particle_shifting_rate_per_s"),
)
"""Stabilisers set by a share per step or by a rate per second (one or the other)."""


class Physics(StrictModel):
    """Model switches and parameters; a value left out takes the solver's default.

    Radii and the collision distance are ratios of the particle spacing.
    """

    viscosity: Switch = Field("auto", description="the viscous force, eqs. (15)-(16); auto: on")
    collision: Switch = Field("auto", description="the collision model, eqs. (23)-(24); auto: on")
    collision_distance: real(gt=0, lt=1) | None = Field(
        None, description="closest approach before collision, ratio of the spacing"
    )
    collision_epsilon: real(ge=0, le=1) | None = Field(None, description="restitution-like coefficient")
    stabilisation: Literal["per_step", "per_unit_time"] = Field(
        "per_unit_time",
        description="per_unit_time: every stabiliser a rate per second, no confining head, the pair PPE, the step "
        "of the flow; per_step: the confining contact head and shares per step (the earlier defaults, which "
        "over-damp internal waves: docs/stabilisation.md); each sets its own defaults of the stabilisers' keys",
    )
    projection_positions: Literal["predicted", "start"] | None = Field(
        None,
        description="where the projection reads the particles: the predicted x* (the paper's section 1.4) or the "
        "step's start",
    )
    gamma: real(ge=0, lt=1) | None = Field(
        None, description="mixed-source blend, eq. (9): the share of the number-density error pushed back per step"
    )
    density_relaxation_time_s: NonNegative | None = Field(
        None,
        description="tau, s: the number-density error relaxes as exp(-t / tau) at any step, in place of gamma's "
        "share per step when gamma is 0; 0 off",
    )
    divergence_relaxation_time_s: SecondsOrAuto | None = Field(
        None,
        description="theta, s: the lattice-scale divergence error, which the projection cannot remove, is projected "
        "at the rate 1 / theta instead of every step; auto: theta the lattice's response time; 0 off",
    )
    free_surface_depth: real(ge=0, le=1) | None = Field(
        None, description="a surface particle's depth below the liquid's edge, ratio of the spacing; 0: p = 0"
    )
    free_surface_head: Literal["pressure_gradient", "body_force", "uniform"] | None = Field(
        None,
        description="the gradient free_surface_depth's head is taken along; uniform: one head added after a "
        "p = 0 solve",
    )
    velocity_smoothing_epsilon: real(ge=0, le=0.5) | None = Field(
        None, description="XSPH stabiliser, a share per step; 0 turns it off"
    )
    velocity_smoothing_rate_per_s: NonNegative | None = Field(
        None, description="XSPH per second instead, 1/s: epsilon = rate dt; 0 off"
    )
    velocity_smoothing_scope: Literal["auto", "free_surface", "all"] | None = Field(
        None, description="XSPH's particles; auto: the gradient's need (free_surface with corrected, all with modified)"
    )
    particle_shifting: real(ge=0, le=1) | None = Field(
        None, description="Lind et al. (2012) shifting, A of D = A l0^2 per step; 0 turns it off"
    )
    particle_shifting_rate_per_s: NonNegative | None = Field(
        None, description="shifting per second instead, 1/s: A = rate dt; 0 off"
    )
    pressure_gradient: Literal["corrected", "modified"] | None = Field(
        None, description="the consistent gradient with contact repulsion, or eq. (13)"
    )
    ppe_density: Literal["pair", "particle"] | None = Field(
        None, description="1/rho_ij per pair in the PPE and the gradient, or eq. (9)'s rho_i"
    )
    pressure_repulsion_radius: Positive | None = Field(
        None, description="corrected: pairs closer than this ratio of the spacing repel"
    )
    pressure_repulsion_stiffness: real(ge=0) | None = Field(None, description="corrected: kappa of the contact weight")
    pressure_repulsion_head: real(ge=0, le=1) | None = Field(
        None, description="corrected: the share of the hydrostatic head in the repulsion's pressure"
    )
    radius_number_density: Radius | None = Field(None, description="r_e of the number density, ratio of the spacing")
    radius_gradient: Radius | None = Field(None, description="r_e of the gradient, ratio of the spacing")
    radius_laplacian: Radius | None = Field(None, description="r_e of the Laplacian, ratio of the spacing")
    surface_alpha: Positive | None = Field(None, description="a particle is on the free surface if n < alpha n0")
    surface_beta1: Fraction | None = Field(
        None, description="neighbour-count threshold of eqs. (11)-(12), at most surface_beta2"
    )
    surface_beta2: Fraction | None = Field(None, description="neighbour-count threshold of eqs. (11)-(12)")
    gravity_m_s2: real(ge=0) | None = Field(None, description="magnitude, m/s^2, along -y; 0 for a drop in free fall")
    surface_tension: Switch = Field(
        "auto",
        description="CSF with CCSF curvature, eqs. (17)-(22); auto: on when an interface's Bond number is below 1000, "
        "or with free_surface_tension",
    )
    density_smoothing: Switch = Field(
        "auto",
        description="eq. (14); auto: on when two phases that meet differ in density, off under "
        "stabilisation per_unit_time",
    )
    viscosity_mean: Literal["harmonic", "arithmetic"] | None = Field(
        None, description="the mean of a pair's viscosities: harmonic, eq. (16), or arithmetic"
    )
    surface_tension_radius: Radius | None = Field(
        None, description="Gaussian smoothing radius r_s of eq. (20), ratio of the spacing"
    )
    free_surface_tension: OnOff = Field(
        "off", description="also apply each liquid's tension against air at the free surface"
    )

    @model_validator(mode="after")
    def _betas_ordered(self) -> Physics:
        if (
            self.surface_beta1 is not None
            and self.surface_beta2 is not None
            and self.surface_beta1 > self.surface_beta2
        ):
            raise ValueError("surface_beta1 must not exceed surface_beta2")
        return self

    @model_validator(mode="after")
    def _share_or_rate(self) -> Physics:
        for share, rate in STABILISER_RATES:
            if getattr(self, share) and getattr(self, rate):
                raise ValueError(f"set {share} (a share per step) or {rate} (a rate per second), not both")
        return self

    @model_validator(mode="after")
    def _free_surface_tension_needs_the_model(self) -> Physics:
        if self.free_surface_tension == "on" and self.surface_tension == "off":
            raise ValueError("free_surface_tension on needs surface_tension on or auto")
        return self


class TimeStep(StrictModel):
    """`adaptive`: dt from the Courant and viscous limits, capped at dt_max_s, and with
    acceleration_number the body force's limit in place of the free-fall floor; `fixed`: dt_s."""

    rule: Literal["adaptive", "fixed"] = Field("adaptive", description="an adaptive or a fixed step")
    dt_s: Positive | None = Field(None, description="the fixed step, s (rule fixed only)")
    courant: Fraction | None = Field(None, description="C of dt <= C l0 / u_max")
    viscous_number: Positive | None = Field(None, description="K of dt <= K l0^2 / nu")
    dt_max_s: Positive | None = Field(None, description="the adaptive step's cap, s")
    acceleration_number: real(ge=0, le=1) | None = Field(
        None,
        description="C_a of dt <= C_a sqrt(l0 / |a|), a the fluid's largest acceleration (or body force); replaces "
        "the free-fall floor; 0 off",
    )

    @model_validator(mode="after")
    def _dt_with_fixed(self) -> TimeStep:
        if self.rule == "fixed" and self.dt_s is None:
            raise ValueError("rule fixed needs dt_s")
        if self.rule == "adaptive" and self.dt_s is not None:
            raise ValueError("dt_s is for rule fixed; adaptive uses courant and dt_max_s")
        if self.rule == "fixed" and self.acceleration_number:
            raise ValueError("acceleration_number is for rule adaptive; fixed takes dt_s")
        return self


class Solver(StrictModel):
    """The pressure solve, the time step and the threads; a value left out takes the solver's default."""

    ppe_tolerance: real(gt=0, lt=1) | None = Field(None, description="relative residual of the pressure solve")
    ppe_max_iterations: Count | None = Field(None, description="most iterations of a pressure solve")
    ppe_preconditioner: Literal["multigrid", "jacobi"] | None = Field(
        None, description="multigrid (smoothed aggregation, iterations nearly independent of size) or jacobi"
    )
    neighbour_skin: NonNegative | None = Field(None, description="neighbour-list margin, ratio of the spacing")
    time_step: TimeStep = Field(TimeStep(), description="the time-step rule")
    escaped: Literal["stop", "remove"] | None = Field(
        None,
        description="a fluid particle leaving the tank: stop the run (the default), or remove it from the flow "
        "and go on, counting it per phase in run.json and the diagnostics",
    )
    escaped_limit: CountOrAuto | None = Field(
        None,
        description="with escaped: remove, the most particles removed before the run stops; default auto, "
        "0.1% of the fluid particles, rounded up",
    )
    threads: whole(ge=0) | None = Field(None, description="solver threads; 0: all cores")


class _Probe(StrictModel):
    """What every probe has: its column name and its sampling interval.

    `interval_s` left out takes the case's `time.probe_interval_s` (filled in by `Case`).
    """

    name: str = Field(description="its column in probes.parquet")
    interval_s: Positive | None = Field(None, description="sampling interval, s; left out: time.probe_interval_s")


class ElevationProbe(_Probe):
    """Height of an interface on the vertical line x = x_m, minus its rest height, m."""

    kind: Literal["elevation"]
    x_m: Real = Field(description="the vertical line it reads on, m")
    interface: str = Field(
        "free_surface", description='free_surface, or "upper/lower": two fluids meeting in the tank, upper first'
    )


class PressureProbe(_Probe):
    """Gauge pressure at (x_m, y_m), Pa: fitted over a disc of `radius_m` (default 2 spacings), or with
    `size_m` the mean over the wall particles under a sensor of that length on the wall.

    `statistic`: `sample` reads the state at each sample time; `max` and `mean` are taken over every
    step since the probe's last sample, so that an impact shorter than the interval is not lost.
    """

    kind: Literal["pressure"]
    x_m: Real = Field(description="the point, m")
    y_m: Real = Field(description="the point, m")
    radius_m: Positive | None = Field(None, description="the disc the pressure is fitted over, m; default 2 spacings")
    size_m: Positive | None = Field(
        None,
        description="a sensor's length, m: the mean over the wall particles under it (on a wall; not with radius_m)",
    )
    statistic: Literal["sample", "max", "mean"] = Field(
        "sample", description="the reading at the sample time, or the max or mean over every step since the last"
    )


class FrontProbe(_Probe):
    """Leading edge of the fluid on the floor (within 2 spacings of it), m."""

    kind: Literal["front"]


LOAD_PARTS = ("left", "right", "bottom", "roof", "baffles")
"""The parts of the tank a load probe can split its force over; `baffles` is one part per baffle."""


class LoadProbe(_Probe):
    """The liquid's force on the tank per unit width, N/m, and its moment about `about_m`, N m/m.

    `about_m` left out is the roll centre of a rolling motion, else the tank's centre. `parts`
    adds each named part's share (`baffles`: baffle0, baffle1, ... in case order).
    """

    kind: Literal["load"]
    about_m: Point | None = Field(
        None,
        description="the point [x, y] the moment is taken about, m; left out: the roll centre, else the tank's centre",
    )
    parts: list[Literal["left", "right", "bottom", "roof", "baffles"]] = Field(
        [], description="the parts of the tank whose shares are logged too, each once"
    )


Probe = Annotated[ElevationProbe | PressureProbe | FrontProbe | LoadProbe, Discriminator("kind")]


class Case(StrictModel):
    """A complete scene: tank, fluids, motion, resolution, time, models, solver and probes."""

    name: str = Field(description="the case's name; the default output directory is runs/<name as a slug>")
    tank: Tank = Field(description="the tank")
    layers: list[Layer] = Field([], description="fluid layers, bottom to top, each filling the tank's length")
    blocks: list[Block] = Field([], description="fluid rectangles, drawn after the layers")
    fluids: dict[str, Fluid] = Field({}, description="fluids by name, added to or replacing the built-in ones")
    interfacial_tension_n_m: dict[str, Positive] = Field(
        {},
        description='tension per fluid pair "a/b", either order, N/m; a pair left out is estimated by Antonov\'s rule '
        "|sigma_a - sigma_b|",
    )
    motion: list[Motion] = Field([], description="components applied together; one table at most")
    ramp: Ramp | None = Field(None, description="a smooth start of the whole motion")
    resolution: Resolution = Field(description="the particle spacing")
    time: Time = Field(description="the run's end and output intervals")
    physics: Physics = Field(Physics(), description="the models and their parameters")
    solver: Solver = Field(Solver(), description="the pressure solve, the time step and the threads")
    probes: list[Probe] = Field([], description="what the probe log records, one or more columns each")

    _source: str = PrivateAttr(default="<case>")

    @model_validator(mode="after")
    def _probe_intervals(self) -> Case:
        for probe in self.probes:
            if probe.interval_s is None:
                probe.interval_s = self.time.probe_interval_s
        return self

    @model_validator(mode="after")
    def _scene(self) -> Case:
        """The checks across fields (`_scene_issues`), however the case is made: `Case(**d)`,
        `Case.model_validate(d)` or `load_case`. Each issue is a line error at its field, so pydantic's
        message names the field and the reason; `parse_case` turns them back into a CaseError."""
        issues = _scene_issues(self)
        if issues:
            errors = [_scene_error(self, path, reason) for path, reason in issues]
            raise ValidationError.from_exception_data(type(self).__name__, errors)
        return self

    @property
    def source(self) -> str:
        """The file the case came from, as given (for messages)."""
        return self._source

    def fluid_table(self) -> dict[str, FluidProperties]:
        """The built-in fluids with the case's own added or replacing them."""
        return BUILTIN_FLUIDS | {name: f.properties() for name, f in self.fluids.items()}

    def layer_interfaces(self) -> list[tuple[str, str, float]]:
        """(upper fluid, lower fluid, rest height m) of each boundary between layers of different fluids."""
        out = []
        bottom = 0.0
        for below, above in zip(self.layers, self.layers[1:], strict=False):
            bottom += below.depth_m
            if below.fluid != above.fluid:
                out.append((above.fluid, below.fluid, bottom))
        return out

    def resolved(self) -> dict[str, Any]:
        """The case with every default filled in, as plain JSON-able data."""
        return self.model_dump(mode="json")


def load_case(path: str | Path, overrides: Sequence[str] = ()) -> Case:
    """Read, override (`dotted.key=value` strings) and validate a case file; raises CaseError."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise CaseError(str(path), [("file", e.strerror or str(e))]) from None
    except UnicodeDecodeError as e:
        reason = f"not UTF-8 text: byte 0x{e.object[e.start]:02x} at offset {e.start} (save the file as UTF-8)"
        raise CaseError(str(path), [("file", reason)]) from None
    return parse_case(text, str(path), path.parent, overrides)


def parse_case(text: str, source: str, base_dir: Path, overrides: Sequence[str] = ()) -> Case:
    """Validate YAML `text`; `source` names it in messages, `base_dir` anchors relative paths."""
    data = _load_yaml(text, source)
    data = apply_overrides(data, overrides, source)
    try:
        case = Case.model_validate(data, context={"base_dir": base_dir})
    except ValidationError as e:
        raise CaseError(source, [_issue(err, data) for err in e.errors()]) from None
    case._source = source
    return case


def _load_yaml(text: str, source: str) -> dict[str, Any]:
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "yaml"
        reason = getattr(e, "problem", None) or str(e)
        raise CaseError(source, [(where, f"malformed YAML: {reason}")]) from None
    if not isinstance(data, dict):
        raise CaseError(source, [("(top level)", "a case file must be a mapping of keys to values")])
    return data


def _issue(err: dict[str, Any], data: Any) -> tuple[str, str]:
    """(dotted path, reason) of one pydantic error, with union tags dropped from the path; a scene
    check's own path and reason."""
    if err["type"] == SCENE_ERROR:
        return err["ctx"]["path"], err["ctx"]["reason"]
    path: list[str] = []
    node = data
    loc = (*err["loc"], err["ctx"]["key"]) if err["type"] == "unknown_key" else err["loc"]
    for part in loc:
        if (isinstance(node, list) and isinstance(part, int) and part < len(node)) or (
            isinstance(node, dict) and part in node
        ):
            node = node[part]
        elif isinstance(node, dict) and part in (node.get("dof"), node.get("kind")):
            continue  # a union member's tag, not a key of the input
        path.append(str(part))
    reason = "required field is missing" if err["type"] == "missing" else err["msg"]
    reason = reason.removeprefix("Value error, ")
    return ".".join(path) or "(top level)", reason


SCENE_ERROR = "scene"
"""The pydantic error type of a check across fields (`Case._scene`)."""


def _scene_error(case: Case, path: str, reason: str) -> InitErrorDetails:
    """One issue of `_scene_issues` as a pydantic line error at its field (the dotted path, list items by
    index), its input the case's value there."""
    location = tuple(int(part) if part.isdigit() else part for part in path.split("."))
    error = PydanticCustomError(SCENE_ERROR, "{reason}", {"reason": reason, "path": path})
    return InitErrorDetails(type=error, loc=location, input=_value_at(case, location))


def _value_at(case: Case, location: tuple[str | int, ...]) -> Any:
    """The case's value at `location` (None where a part is not there), for the error's input."""
    node: Any = case
    for part in location:
        try:
            node = node[part] if isinstance(node, (list, dict)) else getattr(node, str(part))
        except (KeyError, IndexError, AttributeError):
            return None
    return node


def _scene_issues(case: Case) -> list[tuple[str, str]]:
    """Checks across fields: everything inside the tank, fluids known, names unique, resolution fine enough."""
    length, height, spacing = case.tank.length_m, case.tank.height_m, case.resolution.spacing_m
    fluids = case.fluid_table()
    issues: list[tuple[str, str]] = []

    def known_fluid(path: str, name: str) -> None:
        if name not in fluids:
            issues.append((path, f"unknown fluid {name!r}; known: {', '.join(sorted(fluids))}"))

    def inside(path: str, value: float, low: float, high: float, what: str) -> None:
        if not low <= value <= high:
            issues.append((path, f"{value} m is outside the tank ({what} spans [{low}, {high}] m)"))

    for i, b in enumerate(case.tank.baffles):
        if not 0 < b.x_m - b.thickness_m / 2 < b.x_m + b.thickness_m / 2 < length:
            issues.append((f"tank.baffles.{i}.x_m", f"baffle must stand inside the tank's length {length} m"))
        if b.height_m >= height:
            issues.append((f"tank.baffles.{i}.height_m", f"baffle must be lower than the tank ({height} m)"))

    if not case.layers and not case.blocks:
        issues.append(("layers", "the tank holds no fluid: give layers or blocks"))
    total_depth = sum(layer.depth_m for layer in case.layers)
    if total_depth > height:
        issues.append(("layers", f"layers fill {total_depth:g} m of a {height:g} m tall tank"))
    dimensions: list[tuple[str, float]] = [("tank.length_m", length)] if case.layers else []
    for i, layer in enumerate(case.layers):
        known_fluid(f"layers.{i}.fluid", layer.fluid)
        dimensions.append((f"layers.{i}.depth_m", layer.depth_m))
        issues.extend(_wave_issues(case, i))
    for i, block in enumerate(case.blocks):
        known_fluid(f"blocks.{i}.fluid", block.fluid)
        for axis, (low, high), extent in (("x_m", block.x_m, length), ("y_m", block.y_m, height)):
            if low < 0 or high > extent:
                issues.append((f"blocks.{i}.{axis}", f"range [{low}, {high}] m is outside the tank [0, {extent}] m"))
            dimensions.append((f"blocks.{i}.{axis}", high - low))
    for path, size in dimensions:
        if size / spacing < MIN_PARTICLES_ACROSS:
            issues.append(
                (
                    "resolution.spacing_m",
                    f"{spacing:g} m leaves {size / spacing:.1f} particles across {path} ({size:g} m); "
                    f"at least {MIN_PARTICLES_ACROSS} are needed: use spacing_m <= {size / MIN_PARTICLES_ACROSS:g}",
                )
            )
            break

    pairs: set[frozenset[str]] = set()
    for pair in case.interfacial_tension_n_m:
        path = f"interfacial_tension_n_m.{pair}"
        found = _pair_issues(path, pair, fluids)
        issues.extend(found)
        if not found and frozenset(pair.split("/")) in pairs:
            issues.append((path, f"the pair {pair!r} is given twice (a tension does not depend on the order)"))
        pairs.add(frozenset(pair.split("/")))

    issues.extend(_motion_issues(case))
    seen: set[str] = set()
    for i, probe in enumerate(case.probes):
        if not probe.name or probe.name in RESERVED_COLUMNS or probe.name in seen:
            reserved = ", ".join(RESERVED_COLUMNS)
            issues.append(
                (f"probes.{i}.name", f"probe name {probe.name!r} is empty, reserved ({reserved}) or used twice")
            )
        seen.add(probe.name)
        if isinstance(probe, (ElevationProbe, PressureProbe)):
            inside(f"probes.{i}.x_m", probe.x_m, 0.0, length, "the length")
        if isinstance(probe, PressureProbe):
            inside(f"probes.{i}.y_m", probe.y_m, 0.0, height, "the height")
            if probe.size_m is not None:
                issues.extend(_sensor_issues(f"probes.{i}", probe, case))
        if isinstance(probe, ElevationProbe) and probe.interface != "free_surface":
            path = f"probes.{i}.interface"
            found = _pair_issues(path, probe.interface, fluids)
            issues.extend(found or _interface_issues(path, probe.interface, case))
        if isinstance(probe, LoadProbe):
            issues.extend(_load_issues(f"probes.{i}", probe, case))
    return issues


ON_WALL_M = 1e-6
"""A sensor (a pressure probe with size_m) must lie this close to a wall's surface, m."""


def _sensor_issues(path: str, probe: PressureProbe, case: Case) -> list[tuple[str, str]]:
    """A sensor sits on a wall: the tank's sides, bottom or roof, or a baffle's faces; not with radius_m."""
    issues: list[tuple[str, str]] = []
    if probe.radius_m is not None:
        issues.append((f"{path}.size_m", "a sensor averages the wall under it: give size_m or radius_m, not both"))
    x, y = probe.x_m, probe.y_m
    distance = wall_distance_m(case, x, y)
    if distance > ON_WALL_M:
        issues.append((f"{path}.size_m", f"a sensor lies on a wall, but ({x:g}, {y:g}) m is {distance:.3g} m from one"))
    return issues


def wall_distance_m(case: Case, x_m: float, y_m: float) -> float:
    """Distance (m) from the point (x_m, y_m) to the nearest wall surface: the tank's sides, bottom
    and roof, and each baffle's faces and top."""
    length, height, x, y = case.tank.length_m, case.tank.height_m, x_m, y_m
    distances = [abs(x), abs(x - length), abs(y), abs(y - height)]
    for b in case.tank.baffles:
        left, right = b.x_m - b.thickness_m / 2, b.x_m + b.thickness_m / 2
        for (x0, y0), (x1, y1) in (((left, 0), (left, b.height_m)), ((right, 0), (right, b.height_m)),
                                   ((left, b.height_m), (right, b.height_m))):  # fmt: skip
            distances.append(math.hypot(x - min(max(x, x0), x1), y - min(max(y, y0), y1)))
    return min(distances)


def _load_issues(path: str, probe: LoadProbe, case: Case) -> list[tuple[str, str]]:
    """A load probe's centre lies within the tank widened by its own size on every side; its parts
    are named once, and `baffles` only in a tank that has them."""
    issues: list[tuple[str, str]] = []
    length, height = case.tank.length_m, case.tank.height_m
    if probe.about_m is not None:
        x, y = probe.about_m
        if not (-length <= x <= 2 * length and -height <= y <= 2 * height):
            box = f"[{-length:g}, {2 * length:g}] x [{-height:g}, {2 * height:g}] m"
            issues.append(
                (f"{path}.about_m", f"{list(probe.about_m)} lies outside {box}, the tank widened by its size")
            )
    if len(set(probe.parts)) < len(probe.parts):
        issues.append((f"{path}.parts", f"{probe.parts} names a part twice"))
    if "baffles" in probe.parts and not case.tank.baffles:
        issues.append((f"{path}.parts", "baffles: the tank has no baffles (tank.baffles)"))
    return issues


def _motion_issues(case: Case) -> list[tuple[str, str]]:
    """One roll centre for every turning component, at most one table, a ramp only with a motion it can measure."""
    issues: list[tuple[str, str]] = []
    turning = [
        (i, tuple(c.center_m))
        for i, c in enumerate(case.motion)
        if isinstance(c, Roll) or (isinstance(c, Table) and c.rolls)
    ]
    for i, center in turning[1:]:
        if center != turning[0][1]:
            issues.append(
                (
                    f"motion.{i}.center_m",
                    f"{list(center)} differs from motion.{turning[0][0]}.center_m {list(turning[0][1])}: "
                    "every rolling component must turn about the same centre",
                )
            )
    tables = [i for i, c in enumerate(case.motion) if isinstance(c, Table)]
    for i in tables[1:]:
        issues.append((f"motion.{i}", "only one table component is allowed: merge the tables into one file"))
    if case.ramp is not None and not case.motion:
        issues.append(("ramp", "a ramp needs a motion to ramp"))
    elif case.ramp is not None and case.ramp.periods is not None and len(tables) == len(case.motion):
        issues.append(("ramp.periods", "a table has no period: give ramp.duration_s instead"))
    return issues


def _wave_issues(case: Case, i: int) -> list[tuple[str, str]]:
    """A layer's wave must keep each adjacent layer at least half its depth and stay inside the tank."""
    wave = case.layers[i].wave
    if wave is None:
        return []
    path = f"layers.{i}.wave.amplitude_m"
    size = abs(wave.amplitude_m)
    beside = [(f"layers.{i}", case.layers[i])]
    if i + 1 < len(case.layers):
        beside.append((f"layers.{i + 1}", case.layers[i + 1]))
    for name, layer in beside:
        if not size < layer.depth_m / 2:
            reason = f"|{wave.amplitude_m:g}| m must be less than half the depth of {name} ({layer.depth_m:g} m)"
            return [(path, reason)]
    if i + 1 < len(case.layers) and case.layers[i + 1].fluid == case.layers[i].fluid:
        reason = f"the layer above is also {case.layers[i].fluid}: there is no interface to displace"
        return [(f"layers.{i}.wave", reason)]
    top = sum(layer.depth_m for layer in case.layers[: i + 1]) + size
    if i + 1 == len(case.layers) and top > case.tank.height_m:
        return [(path, f"the crest at {top:g} m is above the lid of the {case.tank.height_m:g} m tall tank")]
    return []


def _interface_issues(path: str, pair: str, case: Case) -> list[tuple[str, str]]:
    """An interface probe must name two fluids that meet: adjacent layers (upper/lower) or a block's fluid."""
    upper, lower = pair.split("/")
    in_layers = [layer.fluid for layer in case.layers]
    in_blocks = {block.fluid for block in case.blocks}
    in_tank = set(in_layers) | in_blocks
    absent = [n for n in (upper, lower) if n not in in_tank]
    if absent:
        held = ", ".join(sorted(in_tank))
        return [(path, f"fluid {absent[0]!r} is not in the tank (its layers and blocks hold {held})")]
    if upper in in_blocks or lower in in_blocks:
        return []  # a block may sit anywhere: the probe looks for the transition where it is
    adjacent = [f"{a}/{b}" for a, b, _ in case.layer_interfaces()]
    if pair in adjacent:
        return []
    stack = ", ".join(in_layers)
    if f"{lower}/{upper}" in adjacent:
        reason = f"{pair!r} names the lower fluid first; an interface is 'upper/lower': use '{lower}/{upper}'"
    else:
        reason = f"{upper} and {lower} are not adjacent in the layer stack (bottom to top: {stack})"
    return [(path, f"{reason}; the interfaces are {', '.join(adjacent) or 'none'}")]


def _pair_issues(path: str, pair: str, fluids: dict[str, FluidProperties]) -> list[tuple[str, str]]:
    names = pair.split("/")
    if len(names) != 2 or names[0] == names[1]:
        return [(path, f"{pair!r} must name two different fluids as 'fluid_a/fluid_b'")]
    return [(path, f"unknown fluid {n!r}; known: {', '.join(sorted(fluids))}") for n in names if n not in fluids]
