"""Free decay of the n = 1 modes against linear theory (`slosh modes`): a layer or an interface given
its mode-1 cosine shape and released at rest oscillates at the natural frequency, read at the left
wall by the logarithmic decrement. The set-ups and the measurement are those of
`slosh.validation.free_decay`; the multiphase issue asks for the internal wave within 3%."""

from __future__ import annotations

import pytest
from slosh import run
from slosh.validation import free_decay

pytestmark = pytest.mark.slow

TOLERANCE = 0.03


@pytest.mark.parametrize(
    ("check", "resolution"),
    [
        pytest.param(free_decay.INTERNAL, "8/layer", id="internal_wave"),
        pytest.param(free_decay.FREE_SURFACE, "13/depth", id="free_surface_wave"),
    ],
)
def test_natural_frequency_within_3_percent(tmp_path, check, resolution):
    spec = next(r for r in check.runs(True) if r.resolution == resolution)
    case = check.case(spec)
    run(case, tmp_path / "out", progress=False)
    m = check.measure(tmp_path / "out", case)
    assert abs(m.error) < TOLERANCE, f"omega {m.measured:.3f} rad/s against {m.theory:.3f} rad/s ({m.error:+.1%})"
