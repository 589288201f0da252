"""The seed's case 1 (`cases/three_layer_roll.yaml`, the Molin tank rolled at 1.83 rad/s, 0.0125 m)
against linear theory from rest (`slosh.theory.transient`, every mode at the internal mode's
laminar damping): issue 16's check on the left-wall histories of the free surface and both
interfaces over the first 20 s (docs/stabilisation.md, "The seed's case 1 with the uniform head")."""

from __future__ import annotations

import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import CASES, run_slosh
from slosh import load_case
from slosh.theory import transient

pytestmark = pytest.mark.slow

END_S = 20.0
LAMINAR_DAMPING = 0.0045
"""The 2-D laminar damping ratio of the in-phase internal mode (`slosh modes`)."""
RMS_OF_PEAK = 0.10
"""Issue 16: the RMS difference from theory over 0-20 s, as a fraction of theory's peak."""
HANG_S = 3600
"""How long the run may take before the test calls it hung: 4,000 steps, about 5 minutes on two
quiet cores, and several times that on a loaded machine."""
PROBES = {"FS_left": "free_surface", "CW_left": "cyclohexane/water", "WD_left": "water/dichloromethane"}


def test_left_wall_histories_follow_linear_theory(tmp_path):
    # Measured (one thread): FS 0.056, CW 0.029, WD 0.034.
    out = tmp_path / "out"
    path = CASES / "three_layer_roll.yaml"
    result = run_slosh("run", str(path), "--out", str(out), "--end-time", str(END_S), "--set",
                       f"time.snapshot_interval_s={END_S}", cwd=tmp_path, timeout=HANG_S)  # fmt: skip
    assert result.returncode == 0, result.stderr
    probes = pq.read_table(out / "probes.parquet").to_pydict()
    case = load_case(path)
    t = np.asarray(probes["t_s"], dtype=float)
    theory = transient.transient_elevation(case, 0.01, t, LAMINAR_DAMPING)
    errors = {}
    for probe, interface in PROBES.items():
        measured = np.asarray(probes[probe], dtype=float)
        assert np.isfinite(measured).all(), probe
        errors[probe] = float(np.sqrt(np.mean((measured - theory[interface]) ** 2)) / np.abs(theory[interface]).max())
    assert max(errors.values()) < RMS_OF_PEAK, {k: round(v, 3) for k, v in errors.items()}
