"""The linear transient from rest (slosh.theory.transient) against the steady theory it must tend to, and
the beat of a detuned resonance (docs/theory.md sections 2.4 and 2.6)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from slosh.case import load_case
from slosh.scene.motion import ramp_duration
from slosh.theory import modes, transient

CASES = Path(__file__).resolve().parents[2] / "cases"


def steady(case, x_m: float, damping: float) -> np.ndarray:
    c = case.motion[0]
    kwargs = (
        {"sway_m": c.amplitude_m}
        if c.dof == "sway"
        else {"roll_rad": math.radians(c.amplitude_deg), "center_z_m": c.center_m[1]}
    )
    return modes.steady_elevation(modes.stack(case), x_m, c.omega, damping=damping, **kwargs)


@pytest.mark.parametrize("name", ["three_layer_roll", "three_layer_sway", "two_layer_xue"])
def test_damped_transient_settles_on_the_steady_response(name):
    # zeta = 0.05 decays the free modes by e^-15 within 60 s; the 31 modes kept against the steady
    # theory's 101 are the only difference left (well under 0.5% at the wall).
    case = load_case(CASES / f"{name}.yaml")
    x_m, omega = 0.01, case.motion[0].omega
    t = np.linspace(0.0, 80.0, 16001)
    history = transient.transient_elevation(case, x_m, t, damping=0.05)
    late = t > 80.0 - 3 * 2 * math.pi / omega
    expected = steady(case, x_m, damping=0.05)
    for i, interface in enumerate(modes.stack(case).names):
        z = np.exp(1j * (omega * t[late]))
        fitted = 2 * np.mean(history[interface][late] * z.conj()) * 1j  # Im(Z e^{i omega t}) -> Z
        assert abs(fitted - expected[i]) < 0.005 * abs(expected[i]), f"{interface}: {fitted} vs {expected[i]}"


@pytest.mark.parametrize("name", ["three_layer_roll", "three_layer_sway", "two_layer_xue"])
def test_damped_transient_loads_settle_on_the_steady_loads(name):
    # Issue 18: the time-domain force and moment of docs/theory.md 2.10 against their steady forms
    # (the force the momentum balance's, which the wall pressure equals); the same 0.5% as the
    # elevations. About the bottom's centre, whose rest weight has no moment.
    case = load_case(CASES / f"{name}.yaml")
    c = case.motion[0]
    omega, about = c.omega, (case.tank.length_m / 2, 0.0)
    t = np.linspace(0.0, 80.0, 16001)
    history = transient.transient_loads(case, t, 0.05, about)
    late = t > 80.0 - 3 * 2 * math.pi / omega
    center = tuple(c.center_m) if c.dof == "roll" else None
    sway_m, roll_rad = (c.amplitude_m, 0.0) if c.dof == "sway" else (0.0, c.amplitude_in_rad)
    steady_f, steady_m = modes.wall_loads(modes.stack(case), omega, about, sway_m, roll_rad, center, 0.05)
    assert abs(steady_f - modes.steady_force(modes.stack(case), omega, damping=0.05, **modes.drive(c))) < 1e-9 * abs(
        steady_f
    )
    z = np.exp(1j * (omega * t[late]))
    for name_, expected in (("force_x_n_per_m", steady_f), ("moment_nm_per_m", steady_m)):
        series = history[name_][late]
        fitted = 2 * np.mean((series - series.mean()) * z.conj()) * 1j
        assert abs(fitted - expected) < 0.005 * abs(expected), f"{name_}: {fitted} vs {expected}"


def test_undamped_roll_beats_at_the_detuning():
    # Roll 1 deg at 1.83 rad/s against the in-phase internal mode at 1.8685 rad/s: from rest the
    # CW interface beats, its envelope first peaking half a beat period pi / (omega_n - omega) after
    # the middle of the ramp, at close to twice the steady amplitude.
    case = load_case(CASES / "three_layer_roll.yaml")
    omega = case.motion[0].omega
    omega_n = modes.wave_modes(modes.stack(case), 1)[1].omega_rad_s
    t = np.linspace(0.0, 200.0, 40001)
    cw = transient.transient_elevation(case, 0.01, t, damping=0.0)["cyclohexane/water"]
    period = 2 * math.pi / omega
    starts = np.arange(0.0, t[-1] - period, period)
    envelope = np.array([np.abs(cw[(t >= a) & (t < a + period)]).max() for a in starts])
    peak_s = starts[np.argmax(envelope)] + period / 2
    expected_s = ramp_duration(case) / 2 + math.pi / (omega_n - omega)
    assert peak_s == pytest.approx(expected_s, abs=period), (
        f"envelope peak at {peak_s:.1f} s, expected {expected_s:.1f} s"
    )
    ratio = envelope.max() / abs(steady(case, 0.01, damping=0.0)[1])
    assert 1.6 < ratio < 2.0, f"beat peak {ratio:.2f} x the steady amplitude"


def test_a_motion_table_of_the_sway_gives_the_sway_s_transient(tmp_path):
    # The Xue tank's ramped sway, once as the harmonic and once as a 200 Hz table of the same
    # ramped displacement: the core's spline of the table carries the same acceleration, so the
    # two histories agree to the spline's error.
    harmonic = load_case(CASES / "two_layer_xue.yaml", ["time.end_s=6"])
    c, ramp_s = harmonic.motion[0], ramp_duration(harmonic)
    t = np.linspace(0.0, 6.0, 1201)
    r = np.where(t < ramp_s, 0.5 * (1 - np.cos(math.pi * t / ramp_s)), 1.0)
    x = r * c.amplitude_m * np.sin(c.omega * t + c.phase_rad)
    rows = "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, x, strict=True))
    (tmp_path / "sway.csv").write_text("t_s,x_m\n" + rows)
    as_table = f"motion=[{{dof: table, file: {tmp_path / 'sway.csv'}}}]"
    table = load_case(CASES / "two_layer_xue.yaml", ["time.end_s=6", "ramp=null", as_table])
    probe = np.linspace(0.0, 6.0, 601)
    expected = transient.transient_elevation(harmonic, 0.004, probe, damping=0.01)
    got = transient.transient_elevation(table, 0.004, probe, damping=0.01)
    for name, e in expected.items():
        assert np.max(np.abs(got[name] - e)) < 0.005 * np.max(np.abs(e)), name


def test_a_constant_load_on_undamped_oscillators_gives_one_minus_cosine():
    # q'' + w^2 q = f from rest: q = f / w^2 (1 - cos w t), q' = f / w sin w t, exact however coarse
    # the samples (here 2.5 to 13 per period).
    omega = np.array([0.5, 1.3, 2.5])
    t = np.linspace(0.0, 40.0, 41)
    f = np.array([1.0, -2.0, 0.3])
    q, rate = transient.modal_response(omega, 0.0, np.tile(f, (t.size, 1)), t)
    wt = np.outer(t, omega)
    assert q == pytest.approx(f / omega**2 * (1 - np.cos(wt)), rel=1e-9, abs=1e-12)
    assert rate == pytest.approx(f / omega * np.sin(wt), rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("zeta", [0.02, 0.5, 1.0, 2.0])
def test_a_ramp_load_on_damped_oscillators_is_exact(zeta):
    # q'' + 2 zeta w q' + w^2 q = r t from rest, a load linear in time and so exact between samples:
    # q = r / w^2 (t - 2 zeta / w + g), g the free motion from g(0) = 2 zeta / w, g'(0) = -1, and
    # q' = r / w^2 (1 - h), h the free motion from h(0) = 1, h'(0) = 0. A free motion from (a, b) is
    # ((b - s2 a) e^(s1 t) - (b - s1 a) e^(s2 t)) / (s1 - s2), s the roots of s^2 + 2 zeta w s + w^2
    # (at zeta = 1, the double root's (a + (b + w a) t) e^(-w t)).
    omega, r = np.array([0.8, 3.0]), 0.7
    t = np.linspace(0.0, 30.0, 301)
    q, rate = transient.modal_response(omega, zeta, np.outer(r * t, np.ones(2)), t)

    def free(w: float, a: float, b: float) -> np.ndarray:
        if zeta == 1.0:
            return (a + (b + w * a) * t) * np.exp(-w * t)
        s1, s2 = np.roots([1.0, 2 * zeta * w, w**2]).astype(complex)
        return (((b - s2 * a) * np.exp(s1 * t) - (b - s1 * a) * np.exp(s2 * t)) / (s1 - s2)).real

    for j, w in enumerate(omega):
        assert q[:, j] == pytest.approx(r / w**2 * (t - 2 * zeta / w + free(w, 2 * zeta / w, -1.0)), abs=1e-10)
        assert rate[:, j] == pytest.approx(r / w**2 * (1 - free(w, 1.0, 0.0)), abs=1e-10)
