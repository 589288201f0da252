"""What the collision model (eqs. 23-24) is for: a heavy drop (3000 kg/m^3) falls 0.1 m into water
and its impact drives particles together. With the model (distance 0.5 l0) every run completes and
no two fluid particles come closer than its distance in any snapshot. Without it they do, or the
impact throws a particle through a wall and the run stops. Measured at l0 = 5 mm: with the model
the closest pair is 0.50 l0 (0.52 at 4 mm, 0.54 with a drop of 1300 kg/m^3); without it 0.43 l0
(0.50 at 4 mm, 0.43 at 1300 kg/m^3), and two runs of three at 3000 kg/m^3 stopped with a
particle out of the tank. No particle crosses into the other phase either way: the default
pressure gradient's contact repulsion already keeps the phases apart."""

from __future__ import annotations

import numpy as np
import pyarrow.parquet as pq
import pytest
import yaml
from slosh import load_case, run

pytestmark = pytest.mark.slow

SPACING_M = 0.005
DROP = {
    "name": "heavy drop into water",
    "tank": {"length_m": 0.4, "height_m": 0.5},
    "fluids": {"heavy": {"density_kg_m3": 3000.0, "viscosity_pa_s": 1.0e-3, "surface_tension_n_m": 0.03}},
    "blocks": [
        {"fluid": "water", "x_m": [0.0, 0.4], "y_m": [0.0, 0.15]},
        {"fluid": "heavy", "x_m": [0.16, 0.24], "y_m": [0.25, 0.33]},
    ],
    "resolution": {"spacing_m": SPACING_M},
    "time": {"end_s": 1.2, "probe_interval_s": 0.01, "snapshot_interval_s": 0.02},
    "probes": [{"name": "p_bottom", "kind": "pressure", "x_m": 0.2, "y_m": 0.01}],
}


def closest_pair(path) -> float:
    """Smallest distance between two fluid particles of a snapshot, m."""
    frame = pq.read_table(path, columns=["x_m", "y_m", "kind"])
    fluid = frame.column("kind").to_numpy() == 0
    p = np.column_stack([frame.column("x_m").to_numpy()[fluid], frame.column("y_m").to_numpy()[fluid]])
    best = np.inf
    for start in range(0, len(p), 512):
        d2 = ((p[start : start + 512, None, :] - p[None, :, :]) ** 2).sum(axis=-1)
        d2[np.arange(d2.shape[0]), np.arange(start, start + d2.shape[0])] = np.inf
        best = min(best, float(d2.min()))
    return best**0.5


@pytest.mark.parametrize("collision", ["on", "off"])
def test_collision_keeps_impacting_particles_apart(tmp_path, collision):
    path = tmp_path / "drop.yaml"
    path.write_text(yaml.safe_dump(DROP, sort_keys=False))
    case = load_case(path, [f"physics.collision={collision}"])
    result = run(case, tmp_path / "out", progress=False)
    closest = min(closest_pair(s) for s in sorted((tmp_path / "out" / "snapshots").glob("*.parquet"))) / SPACING_M
    if collision == "on":
        assert result.status == "completed"
        assert closest >= 0.48, f"closest pair {closest:.2f} l0 with the collision model (distance 0.5 l0)"
    else:
        assert result.status == "diverged" or closest < 0.46, (
            f"closest pair {closest:.2f} l0 without the collision model"
        )
