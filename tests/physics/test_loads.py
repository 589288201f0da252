"""Load probes (issue 18): the liquid's force and moment on the tank against statics and rigid-body motion.

The accelerated and rolled tanks' loads are checked in test_motion.py, on the tilt tests' runs.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import run_slosh

pytestmark = pytest.mark.slow

G, RHO = 9.81, 1000.0
LENGTH, DEPTH = 0.4, 0.3
STILL_CASE = """\
name: still tank loads
tank: {length_m: 0.4, height_m: 0.5}
layers:
  - {fluid: water, depth_m: 0.3}
resolution: {spacing_m: 0.01}
time: {end_s: 1.0, probe_interval_s: 0.01, snapshot_interval_s: 1.0}
probes:
  - {name: L, kind: load, parts: [left, right, bottom, roof]}
"""


def run(tmp_path, text: str) -> dict[str, np.ndarray]:
    case = tmp_path / "case.yaml"
    case.write_text(text)
    result = run_slosh("run", str(case), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    return {k: np.array(v) for k, v in pq.read_table(tmp_path / "out" / "probes.parquet").to_pydict().items()}


def test_a_still_tank_carries_the_weight_of_its_liquid_and_no_side_force_or_moment(tmp_path):
    probes = run(tmp_path, STILL_CASE)
    settled = probes["t_s"] >= 0.5
    weight = RHO * G * LENGTH * DEPTH
    mean = {k: float(v[settled].mean()) for k, v in probes.items() if k.startswith("L_")}
    # The tolerances of the issue: 0.5% of the weight, and of the weight times the length.
    assert -mean["L_fy_n_per_m"] == pytest.approx(weight, rel=0.005), f"{-mean['L_fy_n_per_m']:.2f} vs {weight:.2f}"
    assert abs(mean["L_fx_n_per_m"]) < 0.005 * weight
    assert abs(mean["L_mz_nm_per_m"]) < 0.005 * weight * LENGTH
    # Each side wall takes rho g h^2 / 2 outwards (1%), the dry roof nothing.
    side = RHO * G * DEPTH**2 / 2
    assert -mean["L_left_fx_n_per_m"] == pytest.approx(side, rel=0.01)
    assert mean["L_right_fx_n_per_m"] == pytest.approx(side, rel=0.01)
    assert mean["L_roof_fx_n_per_m"] == 0.0 and mean["L_roof_fy_n_per_m"] == 0.0
    # The parts make up the whole.
    for c in ("fx_n_per_m", "fy_n_per_m", "mz_nm_per_m"):
        parts = sum(probes[f"L_{part}_{c}"] for part in ("left", "right", "bottom", "roof"))
        assert np.allclose(parts[1:], probes[f"L_{c}"][1:], rtol=1e-9, atol=1e-9 * weight)
    assert all(np.isnan(probes[c][0]) for c in probes if c.startswith("L_"))  # no pressure solved at t = 0


SWAY_DEPTH = 0.1
K1 = math.pi / LENGTH
OMEGA_1 = math.sqrt(G * K1 * math.tanh(K1 * SWAY_DEPTH))  # the first sloshing mode, rad/s
OMEGA = 0.2 * OMEGA_1
AMPLITUDE = 0.1
PERIOD = 2 * math.pi / OMEGA
SWAY_CASE = f"""\
name: slow sway loads
tank: {{length_m: {LENGTH}, height_m: 0.3}}
layers:
  - {{fluid: water, depth_m: {SWAY_DEPTH}}}
motion:
  - {{dof: sway, amplitude_m: {AMPLITUDE}, omega_rad_s: {OMEGA:.6f}}}
ramp: {{periods: 1}}
resolution: {{spacing_m: 0.01}}
time: {{end_s: {4 * PERIOD:.4f}, probe_interval_s: 0.02, snapshot_interval_s: {4 * PERIOD:.4f}}}
probes:
  - {{name: L, kind: load}}
"""


def first_harmonic(t: np.ndarray, signal: np.ndarray, omega: float) -> complex:
    """a + i b of the least-squares fit a sin(omega t) + b cos(omega t) + c."""
    basis = np.stack([np.sin(omega * t), np.cos(omega * t), np.ones_like(t)], axis=1)
    (a, b, _), *_ = np.linalg.lstsq(basis, signal, rcond=None)
    return complex(a, b)


def test_sway_far_below_the_first_mode_loads_the_tank_with_the_rigid_body_force(tmp_path):
    # omega = 0.2 omega_1: the liquid moves with the tank, F = M omega^2 X sin(omega t), within 3%
    # (linear theory adds the first mode's share, about 1% here).
    probes = run(tmp_path, SWAY_CASE)
    window = probes["t_s"] >= 2 * PERIOD
    harmonic = first_harmonic(probes["t_s"][window], probes["L_fx_n_per_m"][window], OMEGA)
    rigid = RHO * LENGTH * SWAY_DEPTH * OMEGA**2 * AMPLITUDE
    assert abs(harmonic) == pytest.approx(rigid, rel=0.03), f"|F| {abs(harmonic):.3f} N/m vs M w^2 X {rigid:.3f}"
    assert abs(np.angle(harmonic)) < 0.1, f"phase {np.angle(harmonic):.3f} rad against the displacement"


IMPACT_CASE = """\
name: impact on the far wall
tank: {length_m: 0.4, height_m: 0.3}
blocks:
  - {fluid: water, x_m: [0.0, 0.1], y_m: [0.0, 0.2]}
resolution: {spacing_m: 0.01}
time: {end_s: 0.4, probe_interval_s: 0.02, snapshot_interval_s: 0.1}
probes:
  - {name: P, kind: pressure, x_m: 0.4, y_m: 0.02}
  - {name: P_max, kind: pressure, x_m: 0.4, y_m: 0.02, statistic: max}
  - {name: P_mean, kind: pressure, x_m: 0.4, y_m: 0.02, statistic: mean}
  - {name: P_fine, kind: pressure, x_m: 0.4, y_m: 0.02, interval_s: 0.0002}
  - {name: P_fine_max, kind: pressure, x_m: 0.4, y_m: 0.02, interval_s: 0.0002, statistic: max}
  - {name: S, kind: pressure, x_m: 0.4, y_m: 0.03, size_m: 0.04}
"""
"""A dam break striking the right wall. P_fine's interval is shorter than most steps, so it
reads nearly every step; P_max and P_mean take their statistic over every step at the coarse
interval, P_fine_max at the fine one; S is a 4 cm sensor on the wall."""


@pytest.fixture(scope="module")
def impact(tmp_path_factory) -> tuple[dict[str, np.ndarray], Path]:
    """The probes (as floats, NaN where not due) and the output directory of IMPACT_CASE."""
    tmp_path = tmp_path_factory.mktemp("impact")
    probes = {name: values.astype(float) for name, values in run(tmp_path, IMPACT_CASE).items()}
    return probes, tmp_path / "out"


def test_peak_pressure_statistics_keep_an_impact_between_samples(impact):
    probes, _ = impact
    t = probes["t_s"]
    # NaN where not due, and at t = 0, before the first pressure solve.
    coarse, fine = ~np.isnan(probes["P_max"]), ~np.isnan(probes["P_fine"])
    assert np.count_nonzero(fine) == 2000 and t[fine][0] == pytest.approx(0.0002)
    # Each coarse max is the largest of the fine maxima since the last coarse sample (every step is
    # in one fine interval), and each coarse mean lies within the fine readings' range there.
    times, peaks, means = t[coarse], probes["P_max"][coarse], probes["P_mean"][coarse]
    for previous, now, peak, mean in zip(times[:-1], times[1:], peaks[1:], means[1:], strict=True):
        window = fine & (t > previous + 1e-9) & (t <= now + 1e-9)
        assert peak == probes["P_fine_max"][window].max()
        assert peak >= probes["P_fine"][window].max()
        assert probes["P_fine"][window].min() - 1e-9 <= mean <= peak + 1e-9
    # The impact is shorter than the coarse interval: the plain samples miss most of it.
    assert np.nanmax(probes["P"]) < 0.5 * np.nanmax(probes["P_max"])


def test_a_sensor_reads_the_mean_of_the_wall_particles_under_it(impact):
    probes, out = impact
    spacing, size, y_m = 0.01, 0.04, 0.03
    checked = 0
    for frame in sorted((out / "snapshots").glob("*.parquet")):
        snap = {k: np.array(v) for k, v in pq.read_table(frame).to_pydict().items()}
        # Under the sensor: the right wall's first layer (kind 1, half a spacing outside x = L),
        # whose faces at x = L lie within size / 2 of the point.
        under = (
            (snap["kind"] == 1) & np.isclose(snap["x_m"], 0.4 + spacing / 2) & (np.abs(snap["y_m"] - y_m) <= size / 2)
        )
        assert np.count_nonzero(under) == 4
        row = np.flatnonzero(np.isclose(probes["t_s"], snap["t_s"][0]))[0]
        if snap["t_s"][0] == 0.0:  # before the first pressure solve: no reading
            assert np.isnan(probes["S"][row])
        else:
            assert probes["S"][row] == pytest.approx(snap["p_pa"][under].mean(), rel=1e-12, abs=1e-9)
        checked += 1
    assert checked == 5
