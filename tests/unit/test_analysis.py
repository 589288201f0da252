"""`slosh analyze`: frequencies, decay, steady state and first harmonics of synthetic probe logs with known
signals, the refusals, and one real run through the command."""

from __future__ import annotations

import cmath
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import SWAYING_STEADY_TOLERANCE, run_slosh
from slosh import load_case
from slosh.analysis.analyze import ANALYSIS_FILE, analyze_run, excitation_of
from slosh.analysis.report import COLUMNS, print_analysis
from slosh.analysis.signals import NO_READINGS, NO_TONE, NOT_A_DECAY, STEADY_TOLERANCE
from slosh.run.output import ProbeLog, write_run_json
from slosh.run.probes import ProbeColumn
from slosh.theory.damping import laminar_damping_ratio
from slosh.theory.modes import stack, steady_force

DT = 0.01  # s, the default probe interval
RNG = np.random.default_rng(5)


def synthetic_run(out: Path, t: np.ndarray, signals: dict[str, tuple[str, np.ndarray]], motion: list[dict]) -> Path:
    """A run directory holding `signals` (name -> (probe kind, samples)) as its probe log, written by the
    solver's own writer, and a run.json whose case has `motion` (resolved-case form)."""
    out.mkdir(parents=True)
    units = {"elevation": "m", "pressure": "Pa"}
    columns = [ProbeColumn(name, units[kind], {"name": name, "kind": kind}) for name, (kind, _) in signals.items()]
    write_run_json(out, {"status": "completed", "case": {"name": "synthetic", "motion": motion}})
    log = ProbeLog(out, columns, case_text="", motion="synthetic")
    for k, tk in enumerate(t):
        log.add(float(tk), [float(x[k]) for _, x in signals.values()])
    log.merge()
    return out


def sway(amplitude_m: float, omega: float, phase: float = 0.0) -> dict:
    return {"dof": "sway", "amplitude_m": amplitude_m, "omega_rad_s": omega, "frequency_hz": None, "phase_rad": phase}


def test_free_decay_frequency_and_damping(tmp_path):
    """A released wave c + A e^(-zeta w t) cos(w_d t), with 2% noise: omega_d within 0.5%, zeta within 5%."""
    omega_n, zeta = 5.38, 0.02
    omega_d = omega_n * math.sqrt(1 - zeta**2)
    t = np.arange(0, 20, DT)
    decay = np.exp(-zeta * omega_n * t) * np.cos(omega_d * t)
    noise = RNG.normal(0, 0.02, t.size)
    run = synthetic_run(
        tmp_path / "run", t,
        {"FS": ("elevation", 0.01 * (decay + noise)), "P": ("pressure", 980.0 + 50.0 * (decay + noise))},
        motion=[],
    )  # fmt: skip
    report = analyze_run(run)
    assert report["excitation"] == {
        "dof": None, "omega_rad_s": None, "amplitude": None, "amplitude_unit": None, "phase_rad": None,
        "note": "the tank is at rest",
    }  # fmt: skip
    for name in ("FS", "P"):
        probe = report["probes"][name]
        assert probe["free_decay"]["omega_rad_s"] == pytest.approx(omega_d, rel=0.005)
        assert probe["free_decay"]["damping_ratio"] == pytest.approx(zeta, rel=0.05)
        assert probe["dominant"][0]["omega_rad_s"] == pytest.approx(omega_d, rel=0.01)
        assert probe["steady_from_s"] is None and probe["first_harmonic"] is None
    assert report["probes"]["P"]["unit"] == "Pa" and report["probes"]["FS"]["quantity"] == "elevation"
    assert json.loads((run / ANALYSIS_FILE).read_text()) == report


def test_forced_response_amplitude_and_phase_after_a_ramp_and_a_transient(tmp_path):
    """a r(t) sin(w t + phase_e + phi) + a decaying free oscillation: a within 1%, phi within 0.02 rad."""
    omega, phase_e, a, phi = 3.62, 0.4, 0.012, -2.5
    t = np.arange(0, 30, DT)
    ramp_s = 2 * (2 * math.pi / omega)
    ramp = np.where(t < ramp_s, (1 - np.cos(np.pi * t / ramp_s)) / 2, 1.0)
    forced = ramp * np.sin(omega * t + phase_e + phi)
    transient = np.exp(-0.02 * 5.38 * t) * np.sin(5.38 * t)
    noise = RNG.normal(0, 0.02, t.size)
    run = synthetic_run(
        tmp_path / "run", t,
        {"FS": ("elevation", a * (forced + 0.5 * transient + noise)), "P": ("pressure", 500.0 + 40.0 * forced)},
        motion=[sway(0.01, omega, phase_e)],
    )  # fmt: skip
    report = analyze_run(run)
    assert report["excitation"] == {
        "dof": "sway", "omega_rad_s": omega, "amplitude": 0.01, "amplitude_unit": "m", "phase_rad": phase_e,
        "note": None,
    }  # fmt: skip
    # The free oscillation decays slowly (zeta 0.02): the first harmonic is read once it has faded.
    fs = report["probes"]["FS"]
    assert fs["first_harmonic"]["amplitude"] == pytest.approx(a, rel=0.01)
    assert fs["first_harmonic"]["phase_rad"] == pytest.approx(phi, abs=0.02)
    assert fs["free_decay"] is None  # forced, not a decay
    assert [d["omega_rad_s"] for d in fs["dominant"][:2]] == pytest.approx([omega, 5.38], rel=0.01)
    p = report["probes"]["P"]
    assert p["steady_from_s"] == pytest.approx(ramp_s, abs=2 * math.pi / omega)
    assert p["first_harmonic"]["amplitude"] == pytest.approx(40.0, rel=1e-3)
    assert p["first_harmonic"]["phase_rad"] == pytest.approx(phi, abs=1e-3)


def test_two_tones_are_both_dominant(tmp_path):
    t = np.arange(0, 25, DT)
    x = 0.004 * np.sin(5.38 * t + 1.0) + 0.010 * np.sin(1.87 * t)
    report = analyze_run(synthetic_run(tmp_path / "run", t, {"FS": ("elevation", x)}, motion=[]))
    dominant = report["probes"]["FS"]["dominant"]
    assert [d["omega_rad_s"] for d in dominant] == pytest.approx([1.87, 5.38], rel=0.01)
    assert [d["amplitude"] for d in dominant] == pytest.approx([0.010, 0.004], rel=0.02)
    assert report["probes"]["FS"]["free_decay"] is None


@pytest.mark.parametrize("tau", [1.0, 3.0])
def test_steady_state_starts_once_the_transient_has_died(tmp_path, tau):
    """Steady from when a transient B e^(-t/tau) has died to about the tolerance: at most 2x it then,
    and not later than when it is a quarter of it."""
    omega, a = 3.62, 0.01
    t = np.arange(0, 30, DT)
    x = a * np.sin(omega * t) + a * np.exp(-t / tau) * np.sin(5.38 * t)
    run = synthetic_run(tmp_path / "run", t, {"FS": ("elevation", x)}, motion=[sway(0.01, omega)])
    steady = analyze_run(run)["probes"]["FS"]["steady_from_s"]
    assert math.exp(-steady / tau) <= 2 * STEADY_TOLERANCE
    assert steady <= -tau * math.log(STEADY_TOLERANCE / 4)


def test_a_growing_response_is_never_steady(tmp_path):
    t = np.arange(0, 20, DT)
    x = 0.01 * (t / 20) * np.sin(3.0 * t)  # resonance without damping
    probe = analyze_run(synthetic_run(tmp_path / "run", t, {"FS": ("elevation", x)}, [sway(0.01, 3.0)]))["probes"]["FS"]
    assert probe["steady_from_s"] is None and probe["first_harmonic"] is None and probe["free_decay"] is None


def test_every_missing_value_says_why(tmp_path):
    """A forced run that ends 3.8 s after its 4.19 s ramp, a probe that read nothing, a constant one."""
    t = np.arange(0, 8, DT)
    signals = {
        "FS": ("elevation", 0.01 * np.minimum(t / 4, 1) * np.sin(3.0 * t)),
        "P_empty": ("pressure", np.full(t.size, np.nan)),
        "P_still": ("pressure", np.full(t.size, 1000.0)),
    }
    run = synthetic_run(tmp_path / "run", t, signals, [sway(0.01, 3.0)])
    record = json.loads((run / "run.json").read_text())
    record["case"]["ramp"] = {"periods": 2.0, "duration_s": None}
    write_run_json(run, record)
    report = analyze_run(run)
    ramp_s = 2 * 2 * math.pi / 3.0
    unsteady = (
        f"no steady window: the run ends {t[-1] - ramp_s:.3g} s after the ramp (until {ramp_s:.4g} s), "
        f"under 3 excitation periods ({3 * 2 * math.pi / 3.0:.3g} s)"
    )
    forced = "no free decay under a harmonic excitation"
    probes = report["probes"]
    assert probes["FS"]["missing"] == {"free_decay": forced, "steady_from_s": unsteady, "first_harmonic": unsteady}
    assert probes["P_empty"]["missing"] == {
        "dominant": NO_READINGS, "free_decay": forced, "steady_from_s": NO_READINGS, "first_harmonic": NO_READINGS,
        "peak": NO_READINGS,
    }  # fmt: skip
    assert probes["P_still"]["missing"]["dominant"] == NO_TONE
    assert json.loads((run / ANALYSIS_FILE).read_text()) == report
    # At rest: no excitation to be steady under; a signal that does not decay is no decay.
    at_rest = analyze_run(synthetic_run(tmp_path / "rest", t, signals, []))["probes"]["FS"]["missing"]
    assert at_rest == {"free_decay": NOT_A_DECAY, "steady_from_s": "no harmonic excitation",
                       "first_harmonic": "no harmonic excitation"}  # fmt: skip


def test_the_table_aligns_its_columns_and_footnotes_each_reason_once(tmp_path, capsys):
    t = np.arange(0, 20, DT)
    signals = {
        "FS": ("elevation", 0.01 * np.sin(3.0 * t) + 0.004 * np.sin(6.0 * t) + 0.002 * np.sin(9.0 * t)),
        "a_pressure_probe_with_a_long_name": ("pressure", np.full(t.size, np.nan)),
        "P": ("pressure", 980.0 + 1.234e4 * np.sin(3.0 * t)),
    }
    print_analysis(analyze_run(synthetic_run(tmp_path / "run", t, signals, [sway(0.01, 3.0)])), as_json=False)
    lines = capsys.readouterr().out.splitlines()
    header, rows, notes = lines[1], lines[2:5], lines[5:]
    assert notes == ["[1] no free decay under a harmonic excitation", f"[2] {NO_READINGS}"]
    assert rows[1].split()[3:] == ["-[2]", "-[1]", "-[1]"] + ["-[2]"] * 5
    position = 0
    for heading, align in COLUMNS:
        start = header.index(heading, position)
        end = position = start + len(heading)
        for row in [header, *rows]:
            if align == "<":  # every cell starts under its heading
                assert row[start] != " " and (start == 0 or row[start - 1] == " "), (heading, row)
            else:  # and a number ends under its heading's end
                assert row[end - 1] != " " and (end == len(row) or row[end] == " "), (heading, row)


@pytest.mark.parametrize("as_json", [False, True], ids=["table", "json"])
def test_a_reader_that_stops_early_gets_no_broken_pipe_traceback(tmp_path, as_json):
    # `slosh analyze DIR | head -1`: 1500 probes print far more than a pipe holds.
    t = np.arange(0, 0.32, DT)
    run = synthetic_run(tmp_path / "run", t, {f"P{i}": ("pressure", np.sin(t + i)) for i in range(1500)}, [])
    command = [sys.executable, "-m", "slosh", "analyze", str(run), *(["--json"] if as_json else [])]
    with subprocess.Popen(command, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE) as process:
        assert process.stdout is not None and process.stderr is not None
        process.stdout.readline()
        process.stdout.close()
        stderr = process.stderr.read().decode()
        assert process.wait(timeout=120) == 0 and "Traceback" not in stderr, stderr


def test_the_strongest_of_several_components_is_the_excitation():
    roll = {"dof": "roll", "amplitude_deg": 1.0, "amplitude_rad": None, "omega_rad_s": 1.83, "frequency_hz": None,
            "phase_rad": 0.2, "center_m": [0.285, 0.0]}  # fmt: skip
    # g * 1 deg = 0.171 m/s^2 against 0.01 m * 3.62^2 = 0.131 m/s^2
    e = excitation_of([sway(0.01, 3.62), roll])
    chosen = (e["dof"], e["amplitude"], e["amplitude_unit"], e["omega_rad_s"], e["phase_rad"])
    assert chosen == ("roll", 1.0, "deg", 1.83, 0.2)
    assert "strongest of 2" in e["note"]
    assert excitation_of([sway(0.01, 1.0), sway(0.005, 4.0)])["amplitude"] == 0.005  # 0.08 m/s^2 beats 0.01
    table = excitation_of([{"dof": "table", "file": "motion.csv", "center_m": None}])
    assert table["omega_rad_s"] is None and "table" in table["note"]


def test_bad_run_directories_exit_with_2(tmp_path):
    short = synthetic_run(tmp_path / "short", np.arange(0, 0.1, DT), {"FS": ("elevation", np.zeros(10))}, [])
    empty = tmp_path / "empty"
    empty.mkdir()
    write_run_json(empty, {"status": "running", "case": {}})
    for target, reason in (
        (tmp_path / "missing", "is not a slosh run directory"),
        (empty, "has no probe log"),
        (short, "too short a log"),
    ):
        result = run_slosh("analyze", str(target), cwd=tmp_path)
        assert result.returncode == 2, result.stderr
        assert reason in result.stderr and "Traceback" not in result.stderr
        assert len(result.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_analyze_a_real_run_through_the_command(swaying_run):
    tolerance = str(SWAYING_STEADY_TOLERANCE)
    table = run_slosh("analyze", str(swaying_run), "--steady-tolerance", tolerance, cwd=swaying_run.parent)
    assert table.returncode == 0, table.stderr
    assert "excitation: sway 0.01 m sin(8 t + 0.3)" in table.stdout
    assert all(name in table.stdout for name in ("FS", "P"))
    as_json = run_slosh("analyze", str(swaying_run), "--json", "--steady-tolerance", tolerance, cwd=swaying_run.parent)
    assert as_json.returncode == 0, as_json.stderr
    report = json.loads(as_json.stdout)
    assert report == json.loads((swaying_run / ANALYSIS_FILE).read_text())
    assert report["excitation"]["omega_rad_s"] == 8.0 and report["steady_tolerance"] == SWAYING_STEADY_TOLERANCE
    for name, quantity, unit in (("P", "pressure", "Pa"), ("FS", "elevation", "m")):
        probe = report["probes"][name]
        assert (probe["quantity"], probe["unit"]) == (quantity, unit)
        assert probe["dominant"][0]["omega_rad_s"] == pytest.approx(8.0, rel=0.03)
        # Below the first mode the liquid follows the body force -D'' in the tank frame: it piles
        # up at the right wall when the tank is furthest right, so the left wall reads half a
        # period out of phase with the displacement.
        assert abs(probe["first_harmonic"]["phase_rad"]) > 0.8 * math.pi
        assert probe["free_decay"] is None


@pytest.mark.slow
def test_analyze_gives_the_first_harmonic_and_the_peak_of_every_load_column(swaying_run):
    report = analyze_run(swaying_run, steady_tolerance=SWAYING_STEADY_TOLERANCE)
    columns = [f"L_{c}" for c in ("fx_n_per_m", "fy_n_per_m", "mz_nm_per_m")]
    for name in [*columns, *(f"{c}_earth" for c in columns)]:
        probe = report["probes"][name]
        assert (probe["quantity"], probe["unit"]) == (("moment", "N m/m") if "_mz_" in name else ("force", "N/m"))
        log = pq.read_table(swaying_run / "probes.parquet").column(name).to_numpy()
        assert abs(probe["peak"]["value"]) == np.nanmax(np.abs(log))
    # The force's first harmonic against linear theory with each mode's laminar damping (issue 18:
    # 10% and 0.1 rad); measured +3.3% and -0.023 rad, below the first mode and in phase.
    case = load_case(swaying_run.parent / "case.yaml")
    layers = stack(case)
    theory = steady_force(layers, 8.0, sway_m=0.01, damping=lambda m: laminar_damping_ratio(layers, m))
    first = report["probes"]["L_fx_n_per_m"]["first_harmonic"]
    assert first["amplitude"] == pytest.approx(abs(theory), rel=0.10)
    assert abs(math.remainder(first["phase_rad"] - cmath.phase(theory), 2 * math.pi)) < 0.1


@pytest.mark.parametrize("zeta", [0.015, 0.05, 0.3])
def test_damped_fit_recovers_a_short_heavily_damped_decay(zeta):
    # 0.015: a first search that lands on sigma = 0 must still refine sigma (it read
    # 0.0104 for 0.015 when the refined grid's step was taken from the grid clipped at zero).
    from slosh.analysis.signals import damped_fit

    omega_n = 8.8
    omega_d, sigma = omega_n * math.sqrt(1 - zeta**2), zeta * omega_n
    t = np.arange(0.0, 2.0, 0.005)
    x = 0.003 - 0.001 * t + 0.01 * np.exp(-sigma * t) * np.cos(omega_d * t + 0.4)
    fit, r2 = damped_fit(t, x, omega_guess_rad_s=7.0)
    assert fit.omega_rad_s == pytest.approx(omega_d, rel=2e-3) and fit.damping_ratio == pytest.approx(zeta, rel=0.02)
    assert r2 > 0.999


@pytest.mark.parametrize("zeta", [0.015, 0.3, 0.6])
def test_damped_fit_of_an_exact_decay_is_exact(zeta):
    # The grid's best point only starts the search: least squares then reaches the minimum, here
    # the decay itself (the grid alone read omega_d within 2e-4 and zeta within 1%).
    from slosh.analysis.signals import damped_fit

    omega_d, sigma = 8.8 * math.sqrt(1 - zeta**2), zeta * 8.8
    t = np.arange(0.0, 2.0, 0.005)
    fit, r2 = damped_fit(t, 0.002 + 0.01 * np.exp(-sigma * t) * np.sin(omega_d * t + 1.1), omega_guess_rad_s=7.0)
    assert fit.omega_rad_s == pytest.approx(omega_d, rel=1e-5) and fit.damping_ratio == pytest.approx(zeta, rel=1e-5)
    assert r2 == pytest.approx(1.0, abs=1e-9)
