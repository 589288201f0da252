"""What density smoothing (eq. 14) is for: two liquids at rest, a heavy one five times as dense as
the water above it, eight particles per layer. Under the per-step scheme (`physics.stabilisation:
per_step`), without the smoothing the density jumps by the full ratio between neighbouring
particles and the bottom pressure misses sum rho_i g h_i by +1.4%; with it, by +0.3% (measured).
At a ratio of 10 the figures are +21% and +5.1%. The defaults' pair-weighted PPE carries the jump
itself, which is why `auto` leaves the smoothing off under them: +0.34% without it, +0.27% with
it (measured). The scene and the measurement are those of `slosh.validation.density_ratio`."""

from __future__ import annotations

import pytest
from slosh import run
from slosh.validation import density_ratio, hydrostatic
from slosh.validation.spec import Run

pytestmark = pytest.mark.slow

RATIO = 5.0
TOLERANCE = 0.02
"""The hydrostatic requirement of the multiphase issue on the bottom pressure."""


def bottom_pressure_error(tmp_path, smoothing: str, stabilisation: str = "per_step") -> float:
    spec = Run("density_ratio", hydrostatic.LAYER_M / 8, "8/layer", 1.0, "density_ratio",
               overrides=(f"physics.stabilisation={stabilisation}",),
               variant={"density_ratio": RATIO, "density_smoothing": smoothing})  # fmt: skip
    case = density_ratio.CHECK.case(spec)
    out = tmp_path / f"{stabilisation}-{smoothing}"
    run(case, out, progress=False)
    m = density_ratio.CHECK.measure(out, case)
    assert m.detail["wrong_side"] == 0
    return m.error


def test_density_smoothing_brings_a_heavy_layer_to_its_hydrostatic_pressure(tmp_path):
    without, with_smoothing = bottom_pressure_error(tmp_path, "off"), bottom_pressure_error(tmp_path, "on")
    assert abs(with_smoothing) < TOLERANCE, f"with smoothing {with_smoothing:+.2%}"
    assert abs(with_smoothing) < 0.5 * abs(without), f"with {with_smoothing:+.2%}, without {without:+.2%}"


def test_the_defaults_hold_a_heavy_layer_hydrostatic_without_smoothing(tmp_path):
    error = bottom_pressure_error(tmp_path, "off", "per_unit_time")
    assert abs(error) < TOLERANCE, f"without smoothing {error:+.2%}"
