"""Typed surface of the compiled core, `slosh._core` (Rust, crate `mps-py`).

All quantities are SI: metres, seconds, kilograms, pascals. Positions are in the
tank-fixed frame, x along the tank, y up along the tank's vertical.
"""

from typing import Any, Self, TypedDict, final

import numpy as np
import numpy.typing as npt

from .errors import SloshError as SloshError

__all__ = [
    "DUMMY_WALL",
    "ESCAPED",
    "FLUID",
    "WALL",
    "BusyError",
    "DivergedError",
    "InputError",
    "InternalError",
    "Simulation",
    "SloshError",
    "__version__",
    "build_tank",
    "default_params",
    "tank_kinematics_history",
]

__version__: str

FLUID: int
"""`kind` code of a fluid particle (0)."""
WALL: int
"""`kind` code of a wall particle of the first type, which joins the PPE (1)."""
DUMMY_WALL: int
"""`kind` code of a wall particle of the second type, pressure interpolated (2)."""
ESCAPED: int
"""`kind` code of a fluid particle that left the tank and was removed from the flow (3): in no
neighbour list and no phase of a step, at rest where it left, without pressure. Only the core
marks a particle so (`escaped` "remove"); a scene is never built with it."""

class InputError(SloshError):
    """A parameter or an array handed to the core is invalid; the message names it."""

class InternalError(SloshError):
    """The core failed in a way it must not (a panic: a bug, to be reported with the case). No panic
    crosses into Python; the simulation it happened in refuses every later call."""

class BusyError(SloshError):
    """A simulation's arrays were read while another thread advances it; read them once `advance`
    returns."""

class DivergedError(SloshError):
    """The simulation stopped on a physical failure.

    `reason` is one of "non_finite", "left_domain", "escaped" (more particles left
    the tank than `escaped_limit` allows), "pressure_solve"; `step` is
    the step that failed, `time_s` the simulated time reached before it, and
    `particle_id` the first offending particle (or -1 where none applies).
    The particle arrays still hold the last good state.
    """

    reason: str
    step: int
    time_s: float
    particle_id: int

class TankParticles(TypedDict):
    position: npt.NDArray[np.float64]  # (N, 2), m
    kind: npt.NDArray[np.uint8]  # (N,), FLUID / WALL / DUMMY_WALL
    phase: npt.NDArray[np.uint32]  # (N,), index into the phase table; walls take 0

def build_tank(
    length_m: float,
    height_m: float,
    spacing_m: float,
    wall_layers: int,
    regions: list[tuple[float, float, float, float, int, tuple[float, float], tuple[float, float]]],
    baffles: list[tuple[float, float, float]],
) -> TankParticles:
    """Particles of a closed rectangular tank [0, L] x [0, H] on a square lattice.

    Lattice points sit at ((i + 1/2) s, (j + 1/2) s). `regions` are fluid
    regions (x0, x1, y0, y1, phase, bottom_wave, top_wave) in metres: x0 < x < x1
    and y0 + b cos(kb x) < y < y1 + a cos(ka x), each wave given as (amplitude m,
    wavenumber rad/m), (0, 0) for a flat edge; a lattice point takes the phase of
    the last region that contains it. `baffles` are vertical plates
    (x_centre, height, thickness) standing on the bottom. Walls are
    `wall_layers` particles thick; the layer touching the interior is WALL,
    the rest DUMMY_WALL.
    """

class AdvanceInfo(TypedDict):
    steps: int  # steps taken in this call
    time_s: float  # simulated time after the call
    dt_s: float  # last time step
    cg_iterations_mean: float
    cg_iterations_max: int
    cg_residual_max: float  # largest final relative residual of the calls' solves

@final
class Simulation:
    """A 2-D semi-implicit MPS simulation (Wen, Zhao & Wan 2021, section 1).

    Parameters
    ----------
    position, velocity : (N, 2) float64, m and m/s
    kind : (N,) uint8, FLUID / WALL / DUMMY_WALL
    phase : (N,) uint32, index into `phases`
    phases : list of dicts `{"density_kg_m3": float, "viscosity_pa_s": float}`
    spacing_m : initial particle spacing l0
    params : dict of model parameters; every key optional (see `default_params()`)
    domain_m : (x_min, x_max, y_min, y_max); a fluid particle outside it stops the run

    Notes
    -----
    The array properties (`position`, `velocity`, `pressure`, ...) are live, read-only views of the
    core's memory, without a copy: the next `advance` changes them under the reader. `snapshot()`
    gives copies. Reading them while another thread advances the simulation raises BusyError.
    """

    def __new__(
        cls,
        position: npt.NDArray[np.float64],
        velocity: npt.NDArray[np.float64],
        kind: npt.NDArray[np.uint8],
        phase: npt.NDArray[np.uint32],
        phases: list[dict[str, float]],
        spacing_m: float,
        params: dict[str, Any],
        domain_m: tuple[float, float, float, float],
    ) -> Self: ...
    def advance(
        self, steps: int | None = None, until_s: float | None = None, one_step: bool = False, fresh: bool = True
    ) -> AdvanceInfo:
        """Advance by `steps` steps, or until simulated time `until_s` (the steps are evened out to
        land on it). With `one_step`, only the next step of that sequence towards `until_s`, so that
        a caller observing every step takes the same steps; `fresh` rebuilds the preconditioner as
        the first solve of every advance does, and the later steps towards the same time pass
        False to keep it, as within one advance. Releases the GIL. Raises DivergedError."""
    def set_motion(
        self,
        harmonics: list[tuple[str, float, float, float]],
        center_m: tuple[float, float] = (0.0, 0.0),
        ramp_s: float = 0.0,
        table: dict[str, np.ndarray] | None = None,
    ) -> None:
        """Move the tank from the next step on; the simulation runs in the tank-fixed frame.

        harmonics: (dof, amplitude, omega_rad_s, phase_rad) with dof "sway" or "heave"
        (amplitude in m) or "roll" (amplitude in rad, counter-clockwise positive), each
        amplitude * sin(omega t + phase). center_m: the roll centre in the tank frame, m.
        ramp_s: a half-cosine ramp of the whole motion over this many seconds (0: none).
        table: float64 arrays "t_s" and any of "x_m", "y_m", "theta_rad", added to the
        harmonics through natural cubic splines (held at the end values outside the table).
        No harmonics and no table: the tank is at rest.
        """
    def restore_state(
        self,
        position: npt.NDArray[np.float64],
        velocity: npt.NDArray[np.float64],
        pressure: npt.NDArray[np.float64],
        time_s: float,
        steps: int,
        escaped: npt.NDArray[np.uint64] | None = None,
    ) -> None:
        """Put back a checkpoint of the same scene: (N, 2) positions (m) and velocities (m/s),
        (N,) pressures (Pa, the warm start of the next solve), the time (s) and step count, and
        the store indices of the fluid particles removed from the flow (`escaped`; none if left
        out). The continued run is bitwise identical to an uninterrupted one on the same threads."""
    @property
    def escaped_count(self) -> int:
        """Fluid particles removed from the flow since the start (kind ESCAPED)."""
    @property
    def escape_limit(self) -> int | None:
        """The most fluid particles the run may lose before a step fails with reason "escaped"
        (`escaped_limit`, `auto` resolved to 0.1% of the scene's fluid, rounded up); None where the first
        one out stops the run (`escaped` "stop")."""
    def stable_time_step(self) -> float:
        """The longest step the present state's flow allows, s: the per-unit-time scheme's adaptive
        rule (Courant 0.15, acceleration number 0.25, viscous number 0.125, the capillary limit)
        on the flow's own speed and acceleration, whatever rule the simulation steps by. A fixed
        step above it is unstable or inaccurate."""
    def snapshot(self) -> dict[str, Any]:
        """Copies of every particle array (`position`, `velocity`, `pressure`, `number_density`,
        `density`, `phase`, `particle_id`, `free_surface`, `kind`), with `time_s` and `step_count`:
        a stable state, where the properties are live read-only views that the next `advance`
        changes under the reader."""
    def wall_faces(self) -> tuple[npt.NDArray[np.uint64], npt.NDArray[np.float64]]:
        """The walls' faces: the sides of a first-type wall particle's cell that border the inside.
        The index of each face's particle, (F,), and its unit normal into the liquid, (F, 2)."""
    def wall_forces(self) -> npt.NDArray[np.float64]:
        """(N, 2) the liquid's force on each particle of the tank in the present state, N/m per
        unit width, in the tank frame; zero for fluid particles. The last solve's pressure on each
        wall face (the wall particle's pressure carried half a spacing to the face along rho f)
        plus the reaction of the viscous term of eq. (16); see docs/loads.md. Raises DivergedError
        if the present state cannot be gridded."""
    def tank_kinematics(self, t_s: float) -> dict[str, float]:
        """The tank's motion at t_s: x_m, y_m (displacement of the roll centre), theta_rad,
        their rates vx_m_s, vy_m_s, omega_rad_s and accelerations ax_m_s2, ay_m_s2, alpha_rad_s2."""
    @property
    def time_s(self) -> float: ...
    @property
    def step_count(self) -> int: ...
    @property
    def n_particles(self) -> int: ...
    # Live read-only views of the particle store (no copy). Valid until the
    # next call of `advance`; copy them to keep values.
    @property
    def position(self) -> npt.NDArray[np.float64]:
        """(N, 2) m."""
    @property
    def velocity(self) -> npt.NDArray[np.float64]:
        """(N, 2) m/s."""
    @property
    def pressure(self) -> npt.NDArray[np.float64]:
        """(N,) gauge pressure, Pa."""
    @property
    def number_density(self) -> npt.NDArray[np.float64]:
        """(N,) particle number density eq. (7), dimensionless."""
    @property
    def kind(self) -> npt.NDArray[np.uint8]:
        """(N,) FLUID / WALL / DUMMY_WALL / ESCAPED."""
    @property
    def phase(self) -> npt.NDArray[np.uint32]: ...
    @property
    def particle_id(self) -> npt.NDArray[np.uint64]:
        """(N,) stable particle id, fixed at construction."""
    @property
    def free_surface(self) -> npt.NDArray[np.bool_]:
        """(N,) True where eqs. (11)-(12) flag the particle as free surface."""
    @property
    def density(self) -> npt.NDArray[np.float64]:
        """(N,) density used in the PPE and the pressure gradient, kg/m^3."""
    def stats(self) -> dict[str, Any]:
        """Totals since construction: steps, cg_iterations_mean, cg_iterations_max,
        phase_seconds (dict of wall seconds per step phase), neighbour_rebuilds (builds of
        the neighbour list by steps, which keep it while it holds every pair), n0, lambda."""

def tank_kinematics_history(
    t_s: npt.NDArray[np.float64],
    harmonics: list[tuple[str, float, float, float]],
    center_m: tuple[float, float] = (0.0, 0.0),
    ramp_s: float = 0.0,
    table: dict[str, npt.NDArray[np.float64]] | None = None,
) -> dict[str, npt.NDArray[np.float64]]:
    """The tank's motion at each of the times t_s for `Simulation.set_motion`'s arguments,
    exactly as a simulation moves the tank: the keys of `Simulation.tank_kinematics`, each an
    array over t_s (zeros for a tank at rest)."""

def default_params() -> dict[str, Any]:
    """Every model parameter with its default value (keys and units in their names).

    The multiphase keys: `density_smoothing` (bool, eq. 14); `viscosity_mean` ("harmonic" | "arithmetic",
    eqs. 15-16); `collision` (bool), `collision_distance`, `collision_epsilon` (eqs. 23-24,
    each particle's own density); `surface_tension` (bool, eqs. 17-22),
    `surface_tension_radius` (r_s of eq. 20, ratio of the spacing),
    `interfacial_tension_n_m` (P x P list of lists for P phases, symmetric, zero diagonal,
    N/m), `free_surface_tension_n_m` (P values against air, N/m; zeros unless the case asks, and
    all zeros is off: the Young-Laplace pressure sigma kappa added to each free-surface particle's
    Dirichlet pressure, kappa from the normals of its free-surface neighbours, none within the
    Gaussian radius of a wall; needs `surface_tension`).
    """
