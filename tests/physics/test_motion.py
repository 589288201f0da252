"""The moving tank: fictitious forces against the closed forms of a tank accelerated or tilted steadily.

In the tank frame a tank moving at constant acceleration a feels the body force (-a, -g),
and a tank rolled by theta feels gravity rotated, (-g sin theta, -g cos theta). Once at
rest the liquid has a bottom pressure gradient dp/dx = rho f_x, and its free surface and
every interface are planes of slope f_x / f_y. Both states are reached through a
smooth start: the roll through the case's half-cosine ramp, the acceleration through a
table whose acceleration rises as a half cosine. The issue's tolerance on the angles is 3%.

The ramp must be slow against the slowest mode, the internal one: with 0.06 m of a
2000 kg/m^3 liquid under 0.06 m of water in a 0.4 m tank its period is 1.9 s (two-layer
linear theory), so the ramp takes 4 s (about two periods, leaving a residual slosh of a
few per cent of the tilt) and the average runs over the next 3 s.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import run_slosh

pytestmark = pytest.mark.slow

RHO_BOTTOM, G = 2000.0, 9.81  # the heavy liquid at the bottom
X_LEFT, X_RIGHT = 0.04, 0.36
SPACING = 0.01  # six particles across each 0.06 m layer
RAMP_S, SETTLED_S, END_S = 4.0, 4.0, 7.0
TILT_CASE = """\
name: {name}
tank: {{length_m: 0.4, height_m: 0.25}}
fluids:
  heavy: {{density_kg_m3: 2000.0, viscosity_pa_s: 1.0e-3, surface_tension_n_m: 0.03}}
layers:
  - {{fluid: heavy, depth_m: 0.06}}
  - {{fluid: water, depth_m: 0.06}}
motion:
  - {{dof: table, file: motion.csv{center}}}
{ramp}
resolution: {{spacing_m: {spacing}}}
time: {{end_s: {end}, probe_interval_s: 0.01, snapshot_interval_s: 0.25}}
probes:
  - {{name: P_left, kind: pressure, x_m: {left}, y_m: 0.01}}
  - {{name: P_right, kind: pressure, x_m: {right}, y_m: 0.01}}
  - {{name: L, kind: load, about_m: [0.2, 0.0]}}
"""
LAYERS = [(RHO_BOTTOM, 0.06), (1000.0, 0.06)]  # density kg/m^3 and depth m, bottom up
LENGTH, HEIGHT = 0.4, 0.25
MASS = sum(rho * depth * LENGTH for rho, depth in LAYERS)  # kg per m of width


RUNS: dict[tuple[str, float], tuple[dict, dict[str, np.ndarray], Path]] = {}


def run_tilt(
    tmp_path: Path, table: str, center: str, ramp: str, epsilon: float
) -> tuple[dict, dict[str, np.ndarray], Path]:
    """The tilt run of this table and smoothing, run once per session (the load tests read the
    runs of the tilt tests)."""
    key = (table, epsilon)
    if key not in RUNS:
        RUNS[key] = _run_tilt(tmp_path, table, center, ramp, epsilon)
    return RUNS[key]


def _run_tilt(
    tmp_path: Path, table: str, center: str, ramp: str, epsilon: float
) -> tuple[dict, dict[str, np.ndarray], Path]:
    case = tmp_path / "case.yaml"
    text = TILT_CASE.format(
        name="tilt", center=center, left=X_LEFT, right=X_RIGHT, spacing=SPACING, ramp=ramp, end=END_S
    )
    case.write_text(text)
    (tmp_path / "motion.csv").write_text(table)
    out = tmp_path / "out"
    smoothing = f"physics.velocity_smoothing_epsilon={epsilon}"
    result = run_slosh("run", str(case), "--out", str(out), "--set", smoothing, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    probes = pq.read_table(out / "probes.parquet").to_pydict()
    return json.loads((out / "run.json").read_text()), {k: np.array(v) for k, v in probes.items()}, out


def settled_pressure_gradient(probes: dict[str, np.ndarray]) -> float:
    """Bottom pressure gradient, Pa/m, from the two pressure probes, averaged once settled."""
    window = probes["t_s"] >= SETTLED_S
    return float((probes["P_right"][window] - probes["P_left"][window]).mean() / (X_RIGHT - X_LEFT))


def settled_slopes(out: Path) -> dict[str, float]:
    """Slopes of the interface and the free surface once settled.

    In every spacing-wide column between the probes the height of a layer's top is the
    spacing times the number of particles of it and the layers below (one particle per
    spacing squared): a mass count, blind to splashes and to the half-spacing steps of a
    surface read from particle positions. A least-squares line through ~30 columns gives
    the slope; the slopes of the settled snapshots are averaged.
    """
    slopes: dict[str, list[float]] = {"water/heavy": [], "free_surface": []}
    for frame in sorted((out / "snapshots").glob("*.parquet")):
        snap = pq.read_table(frame).to_pydict()
        if snap["t_s"][0] < SETTLED_S:
            continue
        fluid = np.array(snap["kind"]) == 0
        column = np.floor(np.array(snap["x_m"])[fluid] / SPACING).astype(int)
        phase = np.array(snap["phase"])[fluid]
        columns = np.arange(round(X_LEFT / SPACING), round(X_RIGHT / SPACING))
        centres = (columns + 0.5) * SPACING
        for name, below in (("water/heavy", phase == 0), ("free_surface", np.ones_like(phase, dtype=bool))):
            heights = [SPACING * np.sum(below & (column == c)) for c in columns]
            slopes[name].append(np.polyfit(centres, heights, 1)[0])
    assert all(len(s) >= 5 for s in slopes.values())
    return {name: float(np.mean(s)) for name, s in slopes.items()}


def check_tilt(record: dict, probes: dict[str, np.ndarray], out: Path, f_x: float, f_y: float) -> None:
    # 5% on the pressure gradient: ~600 Pa across the probes against particle noise of tens of Pa.
    dp = settled_pressure_gradient(probes)
    assert dp == pytest.approx(RHO_BOTTOM * f_x, rel=0.05), f"dp/dx {dp:.1f} Pa/m vs {RHO_BOTTOM * f_x:.1f}"
    for name, slope in settled_slopes(out).items():
        angle, expected = math.atan(slope), math.atan(-f_x / f_y)
        assert angle == pytest.approx(expected, rel=0.03), f"{name}: {angle:.4f} rad vs {expected:.4f} rad"


ACCELERATION = 0.2 * G


def accelerating(t: np.ndarray) -> np.ndarray:
    """Displacement whose acceleration rises as a half cosine from 0 to ACCELERATION over
    RAMP_S and then stays (a ramp of the displacement instead would overshoot to 2a)."""
    w = math.pi / RAMP_S
    rising = t**2 / 4 + (np.cos(w * t) - 1) / (2 * w**2)
    at_end = RAMP_S**2 / 4 - 1 / w**2
    after = at_end + RAMP_S / 2 * (t - RAMP_S) + (t - RAMP_S) ** 2 / 2
    return ACCELERATION * np.where(t < RAMP_S, rising, after)


ACCELERATED_TABLE = "t_s,x_m\n" + "".join(
    f"{s:.3f},{x:.12g}\n"
    for s, x in zip(np.arange(0, 2001) / 200, accelerating(np.arange(0, 2001) / 200), strict=False)
)
THETA = 0.2
ROLLED_TABLE = f"t_s,theta_rad\n0,{THETA}\n100,{THETA}\n"


def test_accelerated_tank_tilts_its_layers_to_a_over_g(tmp_path):
    record, probes, out = run_tilt(tmp_path, ACCELERATED_TABLE, "", "", epsilon=0.0)
    assert "table motion.csv:x_m" in record["motion"]
    check_tilt(record, probes, out, -ACCELERATION, -G)


@pytest.mark.parametrize(
    "epsilon",
    [
        pytest.param(0.0, id="no_smoothing"),
        pytest.param(0.2, id="default_smoothing"),
    ],
)
def test_rolled_tank_keeps_its_layers_level(tmp_path, epsilon):
    record, probes, out = run_tilt(
        tmp_path, ROLLED_TABLE, ", center_m: [0.2, 0.0]", f"ramp: {{duration_s: {RAMP_S}}}", epsilon
    )
    # The log carries the tank's angle: the ramp's half cosine, then theta.
    ramp = np.where(probes["t_s"] < RAMP_S, 0.5 * (1 - np.cos(np.pi * probes["t_s"] / RAMP_S)), 1.0)
    assert np.allclose(probes["tank_theta_rad"], THETA * ramp, atol=1e-12)
    assert np.all(probes["tank_x_m"] == 0.0)
    assert b"roll about (0.2, 0) m" in pq.read_schema(out / "probes.parquet").metadata[b"motion"]
    check_tilt(record, probes, out, -G * math.sin(THETA), -G * math.cos(THETA))


def settled_mean(probes: dict[str, np.ndarray], column: str) -> float:
    return float(probes[column][probes["t_s"] >= SETTLED_S].mean())


def test_accelerated_tank_takes_minus_m_a_from_its_liquid(tmp_path):
    # Issue 18: after the transient the liquid moves with the tank, so it pushes on it with -M a, within 1%.
    _, probes, _ = run_tilt(tmp_path, ACCELERATED_TABLE, "", "", epsilon=0.0)
    fx = settled_mean(probes, "L_fx_n_per_m")
    assert fx == pytest.approx(-MASS * ACCELERATION, rel=0.01), f"F_x {fx:.2f} N/m vs -M a {-MASS * ACCELERATION:.2f}"
    fy = settled_mean(probes, "L_fy_n_per_m")
    assert fy == pytest.approx(-MASS * G, rel=0.005), f"F_y {fy:.2f} N/m vs -M g {-MASS * G:.2f}"


def level_layers_moment(theta: float, center: tuple[float, float], cells: int = 800) -> float:
    """Moment about `center` (N m per m, counter-clockwise positive) of the weight of LAYERS
    settled level in a tank rolled by `theta`: in the tank frame gravity is g (-sin, -cos), each
    layer lies between two lines normal to it that hold its area, found by bisection on a grid of
    `cells` x `cells` * HEIGHT / LENGTH squares; the moment of (r - c) x rho g over it."""
    dx = LENGTH / cells
    x, y = np.meshgrid((np.arange(cells) + 0.5) * dx, (np.arange(round(cells * HEIGHT / LENGTH)) + 0.5) * dx)
    down = np.array([-math.sin(theta), -math.cos(theta)])
    height = -(x * down[0] + y * down[1])  # distance against gravity
    rho = np.zeros_like(x)
    below = 0.0
    for density, depth in LAYERS:
        below += depth * LENGTH
        lo, hi = height.min(), height.max()
        for _ in range(60):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if np.count_nonzero(height < mid) * dx * dx < below else (lo, mid)
        rho[(height < hi) & (rho == 0)] = density
    f = rho * G * dx * dx
    return float(np.sum((x - center[0]) * f * down[1] - (y - center[1]) * f * down[0]))


def test_rolled_tank_takes_the_moment_of_its_levelled_weight(tmp_path):
    # Issue 18: the moment about the roll centre is that of the weight of the levelled layers, within 2%.
    _, probes, _ = run_tilt(tmp_path, ROLLED_TABLE, ", center_m: [0.2, 0.0]", f"ramp: {{duration_s: {RAMP_S}}}", 0.2)
    expected = level_layers_moment(THETA, (0.2, 0.0))
    mz = settled_mean(probes, "L_mz_nm_per_m")
    assert mz == pytest.approx(expected, rel=0.02), f"M_z {mz:.3f} N m/m vs the levelled weight's {expected:.3f}"
    # In the earth frame the liquid at rest weighs straight down.
    fx, fy = settled_mean(probes, "L_fx_n_per_m_earth"), settled_mean(probes, "L_fy_n_per_m_earth")
    assert abs(fx) < 0.005 * MASS * G and fy == pytest.approx(-MASS * G, rel=0.005), f"earth force ({fx:.2f}, {fy:.2f})"
