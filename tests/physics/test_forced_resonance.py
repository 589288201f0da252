"""Forced resonance of the internal wave (issue 16): the internal decay's two layers of `slosh
validate` (water over dichloromethane, 8 per layer) swayed by a motion table for three periods at
their internal frequency, under a sin^2 envelope, then left to ring. Linear theory from rest
(`slosh.theory.transient`: the modal convolution of the table's acceleration, as the core applies it,
every mode at the internal mode's laminar damping ratio from `slosh.theory.damping`) gives the ringing
amplitude; the run must reach it within 15%, and a scheme that over-damps the wave does not."""

from __future__ import annotations

import math

import numpy as np
import pytest
from slosh import run
from slosh.analysis.signals import harmonic_fit
from slosh.theory import transient
from slosh.theory.damping import laminar_damping_ratio
from slosh.theory.modes import stack
from slosh.validation import free_decay as decay
from slosh.validation.spec import Run, build_case, probe_log

pytestmark = pytest.mark.slow

PER_LAYER = 8
DRIVE_PERIODS = 3
RING_PERIODS = 2.5
SWAY_M = 0.02
"""The drive's peak sway: it rings the interface at about 5 mm near the wall (0.8 spacing, k a = 0.08)."""
TOLERANCE = 0.15
TABLE_HZ = 200


def drive_table(path, omega: float) -> float:
    """A sway of SWAY_M sin^2(pi t / T_d) sin(omega t) over T_d = DRIVE_PERIODS periods, written as
    a motion table at `path`; the tank is still after it. Returns T_d, s."""
    drive_s = DRIVE_PERIODS * 2 * math.pi / omega
    t = np.linspace(0.0, drive_s, int(drive_s * TABLE_HZ) + 1)
    x = SWAY_M * np.sin(math.pi * t / drive_s) ** 2 * np.sin(omega * t)
    path.write_text("t_s,x_m\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, x, strict=True)))
    return drive_s


def ringing(tmp_path, overrides: tuple[str, ...]) -> tuple[float, float]:
    """The interface's first harmonic at the probe over the ringing after the drive: run, theory (m)."""
    spacing = decay.INTERNAL_LAYER_M / PER_LAYER
    mode = decay.mode_of(build_case(decay.internal_flat_scene(spacing, 1.0)), 1)
    drive_s = drive_table(tmp_path / "drive.csv", mode.omega_rad_s)
    end_s = drive_s + RING_PERIODS * mode.period_s
    scene = decay.internal_flat_scene(spacing, end_s) | {"name": "forced resonance"}
    scene["motion"] = [{"dof": "table", "file": str(tmp_path / "drive.csv")}]
    spec = Run("forced_resonance", spacing, f"{PER_LAYER}/layer", end_s, overrides=(*overrides, "solver.threads=1"))
    case = build_case(scene, spec)
    out = tmp_path / "out"
    run(case, out, progress=False)
    log = probe_log(out)
    t, eta = log["t_s"], log["eta"]
    zeta = laminar_damping_ratio(stack(case), mode)
    theory = transient.transient_elevation(case, scene["probes"][0]["x_m"], t, zeta)["water/dichloromethane"]
    after = t >= drive_s
    measured = harmonic_fit(t[after], np.nan_to_num(eta[after]), mode.omega_rad_s).amplitude
    expected = harmonic_fit(t[after], theory[after], mode.omega_rad_s).amplitude
    return measured, expected


def test_a_resonant_drive_rings_the_interface_to_linear_theory(tmp_path):
    # Measured (one thread): 4.87 mm against theory's 5.35 (-9%); the per-step scheme
    # (`physics.stabilisation: per_step`) rings at 0.42 mm, -92%, the over-damping of docs/stabilisation.md.
    measured, expected = ringing(tmp_path, ("physics.stabilisation=per_unit_time",))
    assert measured == pytest.approx(expected, rel=TOLERANCE), (
        f"{measured * 1e3:.2f} mm against theory's {expected * 1e3:.2f} mm"
    )
