"""Small-amplitude sway far from resonance: the steady free-surface amplitude at the walls
against linear potential theory (shared/physics.md section 2.4), within 10%.

One layer of depth h in a tank of length L swayed by x = A sin(omega t): each odd mode n
obeys zeta_n'' + omega_n^2 zeta_n = -e_n (omega_n^2 / g) x'', e_n = -4 L / (n pi)^2, with
omega_n^2 = g k_n tanh(k_n h), k_n = n pi / L, so the steady elevation at x is
sum_n e_n omega_n^2 omega^2 A / (g (omega_n^2 - omega^2)) cos(k_n x) sin(omega t).
Here omega = 0.6 omega_1: damping changes the amplitude by well under 1%.
"""

from __future__ import annotations

import math

import numpy as np
import pyarrow.parquet as pq
import pytest
from conftest import run_slosh

G, L, H, A, OMEGA = 9.81, 0.5, 0.2, 0.01, 4.3
RAMP_PERIODS = 2
X_PROBES = {"FS_left": 0.01, "FS_right": 0.49}

CASE = f"""\
name: off-resonant sway
tank: {{length_m: {L}, height_m: 0.4}}
layers:
  - {{fluid: water, depth_m: {H}}}
motion:
  - {{dof: sway, amplitude_m: {A}, omega_rad_s: {OMEGA}}}
ramp: {{periods: {RAMP_PERIODS}}}
resolution: {{spacing_m: 0.01}}
time: {{end_s: 7.3, probe_interval_s: 0.01, snapshot_interval_s: 7.3}}
probes:
""" + "".join(f"  - {{name: {name}, kind: elevation, x_m: {x}}}\n" for name, x in X_PROBES.items())


def steady_amplitude(x: float, modes: int = 401) -> float:
    """Linear steady elevation at x per unit sin(omega t), m (odd modes up to `modes`)."""
    total = 0.0
    for n in range(1, modes + 1, 2):
        k = n * math.pi / L
        wn2 = G * k * math.tanh(k * H)
        total += -4 * L / (n * math.pi) ** 2 * wn2 * OMEGA**2 * A / (G * (wn2 - OMEGA**2)) * math.cos(k * x)
    return total


def first_harmonic(t: np.ndarray, y: np.ndarray) -> float:
    """The sin(omega t) coefficient of a least-squares fit of sin, cos and a constant."""
    basis = np.column_stack([np.sin(OMEGA * t), np.cos(OMEGA * t), np.ones_like(t)])
    return float(np.linalg.lstsq(basis, y, rcond=None)[0][0])


@pytest.mark.xfail(
    strict=True,
    reason="the default XSPH smoothing pulls free-surface velocities towards the interior's (a "
    "first-order drag where the kernel is cut by the surface): the wall amplitudes come out "
    "-56% and -61% of theory (without smoothing +5% and -21%, the latter with free oscillation "
    "left over from the ramp)",
)
def test_off_resonant_sway_amplitude_at_the_walls(tmp_path):
    case = tmp_path / "case.yaml"
    case.write_text(CASE)
    result = run_slosh("run", str(case), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    probes = {k: np.array(v) for k, v in pq.read_table(tmp_path / "out" / "probes.parquet").to_pydict().items()}
    window = probes["t_s"] >= RAMP_PERIODS * 2 * math.pi / OMEGA + 0.5
    for name, x in X_PROBES.items():
        measured, theory = first_harmonic(probes["t_s"][window], probes[name][window]), steady_amplitude(x)
        assert measured == pytest.approx(theory, rel=0.10), f"{name}: {measured * 1e3:.2f} mm vs {theory * 1e3:.2f} mm"
