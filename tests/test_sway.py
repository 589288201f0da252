"""Small-amplitude sway far from resonance: the steady free-surface amplitude at the walls
against linear potential theory, within 10%. The set-up and the theory are those of
`slosh.validation.sway` (physics.md section 2.4): omega = 0.6 omega_1, so damping changes the
amplitude by well under 1%.
"""

from __future__ import annotations

import pytest
import yaml
from conftest import run_slosh
from slosh import load_case
from slosh.validation import sway

SPACING_M = 0.01


@pytest.mark.xfail(
    strict=True,
    reason="the default XSPH smoothing pulls free-surface velocities towards the interior's (a "
    "first-order drag where the kernel is cut by the surface): the wall amplitudes come out "
    "-56% and -61% of theory (without smoothing +5% and -21%, the latter with free oscillation "
    "left over from the ramp)",
)
def test_off_resonant_sway_amplitude_at_the_walls(tmp_path):
    case = tmp_path / "case.yaml"
    case.write_text(yaml.safe_dump(sway.scene(SPACING_M, sway.END_S), sort_keys=False))
    result = run_slosh("run", str(case), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    walls = sway.measure(tmp_path / "out", load_case(case)).detail
    for name, wall in walls.items():
        assert abs(wall["error"]) < 0.10, f"{name}: {wall['measured_m'] * 1e3:.2f} mm vs {wall['theory_m'] * 1e3:.2f} mm"
