"""Linear sloshing modes of N stacked inviscid layers and their steady response to sway and roll.

Linear potential theory of docs/theory.md section 2: for each standing mode cos(k x),
k = n pi / L, the interface elevations zeta (top to bottom, free surface first) obey the
tridiagonal system M zeta'' + K zeta = F of section 2.2,

    M_ii = (rho_i coth(k h_i) + rho_{i-1} coth(k h_{i-1})) / k,   M_{i,i+1} = -rho_i csch(k h_i) / k,
    K_ii = (rho_i - rho_{i-1}) g,                                   rho_{-1} = 0 (air),

whose generalised eigenvalues K v = omega^2 M v are the natural frequencies: branch 0 the
free-surface (barotropic) mode, the highest, then one internal branch per interface in
decreasing frequency. Surface tension is left out (it adds sigma k^2 to K_ii and matters only
for millimetre waves). Baffles are not modelled.

The forcing of odd mode n is that of section 2.4, with x - L/2 = sum e_n cos(k_n x),
e_n = -4 L / (n pi)^2. The tilt-like part of the response, proportional to K^-1 F, is summed
in closed form (it is (x - L/2) times a constant), so the series that remains converges like
n^-3 and `SERIES_MODES` terms give 1e-5 to 5e-5 relative accuracy at the walls.
"""

from __future__ import annotations

import cmath
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..case import GRAVITY_M_S2, Case, ElevationProbe, Roll, Sway, gravity_or_default
from ..errors import CaseError

SERIES_MODES = 101
"""Highest odd mode summed for the forced response (docs/theory.md 2.4: about 1e-5 relative)."""

DEFAULT_DAMPING = 0.01
"""Modal damping ratio of the forced response when none is given: an undamped response is infinite
at resonance, and 0.01 is a few times the 2-D laminar estimate (docs/theory.md 2.7), below what
experiments and MPS runs show."""


@dataclass(frozen=True)
class Stack:
    """The layers top to bottom (adjacent layers of one fluid merged), SI units."""

    length_m: float
    density_kg_m3: np.ndarray  # rho_j, top layer first
    depth_m: np.ndarray  # h_j
    names: list[str]  # interface i: "free_surface", then "upper/lower"
    gravity_m_s2: float = GRAVITY_M_S2
    viscosity_pa_s: np.ndarray | None = None  # mu_j, top layer first; only the laminar damping needs it

    @property
    def heights_m(self) -> np.ndarray:
        """Rest height z_i of interface i above the bottom."""
        return self.depth_m[::-1].cumsum()[::-1]


@dataclass(frozen=True)
class Mode:
    """One natural mode: wave number n (k = n pi / L), branch b (0: free surface) and shape."""

    n: int
    branch: int
    omega_rad_s: float
    shape: dict[str, float]  # interface amplitudes, largest |component| = +1

    @property
    def period_s(self) -> float:
        return 2 * math.pi / self.omega_rad_s


@dataclass(frozen=True)
class Response:
    """Steady elevation a sin(omega t + phase + phi) at a probe, for a component A sin(omega t + phase)."""

    probe: str
    interface: str
    x_m: float
    dof: str
    omega_rad_s: float
    amplitude_m: float
    phase_deg: float  # phi, relative to the component's displacement


def stack(case: Case) -> Stack:
    """The case's layers as a stack for linear theory; a CaseError where the theory does not apply."""
    if not case.layers or case.blocks:
        raise CaseError(case.source, [("layers", "linear modes need a layered case without blocks")])
    fluids = case.fluid_table()
    merged: list[list] = []  # [fluid, depth], top first
    for layer in reversed(case.layers):
        if merged and merged[-1][0] == layer.fluid:
            merged[-1][1] += layer.depth_m
        else:
            merged.append([layer.fluid, layer.depth_m])
    rho = np.array([fluids[f].density_kg_m3 for f, _ in merged])
    if np.any(np.diff(rho) <= 0):
        raise CaseError(case.source, [("layers", "linear modes need densities increasing downward")])
    names = ["free_surface"] + [f"{a}/{b}" for (a, _), (b, _) in itertools.pairwise(merged)]
    g = gravity_or_default(case.physics.gravity_m_s2)
    mu = np.array([fluids[f].viscosity_pa_s for f, _ in merged])
    return Stack(case.tank.length_m, rho, np.array([d for _, d in merged]), names, g, mu)


def matrices(s: Stack, k: float) -> tuple[np.ndarray, np.ndarray]:
    """Added-mass M and stiffness K of section 2.2 for wave number k, rad/m."""
    rho, kh = s.density_kg_m3, k * s.depth_m
    coth, csch = 1 / np.tanh(kh), 1 / np.sinh(kh)
    diag = rho * coth
    diag[1:] += rho[:-1] * coth[:-1]
    mass = np.diag(diag / k)
    off = -rho[:-1] * csch[:-1] / k
    mass += np.diag(off, 1) + np.diag(off, -1)
    stiffness = np.diag(np.diff(rho, prepend=0.0) * s.gravity_m_s2)
    return mass, stiffness


def eigen(s: Stack, k: float) -> tuple[np.ndarray, np.ndarray]:
    """omega^2 in decreasing order and M-orthonormal eigenvectors (columns) of K v = omega^2 M v."""
    from scipy import linalg  # here, not above: importing scipy would more than double every command's start-up

    mass, stiffness = matrices(s, k)
    omega2, v = linalg.eigh(stiffness, mass)  # increasing omega^2, v^T M v = I
    return omega2[::-1], v[:, ::-1]


def wave_modes(s: Stack, n: int) -> list[Mode]:
    """Every branch of wave number n (k = n pi / L), branch 0 first."""
    return modes_of(s, n, *eigen(s, n * math.pi / s.length_m))


def modes_of(s: Stack, n: int, omega2: np.ndarray, vectors: np.ndarray) -> list[Mode]:
    """The modes of wave number n from `eigen`'s omega^2 and eigenvectors, each shape scaled to a largest +1."""
    out = []
    for branch, (w2, v) in enumerate(zip(omega2, vectors.T, strict=True)):
        v = v / v[np.argmax(np.abs(v))]
        out.append(Mode(n, branch, math.sqrt(w2), dict(zip(s.names, map(float, v), strict=True))))
    return out


Damping = float | Callable[[Mode], float]
"""A modal damping ratio: one for every mode, or one per mode (e.g. `slosh.theory.damping`'s laminar ratio)."""


def natural_modes(s: Stack, modes: int) -> list[Mode]:
    """Every branch of n = 1..modes, branch 0 first within each n."""
    return [mode for n in range(1, modes + 1) for mode in wave_modes(s, n)]


def wall_series(n: int, length_m: float) -> float:
    """e_n of x - L/2 = sum e_n cos(n pi x / L): -4 L / (n pi)^2 for odd n, 0 for even n."""
    return -4 * length_m / (n * math.pi) ** 2 if n % 2 else 0.0


def _dynamic_parts(
    s: Stack, omega: float, sway_m: float, roll_rad: float, center_z_m: float, damping: Damping
) -> tuple[np.ndarray, list[tuple[int, np.ndarray]]]:
    """The interfaces' quasi-static acceleration a_i (m/s^2) of the drive x_T = sway_m sin(omega t),
    theta = roll_rad sin(omega t) about an axis at height center_z_m, and for each odd n up to
    SERIES_MODES the complex amplitude of every interface's cos(k_n x) part over e_n (section 2.4)."""
    rho, z = s.density_kg_m3, s.heights_m
    delta_rho, g = np.diff(rho, prepend=0.0), s.gravity_m_s2
    # F_i = e_n [delta_rho_i a_i + b_i]: a_i from the horizontal acceleration and the tilt, b_i the
    # roll's pumping of the interfaces through 2 theta' (x - x_R).
    accel = omega**2 * sway_m - roll_rad * (omega**2 * (z - center_z_m) + g)
    parts = []
    for n in range(1, SERIES_MODES + 1, 2):
        k = n * math.pi / s.length_m
        half = np.tanh(k * s.depth_m / 2) * rho
        pumping = half + np.concatenate(([0.0], half[:-1]))
        force = delta_rho * accel + 2 * omega**2 * roll_rad / k * pumping
        omega2, v = eigen(s, k)
        zeta = np.array([damping(m) for m in modes_of(s, n, omega2, v)]) if callable(damping) else damping
        modal = v.T @ force
        parts.append((n, v @ (modal / (omega2 - omega**2 + 2j * zeta * np.sqrt(omega2) * omega))))
    return accel, parts


def steady_elevation(
    s: Stack,
    x_m: float,
    omega: float,
    sway_m: float = 0.0,
    roll_rad: float = 0.0,
    center_z_m: float = 0.0,
    damping: Damping = 0.0,
) -> np.ndarray:
    """Complex steady amplitude of every interface at x for x_T = sway_m sin(omega t) plus
    theta = roll_rad sin(omega t) about an axis at height center_z_m; zeta = Im(Z e^{i omega t}).
    `damping` is each mode's damping ratio: one number for all, or a function of the mode."""
    accel, parts = _dynamic_parts(s, omega, sway_m, roll_rad, center_z_m, damping)
    g = s.gravity_m_s2
    total = accel / g * (x_m - s.length_m / 2) + 0j  # sum over all n of e_n K^-1 (delta_rho a)
    for n, dynamic in parts:
        k = n * math.pi / s.length_m
        total += wall_series(n, s.length_m) * (dynamic - accel / g) * math.cos(k * x_m)
    return total


def liquid_mass(s: Stack) -> tuple[float, float]:
    """The liquid's mass per unit width, kg/m, and the height of its centre of mass at rest, m."""
    rho, h = s.density_kg_m3, s.depth_m
    layer = rho * h * s.length_m
    return float(layer.sum()), float(layer @ (s.heights_m - h / 2) / layer.sum())


def steady_force(
    s: Stack,
    omega: float,
    sway_m: float = 0.0,
    roll_rad: float = 0.0,
    center_z_m: float = 0.0,
    damping: Damping = 0.0,
) -> complex:
    """Complex steady amplitude of the liquid's horizontal force on the tank per unit width, N/m,
    along the tank's x axis, for the drive of `steady_elevation`: F_x = Im(F e^{i omega t}).

    Section 2.10: the tank takes the rate of the liquid's horizontal momentum, the rigid part
    M (x_T'' - theta'' (z_G - z_R)) and the waves' S'' with S = sum_i delta_rho_i int zeta_i (x - L/2) dx,
    reversed, plus the weight's component M g theta along the tilted axis:
    F_x = -M x_T'' + M theta'' (z_G - z_R) - S'' - M g theta. Only the cos(k_n x) parts of the
    elevations carry S: int cos(k_n x) (x - L/2) dx = e_n L / 2, and their tilt-like parts cancel.
    """
    _, parts = _dynamic_parts(s, omega, sway_m, roll_rad, center_z_m, damping)
    mass, z_g = liquid_mass(s)
    delta_rho = np.diff(s.density_kg_m3, prepend=0.0)
    moment = sum(
        wall_series(n, s.length_m) ** 2 * s.length_m / 2 * complex(delta_rho @ dynamic) for n, dynamic in parts
    )
    rigid = (
        mass * omega**2 * sway_m - mass * omega**2 * roll_rad * (z_g - center_z_m) - mass * s.gravity_m_s2 * roll_rad
    )
    return rigid + omega**2 * moment


QUADRATURE_POINTS = 24
"""Gauss-Legendre points per layer for the wall integrals of `wall_loads`: the wave potentials are
sums of cosh over at most a few wavelengths of depth, integrated to round-off."""


def wall_loads(
    s: Stack,
    omega: float,
    about_m: tuple[float, float],
    sway_m: float = 0.0,
    roll_rad: float = 0.0,
    center_m: tuple[float, float] | None = None,
    damping: Damping = 0.0,
) -> tuple[complex, complex]:
    """Complex steady amplitudes of the liquid's horizontal force (N/m) and its moment about `about_m`
    (N m/m, counter-clockwise positive) on the tank, tank frame, for x_T = sway_m sin(omega t) and
    theta = roll_rad sin(omega t) about `center_m` (default the bottom's centre), by integrating the
    linear wall pressure of section 2.5 over the side walls and the bottom (section 2.10; see
    `loads_of_accelerations`). The force must equal `steady_force`'s (the momentum balance), which
    the tests check."""
    center = (s.length_m / 2, 0.0) if center_m is None else center_m
    _, parts = _dynamic_parts(s, omega, sway_m, roll_rad, center[1], damping)
    w2 = -(omega**2)  # d^2/dt^2 of e^{i omega t}
    waves = [(n, w2 * dynamic) for n, dynamic in parts]
    force, moment = loads_of_accelerations(
        s, about_m, center, waves, np.array(w2 * sway_m + 0j), np.array(roll_rad + 0j), np.array(w2 * roll_rad + 0j)
    )
    return complex(force), complex(moment)


def loads_of_accelerations(
    s: Stack,
    about_m: tuple[float, float],
    center_m: tuple[float, float],
    waves: list[tuple[int, np.ndarray]],
    sway_acc: np.ndarray,
    roll: np.ndarray,
    roll_acc: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The liquid's horizontal force (N/m) and moment about `about_m` (N m/m) on the tank from the
    wall pressure of section 2.5, for any state of the drive and the waves: `waves` holds, per odd
    n, the second time derivative of each interface's cos(k_n x) amplitude over e_n (shape (...,
    interfaces)), `sway_acc` x_T'', `roll` theta and `roll_acc` theta'' (shape (...)), about the roll
    axis `center_m`; the results have the drive's shape. Complex amplitudes of a steady drive, or
    histories.

    In layer j, of depth h, the acceleration potential of mode n is psi_t(s) cos(k x), s the height
    above the layer's bottom: psi_t = (a_t cosh(k s) - a_b cosh(k (h - s))) / (k sinh(k h)), a the
    rate of the normal velocity of the layer's top or bottom, e_n (Z_n'' + 2 theta'') at an interface,
    e_n 2 theta'' at the tank's bottom (section 2.4). A roll axis off the centre line, x_R != L/2,
    also heaves the centre line by theta (L/2 - x_R). The rest weight's moment, -M g (L/2 - x_about),
    is included.
    """
    length, g = s.length_m, s.gravity_m_s2
    rho, depth, tops = s.density_kg_m3, s.depth_m, s.heights_m
    mass, _ = liquid_mass(s)
    nodes, weights = np.polynomial.legendre.leggauss(QUADRATURE_POINTS)
    cx, cy = about_m
    shape = np.shape(sway_acc)

    def tilt(z: np.ndarray) -> np.ndarray:
        """B(z) = x_T'' - theta'' (z - z_R) + g theta, whose (x - L/2) multiple is the rigid pressure."""
        return sway_acc[..., None] - roll_acc[..., None] * (z - center_m[1]) + g * roll[..., None]

    force = np.zeros(shape, dtype=np.result_type(sway_acc, float))
    moment = np.zeros_like(force)
    bottom = np.zeros_like(force)  # sum_n psi_t,n(0) e_n L / 2 of the bottom layer
    for j in range(rho.size):
        h, z0 = depth[j], tops[j] - depth[j]
        z = z0 + h * (nodes + 1) / 2
        dz = h / 2 * weights
        psi = np.zeros((*shape, z.size), dtype=force.dtype)  # sum over n of psi_t,n(z): the left wall's value
        for n, acc in waves:
            k, e_n = n * math.pi / length, wall_series(n, length)
            a_top = e_n * (acc[..., j] + 2 * roll_acc)
            a_bottom = e_n * ((acc[..., j + 1] if j + 1 < rho.size else 0.0) + 2 * roll_acc)
            scale = k * math.sinh(k * h)
            psi += (
                np.multiply.outer(a_top, np.cosh(k * (z - z0))) - np.multiply.outer(a_bottom, np.cosh(k * (h - z + z0)))
            ) / scale
            if j == rho.size - 1:
                bottom += (a_top - a_bottom * math.cosh(k * h)) / scale * e_n * length / 2
        # p(0, z) - p(L, z) = -rho_j (2 psi_t - B L): the left wall pushes -x, the right +x.
        difference = -rho[j] * (2 * psi - tilt(z) * length)
        force -= difference @ dz
        moment += difference @ ((z - cy) * dz)
    # The bottom: -int (x - x_about) p(x, 0) dx, p's cos(k x) parts give e_n L / 2, its (x - L/2) part L^3 / 12.
    moment += rho[-1] * (bottom + tilt(np.zeros(1))[..., 0] * length**3 / 12)
    heave = roll_acc * (length / 2 - center_m[0])  # the centre line's vertical acceleration
    moment += -heave * mass * (length / 2 - cx) - mass * g * (length / 2 - cx)
    return force, moment


def drive(component: Sway | Roll) -> dict[str, float]:
    """The keyword arguments of `steady_elevation` and `steady_force` for one harmonic component."""
    if isinstance(component, Sway):
        return {"sway_m": component.amplitude_m}
    return {"roll_rad": component.amplitude_in_rad, "center_z_m": component.center_m[1]}


def probe_responses(case: Case, damping: Damping = DEFAULT_DAMPING) -> list[Response]:
    """Steady response of every layer-interface elevation probe to each sway and roll component."""
    s = stack(case)
    index = {name: i for i, name in enumerate(s.names)}
    index |= {"/".join(name.split("/")[::-1]): i for i, name in enumerate(s.names[1:], 1)}
    out = []
    for component in case.motion:
        if not isinstance(component, (Sway, Roll)):
            continue  # heave forces no linear wave; tables have no single frequency
        for probe in case.probes:
            if isinstance(probe, ElevationProbe) and probe.interface in index:
                zeta = steady_elevation(s, probe.x_m, component.omega, damping=damping, **drive(component))
                z = zeta[index[probe.interface]]
                out.append(Response(
                    probe.name, probe.interface, probe.x_m, component.dof, component.omega,
                    float(abs(z)), math.degrees(cmath.phase(z)),
                ))  # fmt: skip
    return out


def component_loads(
    case: Case, component: Sway | Roll, about_m: tuple[float, float], damping: Damping = DEFAULT_DAMPING
) -> dict[str, dict[str, float]]:
    """`wall_loads` of one component as {"force_x_n_per_m", "moment_nm_per_m"}, each {"amplitude",
    "phase_deg"}: a sin(omega t + phase + phi), tank frame, the moment about `about_m`."""
    center = tuple(component.center_m) if isinstance(component, Roll) else None
    sway_m = component.amplitude_m if isinstance(component, Sway) else 0.0
    roll_rad = component.amplitude_in_rad if isinstance(component, Roll) else 0.0
    force, moment = wall_loads(stack(case), component.omega, about_m, sway_m, roll_rad, center, damping)
    return {
        name: {"amplitude": abs(value), "phase_deg": math.degrees(cmath.phase(value))}
        for name, value in (("force_x_n_per_m", force), ("moment_nm_per_m", moment))
    }
