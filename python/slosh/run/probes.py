"""Probes read from the particle field, in the tank frame.

Each probe is a pure function of particle arrays (positions in m, pressures in Pa), so
it can be checked on synthetic fields; `ProbeSet` evaluates the probes of a case.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..case import Case, ElevationProbe, FrontProbe, LoadProbe, PressureProbe, Probe
from ..errors import UsageError
from ..kinds import FLUID, WALL
from .loads import LOAD_METHOD, LoadReader, wall_parts

SURFACE_GAP_BINS = 2
"""Empty bins above a filled one that make it a surface: one missing particle is not a surface."""

ELEVATION_METHOD = (
    "fluid particles with |x - x_m| < spacing are binned along y in bins one spacing tall "
    f"from the floor; a filled bin followed by at least {SURFACE_GAP_BINS} empty bins (or by "
    "the top of the particles) is a surface; of the surface nearest the rest height, the highest "
    f"particle within {SURFACE_GAP_BINS} spacings below its top is taken on each side of x_m, and "
    "the surface is the line between the two at x_m plus half a spacing (the one particle plus "
    "half a spacing where one side has none), reported minus the rest height; a dry "
    "strip reads a surface at the floor (0 m). The rest height is the lowest surface of the "
    "particles of the scene with every layer flat (an initial wave left out)."
)
INTERFACE_WINDOW_BINS = 3
"""Bins on each side of a candidate interface that must be mostly of that side's phase.

Three, not one: a stray particle of one phase among the other is not an interface; a majority,
not all: a mixed bin at a ruffled interface must not hide it.
"""

INTERFACE_METHOD = (
    "fluid particles of the two named phases with |x - x_m| < spacing are binned along y in "
    "bins one spacing tall from the floor; a bin belongs to the phase with more particles in it "
    "(empty and tied bins are skipped); an interface is where a lower-phase bin is followed by "
    f"an upper-phase bin, the {INTERFACE_WINDOW_BINS} bins up to it hold more lower- than "
    f"upper-phase bins and the {INTERFACE_WINDOW_BINS} from the next one more upper- than "
    "lower-phase bins (fewer where the strip's particles of those phases end), at the midpoint "
    "between the highest lower-phase particle of the last lower bin and the lowest upper-phase "
    "particle of the first upper bin; the interface nearest the rest height is reported, minus "
    "the rest height. A strip holding only the lower phase reads its top plus half a spacing, "
    "only the upper phase its bottom minus half a spacing; NaN when it holds neither, or no "
    "transition. The rest height is the lowest interface of the particles of the scene with "
    "every layer flat (an initial wave left out)."
)
PRESSURE_METHOD = (
    "gauge pressure at (x_m, y_m): the weighted linear least-squares fit, evaluated at the point, "
    "of the pressures of the wall particles and of the fluid particles of the phase at the point "
    "(that of the nearest fluid particle) within radius_m of it, weighted by 1 - r / radius_m, so "
    "that the kink of p(y) at an interface is not averaged across; where those particles do not "
    "span two directions, the weighted mean of every fluid and wall particle within radius_m; NaN "
    "when there is no such particle, and at t = 0, before the first pressure solve"
)
SENSOR_METHOD = (
    "gauge pressure of a sensor size_m long on the wall at (x_m, y_m): the mean pressure of the "
    "first-type wall particles with a face (a side of the particle's cell bordering the inside) "
    "whose centre lies within size_m / 2 of the point; NaN at t = 0, before the first pressure solve"
)
STATISTIC_METHOD = {
    "sample": "the reading at the sample time",
    "max": "the largest reading over every step since the probe's last sample (the sample time's included)",
    "mean": "the mean reading over every step since the probe's last sample (the sample time's included)",
}
FIT_SPREAD = 0.05
"""The linear fit is taken when the smaller principal spread (standard deviation) of its
particles' weighted offsets is at least this fraction of the probe's radius; below it they lie
near a line (one row) and give no gradient across it."""
FRONT_METHOD = (
    "leading edge on the floor: largest x of fluid particles with y < 2 spacings that have another "
    "fluid particle within 1.5 spacings (a lone particle ahead is spray, not the surge), plus half "
    "a spacing (a particle stands for a square one spacing wide); NaN when none"
)
FRONT_CONTACT_SPACINGS = 1.5
"""A floor particle belongs to the surge when another fluid particle is this close (spacings)."""

SAMPLING_METHOD = (
    "a row at every multiple of the case's time.probe_interval_s (the times of the diagnostics "
    "too) and of each probe's own interval_s (in its description), counted from t = 0; the "
    "tank's motion at every row; a probe not due at a row is null there (NaN is a reading that "
    "found nothing)"
)
BEFORE_FIRST_SOLVE = (
    "the row at t = 0 comes before the first pressure solve, when the particles still hold their "
    "initial 0 Pa: every pressure and load column is NaN there (no reading; null marks a probe not "
    "due), and the elevation, front and tank-motion columns are read from the initial particles"
)
"""The probe log's metadata on its first row (key `before_first_solve`)."""


def surface_heights(y: np.ndarray, spacing_m: float) -> np.ndarray:
    """Heights (m) of every surface in a strip whose fluid particles sit at heights `y` (see ELEVATION_METHOD)."""
    if y.size == 0:
        return np.zeros(1)
    bins = np.maximum(np.floor(y / spacing_m), 0).astype(np.int64)
    filled = np.bincount(bins, minlength=bins.max() + 1 + SURFACE_GAP_BINS) > 0
    above_empty = np.ones(filled.size, dtype=bool)
    for shift in range(1, SURFACE_GAP_BINS + 1):
        above_empty[:-shift] &= ~filled[shift:]
    tops = np.flatnonzero(filled & above_empty)
    highest = np.full(filled.size, -np.inf)
    np.maximum.at(highest, bins, y)
    return highest[tops] + spacing_m / 2


def surface_height(position: np.ndarray, kind: np.ndarray, x_m: float, spacing_m: float, near_m: float) -> float:
    """Height (m) of the free surface on the vertical line x = x_m nearest the height `near_m`
    (see ELEVATION_METHOD)."""
    strip = (kind == FLUID) & (np.abs(position[:, 0] - x_m) < spacing_m)
    x, y = position[strip, 0], position[strip, 1]
    heights = surface_heights(y, spacing_m)
    height = float(heights[np.argmin(np.abs(heights - near_m))])
    # The gap above the surface's highest particle is empty, so y <= height holds it and those under it.
    below = (y <= height) & (y >= height - (SURFACE_GAP_BINS + 0.5) * spacing_m)
    left, right = below & (x <= x_m), below & (x > x_m)
    if not (left.any() and right.any()):
        return height
    k_left, k_right = (int(np.argmax(np.where(side, y, -np.inf))) for side in (left, right))
    (x_left, y_left), (x_right, y_right) = (x[k_left], y[k_left]), (x[k_right], y[k_right])
    share = (x_m - x_left) / (x_right - x_left)
    return float(y_left + share * (y_right - y_left) + spacing_m / 2)


def interface_heights(y_lower: np.ndarray, y_upper: np.ndarray, spacing_m: float) -> np.ndarray:
    """Heights (m) of every interface in a strip with lower-phase particles at `y_lower`, upper at `y_upper`.

    See INTERFACE_METHOD; an array holding NaN when there is none.
    """
    if y_upper.size == 0:
        return np.array([y_lower.max() + spacing_m / 2 if y_lower.size else math.nan])
    if y_lower.size == 0:
        return np.array([y_upper.min() - spacing_m / 2])
    bin_lower = np.maximum(np.floor(y_lower / spacing_m), 0).astype(np.int64)
    bin_upper = np.maximum(np.floor(y_upper / spacing_m), 0).astype(np.int64)
    n_bins = max(bin_lower.max(), bin_upper.max()) + 1
    side = np.sign(np.bincount(bin_lower, minlength=n_bins) - np.bincount(bin_upper, minlength=n_bins))
    decided = np.flatnonzero(side != 0)  # +1: a lower-phase bin, -1: an upper-phase bin
    seq = side[decided]
    heights = []
    window = INTERFACE_WINDOW_BINS
    for k in np.flatnonzero((seq[:-1] > 0) & (seq[1:] < 0)):
        if seq[max(0, k - window + 1) : k + 1].sum() > 0 and seq[k + 1 : k + 1 + window].sum() < 0:
            top = y_lower[bin_lower == decided[k]].max()
            bottom = y_upper[bin_upper == decided[k + 1]].min()
            heights.append((top + bottom) / 2)
    return np.array(heights or [math.nan])


def interface_height(
    position: np.ndarray,
    kind: np.ndarray,
    phase: np.ndarray,
    upper: int,
    lower: int,
    x_m: float,
    spacing_m: float,
    near_m: float,
) -> float:
    """Height (m) of the interface between phases `upper` and `lower` on the line x = x_m nearest `near_m`."""
    strip = (kind == FLUID) & (np.abs(position[:, 0] - x_m) < spacing_m)
    y = position[:, 1]
    heights = interface_heights(y[strip & (phase == lower)], y[strip & (phase == upper)], spacing_m)
    distance = np.abs(heights - near_m)
    if np.all(np.isnan(distance)):
        return math.nan
    return float(heights[np.nanargmin(distance)])


def probe_pressure(
    position: np.ndarray,
    kind: np.ndarray,
    pressure: np.ndarray,
    x_m: float,
    y_m: float,
    radius_m: float,
    phase: np.ndarray | None = None,
) -> float:
    """Gauge pressure (Pa) at (x_m, y_m) from the fluid and wall particles within `radius_m`, see
    PRESSURE_METHOD (every fluid particle of one phase where `phase` is None)."""
    offset = (position - np.array([x_m, y_m])) / radius_m
    r = np.hypot(offset[:, 0], offset[:, 1])
    near_fluid, near_wall = (kind == FLUID) & (r < 1.0), (kind == WALL) & (r < 1.0)
    every = near_fluid | near_wall
    if not every.any():
        return math.nan
    if phase is not None and near_fluid.any():
        near_fluid &= phase == phase[np.flatnonzero(near_fluid)[np.argmin(r[near_fluid])]]
    fitted = near_fluid | near_wall
    weight = 1.0 - r
    fit = _linear_fit_at_origin(weight[fitted], offset[fitted], pressure[fitted])
    if fit is not None:
        return fit
    return float(weight[every] @ pressure[every] / weight[every].sum())


def _linear_fit_at_origin(weight: np.ndarray, offset: np.ndarray, value: np.ndarray) -> float | None:
    """Value at offset 0 of the weighted linear least-squares fit of `value` over `offset` (in
    radii); None where the offsets span less than FIT_SPREAD across."""
    w = weight / weight.sum()
    centre = w @ offset
    spread = (offset - centre).T @ ((offset - centre) * w[:, None])
    if np.linalg.eigvalsh(spread)[0] < FIT_SPREAD**2:
        return None
    mean = float(w @ value)
    gradient = np.linalg.solve(spread, (offset - centre).T @ (w * (value - mean)))
    return mean - float(gradient @ centre)


def front_position(position: np.ndarray, kind: np.ndarray, spacing_m: float) -> float:
    """Leading edge (m) of the fluid on the floor, see FRONT_METHOD."""
    fluid = position[kind == FLUID]
    on_floor = fluid[fluid[:, 1] < 2 * spacing_m]
    reach2 = (FRONT_CONTACT_SPACINGS * spacing_m) ** 2
    for x, y in on_floor[np.argsort(-on_floor[:, 0])]:
        if np.count_nonzero((fluid[:, 0] - x) ** 2 + (fluid[:, 1] - y) ** 2 < reach2) > 1:
            return float(x + spacing_m / 2)
    return math.nan


@dataclass(frozen=True)
class ProbeColumn:
    """One output column: its name, unit and how it is measured."""

    name: str
    unit: str
    description: dict[str, object]


class ProbeSet:
    """The probes of a case, with rest heights taken from the particles of the rest state.

    `position`, `kind` and `phase` are that rest state: the initial particles, or for a scene
    whose layers start with a wave, the particles of the same scene with flat layers.

    `phase` holds the particles' phase indices and `phases` the fluid names they index (needed
    by interface probes only; by default every particle is of phase 0). Load probes need the
    `case` (the tank's parts and the motion's centre), sensors (pressure probes with size_m) the
    walls' `faces` (`slosh._core.Simulation.wall_faces`).

    A pressure probe whose statistic is `max` or `mean` is read at every step through `observe`;
    `sample` then gives the statistic since the probe's last sample and starts the next.
    """

    def __init__(
        self,
        probes: list[Probe],
        spacing_m: float,
        position: np.ndarray,
        kind: np.ndarray,
        phase: np.ndarray | None = None,
        phases: list[str] | None = None,
        case: Case | None = None,
        faces: tuple[np.ndarray, np.ndarray] | None = None,
    ):
        self._probes = list(probes)
        self._sensors = {
            p.name: sensor_particles(p, position, spacing_m, faces)
            for p in self._probes
            if isinstance(p, PressureProbe) and p.size_m is not None
        }
        self._statistics: dict[str, list[float]] = {
            p.name: [] for p in self._probes if isinstance(p, PressureProbe) and p.statistic != "sample"
        }
        loads = [p for p in self._probes if isinstance(p, LoadProbe)]
        self._loads: dict[str, LoadReader] = {}
        if loads:
            if case is None:
                raise UsageError("load probes need the case: its tank's parts and its motion's centre")
            parts = wall_parts(position, kind, case)
            self._loads = {p.name: LoadReader(p, case, parts) for p in loads}
        self._spacing = spacing_m
        phases = phases or []
        self._pairs: list[tuple[int, int] | None] = []
        for p in self._probes:
            if isinstance(p, ElevationProbe) and p.interface != "free_surface":
                upper, lower = p.interface.split("/")
                if upper not in phases or lower not in phases:
                    raise UsageError(f"probe {p.name}: {p.interface} names a fluid not among the phases {phases}")
                self._pairs.append((phases.index(upper), phases.index(lower)))
            else:
                self._pairs.append(None)
        phase = np.zeros(len(kind), dtype=np.uint32) if phase is None else phase
        self._rest = [
            self._elevation(p, pair, position, kind, phase, near_m=0.0) if isinstance(p, ElevationProbe) else 0.0
            for p, pair in zip(self._probes, self._pairs, strict=True)
        ]

    def _elevation(
        self,
        probe: ElevationProbe,
        pair: tuple[int, int] | None,
        position: np.ndarray,
        kind: np.ndarray,
        phase: np.ndarray,
        near_m: float,
    ) -> float:
        if pair is None:
            return surface_height(position, kind, probe.x_m, self._spacing, near_m)
        return interface_height(position, kind, phase, *pair, probe.x_m, self._spacing, near_m)

    def radius(self, probe: PressureProbe) -> float:
        """Averaging radius of a pressure probe, m (default two spacings)."""
        return probe.radius_m if probe.radius_m is not None else 2 * self._spacing

    @property
    def columns(self) -> list[ProbeColumn]:
        """Name, unit and measurement description of each probe, in case order."""
        out = []
        for probe, pair, rest in zip(self._probes, self._pairs, self._rest, strict=True):
            fields = probe.model_dump(mode="json")
            if isinstance(probe, ElevationProbe):
                method = ELEVATION_METHOD if pair is None else INTERFACE_METHOD
                out.append(ProbeColumn(probe.name, "m", fields | {"rest_height_m": rest, "method": method}))
            elif isinstance(probe, PressureProbe):
                if probe.size_m is None:
                    fields["radius_m"] = self.radius(probe)
                method = PRESSURE_METHOD if probe.size_m is None else SENSOR_METHOD
                statistic = STATISTIC_METHOD[probe.statistic]
                out.append(ProbeColumn(probe.name, "Pa", fields | {"method": method, "statistic_method": statistic}))
            elif isinstance(probe, LoadProbe):
                reader = self._loads[probe.name]
                fields["about_m"] = reader.about.tolist()
                for name, unit in zip(reader.names, reader.units, strict=True):
                    out.append(ProbeColumn(name, unit, fields | {"method": LOAD_METHOD}))
            else:
                out.append(ProbeColumn(probe.name, "m", fields | {"method": FRONT_METHOD}))
        return out

    def sample(
        self,
        position: np.ndarray,
        kind: np.ndarray,
        pressure: np.ndarray | None,
        phase: np.ndarray | None = None,
        due: Sequence[bool] | None = None,
        wall_forces: Callable[[], np.ndarray | None] | None = None,
        theta_rad: float = 0.0,
    ) -> list[float | None]:
        """Every column's reading for one particle state, in the order of `columns`; None for a
        probe whose `due` flag is false (not sampled at this time; by default every probe is due).
        `pressure` is None before any pressure solve: the pressure probes then read NaN (see
        BEFORE_FIRST_SOLVE). Load probes read `wall_forces()` (the core's, tank frame; None before
        any pressure solve, which reads NaN), asked for once, and the tank's angle `theta_rad`."""
        phase = np.zeros(len(kind), dtype=np.uint32) if phase is None else phase
        due = [True] * len(self._probes) if due is None else due
        values: list[float | None] = []
        forces: np.ndarray | None = None
        asked = False
        for probe, pair, rest, now in zip(self._probes, self._pairs, self._rest, due, strict=True):
            if isinstance(probe, LoadProbe):
                reader = self._loads[probe.name]
                if not now:
                    values.extend([None] * len(reader.names))
                    continue
                if wall_forces is None:
                    raise UsageError(f"probe {probe.name}: a load probe needs the wall forces")
                if not asked:
                    forces, asked = wall_forces(), True
                values.extend(
                    [math.nan] * len(reader.names) if forces is None else reader.read(position, forces, theta_rad)
                )
            elif not now:
                values.append(None)
            elif isinstance(probe, ElevationProbe):
                values.append(self._elevation(probe, pair, position, kind, phase, near_m=rest) - rest)
            elif isinstance(probe, PressureProbe) and pressure is None:
                values.append(math.nan)
            elif isinstance(probe, PressureProbe) and probe.statistic != "sample":
                seen = self._statistics[probe.name] or [self._pressure(probe, position, kind, pressure, phase)]
                values.append(max(seen) if probe.statistic == "max" else float(np.mean(seen)))
                self._statistics[probe.name] = []
            elif isinstance(probe, PressureProbe):
                values.append(self._pressure(probe, position, kind, pressure, phase))
            elif isinstance(probe, FrontProbe):
                values.append(front_position(position, kind, self._spacing))
        return values

    @property
    def observes_every_step(self) -> bool:
        """Whether a probe takes a statistic over the steps (`observe` must see each step)."""
        return bool(self._statistics)

    def observe(self, position: np.ndarray, kind: np.ndarray, pressure: np.ndarray, phase: np.ndarray) -> None:
        """Read the probes that take a statistic over the steps, after one step."""
        for probe in self._probes:
            if isinstance(probe, PressureProbe) and probe.name in self._statistics:
                self._statistics[probe.name].append(self._pressure(probe, position, kind, pressure, phase))

    def _pressure(
        self, probe: PressureProbe, position: np.ndarray, kind: np.ndarray, pressure: np.ndarray, phase: np.ndarray
    ) -> float:
        """A pressure probe's reading of one state: its sensor's mean, or the fit at its point."""
        sensor = self._sensors.get(probe.name)
        if sensor is not None:
            return float(pressure[sensor].mean())
        return probe_pressure(position, kind, pressure, probe.x_m, probe.y_m, self.radius(probe), phase)


def sensor_particles(
    probe: PressureProbe, position: np.ndarray, spacing_m: float, faces: tuple[np.ndarray, np.ndarray] | None
) -> np.ndarray:
    """The wall particles under a sensor (see SENSOR_METHOD): each once, however many faces it has there."""
    if faces is None or probe.size_m is None:
        raise UsageError(f"probe {probe.name}: a sensor needs the walls' faces")
    particle, normal = faces
    centre = position[particle.astype(np.int64)] + 0.5 * spacing_m * normal
    under = np.hypot(centre[:, 0] - probe.x_m, centre[:, 1] - probe.y_m) <= probe.size_m / 2 * (1 + 1e-9)
    found = np.unique(particle[under].astype(np.int64))
    if found.size == 0:
        raise UsageError(f"probe {probe.name}: no wall face lies under its {probe.size_m:g} m sensor")
    return found
