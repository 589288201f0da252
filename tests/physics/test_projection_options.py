"""The per-step scheme's projection options (`physics.stabilisation: per_step`, the earlier
defaults, kept as a case-file option), each against what it is for (docs/stabilisation.md):
`physics.ppe_density: pair`, the variable-coefficient PPE, keeps a still two-layer column's interface
closed; `physics.pressure_repulsion_head: 0` takes the friction of the contact repulsion off an
internal wave; `physics.particle_shifting` keeps a tank without that friction at rest;
`physics.free_surface_head: pressure_gradient` keeps a collapsing column from gaining energy. The scheme of the defaults carries its own checks
(tests/physics/test_stabiliser_rates.py)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from slosh import load_case, run
from slosh.validation import dam_break
from slosh.validation import free_decay as decay
from slosh.validation.spec import build_case, probe_log

pytestmark = pytest.mark.slow

CASES = Path(__file__).resolve().parents[2] / "cases"
LAYER_M = decay.INTERNAL_LAYER_M
SPACING_M = LAYER_M / 8
PER_STEP = {"stabilisation": "per_step"}


def interface_opening_m_s(tmp_path, ppe_density: str) -> float:
    """Vertical speed of the first water row over that of the last dichloromethane row below it,
    over the middle half of a still column 0.1 s after release, m/s (zero for a column at rest)."""
    layers = [("dichloromethane", LAYER_M), ("water", LAYER_M)]
    scene = decay.layers_scene("still column", decay.INTERNAL_LENGTH_M, layers, "water/dichloromethane", SPACING_M, 0.1)
    scene["physics"] = {**PER_STEP, "ppe_density": ppe_density}
    run(build_case(scene), tmp_path / ppe_density, progress=False)
    frame = pq.read_table(sorted((tmp_path / ppe_density / "snapshots").glob("*.parquet"))[-1]).to_pydict()
    x, y, v, kind = (np.asarray(frame[c]) for c in ("x_m", "y_m", "v_m_s", "kind"))
    middle = (kind == 0) & (np.abs(x - decay.INTERNAL_LENGTH_M / 2) < decay.INTERNAL_LENGTH_M / 4)
    row = lambda y0: v[middle & (y >= y0) & (y < y0 + SPACING_M)].mean()  # noqa: E731
    return row(LAYER_M) - row(LAYER_M - SPACING_M)


def test_pair_weighting_keeps_a_still_interface_closed(tmp_path):
    # Measured: 0.05 mm/s with pair, 0.28 mm/s with the paper's particle density (eq. 9).
    opening = interface_opening_m_s(tmp_path, "pair")
    assert abs(opening) < 1.0e-4, f"interface opens at {opening * 1e3:.3f} mm/s"


@pytest.mark.parametrize("shifting", [0.0, 0.01])
def test_repulsion_without_the_head_leaves_an_internal_wave_its_energy(tmp_path, shifting):
    # The interface released in its mode-1 shape; laminar damping (zeta about 0.01-0.02) keeps about
    # 0.95 of the amplitude over a half period. Measured: 0.73 with head 0, 0.48 with head 1 (the default);
    # 0.76 with particle shifting 0.01 too, which keeps such a tank at rest (below).
    scene = decay.internal_scene(SPACING_M, 1.2)
    scene["physics"] = {**PER_STEP, "pressure_repulsion_head": 0.0, "particle_shifting": shifting}
    case = build_case(scene)
    run(case, tmp_path / "out", progress=False)
    log = probe_log(tmp_path / "out")
    t, eta = np.asarray(log["t_s"]), np.asarray(log["eta"])
    half_period = np.pi / decay.mode_of(case, 1).omega_rad_s
    trough = -eta[(t > 0.5 * half_period) & (t < 1.5 * half_period)].min()
    assert trough / eta[0] > 0.65, f"{trough / eta[0]:.2f} of the amplitude left after half a period"


def test_particle_shifting_keeps_a_tank_without_the_head_at_rest(tmp_path):
    # cases/hydrostatic.yaml (0.3 m of water, 0.01 m spacing, 2.5 s). Measured, the fastest fluid
    # particle at the end: 0.106 m/s with head 0 alone, 0.027 with shifting 0.01 too, 0.023 at the
    # defaults (the limit is that of the hydrostatic test).
    physics = ["physics.stabilisation=per_step", "physics.pressure_repulsion_head=0", "physics.particle_shifting=0.01"]
    run(load_case(CASES / "hydrostatic.yaml", physics), tmp_path / "out", progress=False)
    frame = pq.read_table(sorted((tmp_path / "out" / "snapshots").glob("*.parquet"))[-1]).to_pydict()
    fluid = np.asarray(frame["kind"]) == 0
    speed = np.hypot(np.asarray(frame["u_m_s"]), np.asarray(frame["v_m_s"]))[fluid]
    assert abs(frame["t_s"][0] - 2.5) < 1e-9 and speed.max() < 0.05, (
        f"fastest particle {speed.max():.3f} m/s at {frame['t_s'][0]} s"
    )


def test_pressure_gradient_head_keeps_a_collapsing_column_from_gaining_energy(tmp_path):
    # The dam break of cases/dam_break.yaml (a / 20) up to T = 2.65, before the surge meets the far wall: the kinetic
    # energy cannot exceed the potential energy released. Measured, the largest ratio over T = 0.3-2.5:
    # 1.043 with the head along the pressure gradient, 1.087 with the body force's (the default).
    scene = dam_break.scene(dam_break.COLUMN_M / 20)
    scene["time"]["snapshot_interval_s"] = 0.01
    scene["physics"] = {**PER_STEP, "free_surface_head": "pressure_gradient"}
    run(build_case(scene), tmp_path / "out", progress=False)
    energy = dam_break.energy_ratio(tmp_path / "out")
    window = (energy["T"] > 0.3) & (energy["T"] < 2.5)
    worst = energy["ratio"][window].max()
    assert worst < 1.05, f"kinetic energy {worst:.3f} of the potential energy released"
