"""Small-amplitude sway far from resonance: the steady free-surface amplitude at the walls
against linear potential theory, within 10%. The set-up and the theory are those of
`slosh.validation.sway` (docs/theory.md section 2.4): omega = 0.6 omega_1, so damping changes the
amplitude by well under 1%.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from helpers import run_slosh
from slosh import load_case
from slosh.case import Case
from slosh.validation import loads, sway

pytestmark = pytest.mark.slow

SPACING_M = sway.DEPTH_M / 30
"""30 particles per depth: the theory's wall amplitude, 6.7 mm, is then one spacing. A particle
probe cannot resolve an amplitude below its spacing: at 10, 15 and 20 per depth (amplitude 0.3,
0.5 and 0.7 spacings) the worst wall reads +46.8%, -11.5% and +14.3%, and round-off alone (one
thread against two) moves the 20-per-depth figure by 6%. At 30 per depth the walls read -3.1% /
-1.0% (2 threads) and +3.3% / -6.3% (1 thread; +4.7% at the worst wall in `slosh validate`), and
fitted over 15 s (7.9 periods) -0.3% / +0.8%; at 40 per depth, +5.4% / +7.5%."""


@pytest.fixture(scope="module")
def swayed(tmp_path_factory) -> tuple[Path, Case]:
    """The run of the sway check at SPACING_M: its output directory and case."""
    tmp_path = tmp_path_factory.mktemp("sway")
    case = tmp_path / "case.yaml"
    case.write_text(yaml.safe_dump(sway.scene(SPACING_M, sway.END_S), sort_keys=False))
    result = run_slosh("run", str(case), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    return tmp_path / "out", load_case(case)


def test_off_resonant_sway_amplitude_at_the_walls(swayed):
    walls = sway.measure(*swayed).detail
    for name, wall in walls.items():
        assert abs(wall["error"]) < 0.10, (
            f"{name}: {wall['measured_m'] * 1e3:.2f} mm vs {wall['theory_m'] * 1e3:.2f} mm"
        )


def test_off_resonant_sway_force_on_the_tank(swayed):
    # Issue 18: amplitude within 10%, phase within 0.1 rad, of the linear force (1.37 M omega^2 X here).
    m = loads.measure(*swayed)
    assert abs(m.error) < 0.10, f"{m.measured:.3f} N/m vs {m.theory:.3f} N/m"
    assert abs(m.detail["phase_error_rad"]) < 0.1, f"phase error {m.detail['phase_error_rad']:.3f} rad"
    # The moment about the tank's centre, from the wall pressure of the same theory: within 10% too.
    assert abs(m.detail["moment_error"]) < 0.10, f"moment error {m.detail['moment_error']:+.3f}"
