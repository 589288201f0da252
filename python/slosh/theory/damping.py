"""The 2-D laminar damping of a linear sloshing mode, by the energy method of docs/theory.md 2.7.

The inviscid mode of `slosh.theory.modes` gives, in layer j (top first, depth h_j, local height s
from the layer's bottom), the potential phi_j = cos(k x) (A_j cosh k s + B_j sinh k s) / k,
whose vertical velocity at the layer's top and bottom is that of the interfaces above and below
(omega times their amplitudes). Viscosity then dissipates, per cycle on average and per unit
area,

* in the Stokes layer at a no-slip wall (the bottom and both end walls): 1/2 b |u_t|^2 with
  b = rho sqrt(nu omega / 2), u_t the inviscid tangential velocity there (Landau & Lifshitz
  section 24);
* in the pair of Stokes layers at a liquid-liquid interface: 1/2 |delta u_t|^2 b_a b_b / (b_a + b_b),
  delta u_t the jump of the inviscid tangential velocity across it (docs/theory.md 2.7);

and in the interior of each layer 4 nu_j k^2 E_j, E_j the layer's share of the mode's energy E
(for a potential flow of one wave number, 2 mu e:e integrates to 2 k^2 mu |grad phi|^2), which
for one layer is the classical amplitude decay 2 nu k^2. The amplitude decays at
gamma = <D> / (2 E) and the damping ratio is gamma / omega. The free surface is stress-free and
takes nothing; there are no front and back walls (2-D). For one layer this is the closed form
of docs/theory.md section 3.5: 2 nu k^2 + sqrt(nu omega / 2) [k / sinh 2kh + (1 - 2kh / sinh 2kh) / L].

The Stokes layers are about sqrt(2 nu / omega) = 1 mm thick, far below an MPS spacing, so a run
cannot show this damping; it is the physical floor to hold a run's measured damping against.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import UsageError
from .modes import Mode, Stack

LAMINAR = "laminar"
"""The damping of `slosh modes --damping laminar`: each mode's own laminar ratio."""


def laminar_damping_ratio(s: Stack, mode: Mode) -> float:
    """zeta of `mode` (one of `s`'s) from Stokes layers at the walls and interfaces and the interior."""
    if s.viscosity_pa_s is None:
        raise UsageError("the laminar damping needs the layers' viscosities")
    k, omega, length = mode.n * math.pi / s.length_m, mode.omega_rad_s, s.length_m
    rho, mu, h = s.density_kg_m3, s.viscosity_pa_s, s.depth_m
    # Vertical velocity amplitude of each interface (free surface first), and zero at the bottom.
    w = omega * np.append([mode.shape[name] for name in s.names], 0.0)
    kh = k * h
    b = w[1:]  # B_j: the vertical velocity at the layer's bottom
    a = (w[:-1] - b * np.cosh(kh)) / np.sinh(kh)  # A_j: the top's
    top = a * np.cosh(kh) + b * np.sinh(kh)  # k phi_j / cos(kx) at the layer's top; A_j at its bottom
    energy = rho / 2 * (length / 2) * (w[:-1] * top - w[1:] * a) / k  # E_j, by Green's identity
    stokes = np.sqrt(rho * mu * omega / 2)  # b = rho sqrt(nu omega / 2)
    # Integral over the layer of (dphi/ds)^2 / cos^2(kx), the end walls' tangential velocity squared.
    side = (a**2 + b**2) * np.sinh(2 * kh) / (4 * k) + (b**2 - a**2) * h / 2 + a * b * (np.cosh(2 * kh) - 1) / (2 * k)
    dissipation = 0.5 * stokes[-1] * a[-1] ** 2 * length / 2  # the bottom: u_t = -A sin(kx)
    dissipation += float(np.sum(0.5 * stokes * 2 * side))  # both end walls of every layer
    jump = a[:-1] - top[1:]  # tangential velocity above less below each liquid-liquid interface
    both, either = stokes[:-1] * stokes[1:], stokes[:-1] + stokes[1:]
    pair = np.divide(both, either, out=np.zeros_like(both), where=either > 0)  # 0 between inviscid layers
    dissipation += float(np.sum(0.5 * jump**2 * length / 2 * pair))
    total = float(np.sum(energy))
    interior = float(np.sum(2 * mu / rho * k**2 * energy)) / total
    return (dissipation / (2 * total) + interior) / omega
