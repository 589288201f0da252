"""Laplace pressure: a square drop of one liquid inside another, or alone without gravity, relaxes
to a circle, and the pressure jump across its interface is sigma / R in 2-D (Young-Laplace; physics
reference section 3.3). The set-up and the measurement are those of `slosh.validation.laplace`."""

from __future__ import annotations

import pytest
from slosh import run
from slosh.validation import laplace
from slosh.validation.spec import Run, build_case

pytestmark = pytest.mark.slow

SPACING_M = 0.001  # 20 particles across the drop


def test_pressure_jump_matches_sigma_over_r(tmp_path):
    # Measured +3.2% here (2,400 steps, the capillary limit of the step); the per-step scheme -4.8%, and over
    # 0.25-0.5 s of a 0.5 s run -9.4% here, -4.8% at 15/side, +0.7% at 25/side.
    case = laplace.CHECK.case(Run("laplace", SPACING_M, "20/side", laplace.END_S))
    run(case, tmp_path / "out", progress=False)
    jump = laplace.measure(tmp_path / "out", case)
    assert abs(jump.error) < 0.10, f"jump {jump.measured:.3f} Pa against sigma/R = {jump.theory:.3f} Pa"


def test_free_drop_inside_pressure_matches_sigma_over_r(tmp_path):
    # Measured -6.5% here (3,201 steps); the per-step scheme -5.0% here, -2.1% at 15/side and -7.1% at 25/side.
    case = build_case(laplace.free_scene(SPACING_M, laplace.END_S))
    run(case, tmp_path / "out", progress=False)
    jump = laplace.measure(tmp_path / "out", case)
    assert abs(jump.error) < 0.10, f"inside {jump.measured:.3f} Pa against sigma/R = {jump.theory:.3f} Pa"
