"""The shape of an interface across the tank, and its standing-wave modes (the seed's Fig. 9).

The profile is the interface's mean height in columns across the tank, read from the liquid's
area: a column of width w holding m particles of the phases below the interface (each of area
l0^2) has the interface at m l0^2 / w above the floor. Splashes, drops and an overturning wave
then change it only by the liquid they carry, which is what a mode analysis of a breaking
interface needs. Elevations are against the same profile at rest, so baffles and the lattice's
offsets cancel.

A tank of length L with vertical walls has the standing waves cos(n pi x / L), n = 1, 2, ...;
the amplitude of mode n in an elevation profile eta(x) is a_n = (2 / L) int_0^L eta cos(n pi x / L) dx
(the n-th Fourier cosine coefficient). Sway and roll force the odd modes only.
"""

from __future__ import annotations

import numpy as np

FLUID_KIND = 0


def column_heights(x_m: np.ndarray, below: np.ndarray, length_m: float, spacing_m: float, columns: int) -> np.ndarray:
    """Height (m) of the top of the liquid marked `below` in each of `columns` equal columns of the
    tank [0, length_m]: its particles' area over the column's width. `x_m` is every fluid particle's
    tank-frame x."""
    edges = np.linspace(0.0, length_m, columns + 1)
    count, _ = np.histogram(x_m[below], bins=edges)
    return count * spacing_m**2 / (length_m / columns)


def interface_profile(
    x_m: np.ndarray,
    phase: np.ndarray,
    kind: np.ndarray,
    top_phase: int | None,
    length_m: float,
    spacing_m: float,
    columns: int,
) -> np.ndarray:
    """Column heights (m) of the interface over phase `top_phase`: the top of the fluid of phases
    0..top_phase (layers are numbered from the bottom); `None` is the free surface (all fluid)."""
    fluid = kind == FLUID_KIND
    below = fluid if top_phase is None else fluid & (phase <= top_phase)
    return column_heights(x_m, below, length_m, spacing_m, columns)


def cosine_modes(elevation_m: np.ndarray, modes: int) -> np.ndarray:
    """Amplitudes a_1..a_modes (m) of the standing waves cos(n pi x / L) in an elevation profile given
    as column means over equal columns across the tank (the midpoint rule of a_n's integral)."""
    columns = elevation_m.shape[-1]
    centres = (np.arange(columns) + 0.5) / columns
    n = np.arange(1, modes + 1)[:, None]
    return 2.0 / columns * (np.cos(np.pi * n * centres) @ elevation_m.T).T


def overturned_area(
    x_m: np.ndarray,
    y_m: np.ndarray,
    phase: np.ndarray,
    kind: np.ndarray,
    top_phase: int,
    length_m: float,
    spacing_m: float,
    columns: int,
    margin_m: float,
) -> float:
    """Area (m^2) of liquid on the wrong side of a broken interface: the particles of phases
    0..top_phase more than `margin_m` above their column's interface height (its area measure,
    `interface_profile`), or those of the phases above more than `margin_m` below it, whichever
    are more, times l0^2. (A parcel lifted into the upper liquid also raises its column's height,
    so the two counts overlap; the larger is the parcel.) Zero for an interface that is a
    single-valued line across the tank however steep its waves; a wave that overturns or breaks
    into parcels puts lower liquid over upper liquid and counts it."""
    fluid = kind == FLUID_KIND
    lower = fluid & (phase <= top_phase)
    upper = fluid & (phase > top_phase)
    height = column_heights(x_m, lower, length_m, spacing_m, columns)
    column = np.clip((x_m / length_m * columns).astype(int), 0, columns - 1)
    local = height[column]
    above = np.count_nonzero(lower & (y_m > local + margin_m))
    below = np.count_nonzero(upper & (y_m < local - margin_m))
    return float(max(above, below)) * spacing_m**2
