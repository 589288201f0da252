"""Built-in fluid library: density, dynamic viscosity and surface tension near 20 degC.

Values follow the seed paper's fluid table (Wen, Zhao & Wan 2021) except where noted;
the table labels viscosities in m^2/s, but they are dynamic viscosities in Pa s.
A case file may add fluids or replace these under its `fluids:` key.

Interfacial tension between two liquids is a property of the pair, not of either fluid; a
case gives it under `interfacial_tension_n_m`. A pair without its own value is estimated by
`antonov_tension` from the two fluids' tensions against air.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class FluidProperties:
    """Properties of one fluid, SI units."""

    density_kg_m3: float
    viscosity_pa_s: float  # dynamic viscosity
    surface_tension_n_m: float  # against air


BUILTIN_FLUIDS: dict[str, FluidProperties] = {
    "water": FluidProperties(1000.0, 1.0e-3, 0.0727),
    # The table gives 4.5e-2 "m^2/s": the unit is a typo for Pa s, and 4.5e-2 Pa s is
    # about 10x a typical diesel (2-5 mPa s), so 4.5e-3 Pa s is assumed. The table has
    # no surface tension for diesel; 0.025 N/m is a typical handbook value.
    "diesel": FluidProperties(846.2, 4.5e-3, 0.025),
    # The table gives 0.00247 N/m, 10x below the handbook value (24.7 mN/m); the
    # handbook value is used.
    "cyclohexane": FluidProperties(780.0, 1.014e-3, 0.0247),
    "dichloromethane": FluidProperties(1300.0, 3.9e-4, 0.0278),
}


def antonov_tension(sigma_a_n_m: float, sigma_b_n_m: float) -> float:
    """Antonov's rule, sigma_ab = |sigma_a - sigma_b|, N/m, from each liquid's tension against air.

    An estimate only: it holds roughly for mutually saturated liquids and can be badly off. It
    gives 0.048 N/m for cyclohexane/water (handbook about 0.050) but 0.045 N/m for
    dichloromethane/water (handbook about 0.028); give measured values under
    `interfacial_tension_n_m` when they matter.
    """
    return abs(sigma_a_n_m - sigma_b_n_m)
