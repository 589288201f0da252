"""Physics regressions on the compiled core, against theory and experiment (tolerances are physics, keep them)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import CASES, run_slosh
from slosh import load_case
from slosh.validation.dam_break import front_errors
from slosh.validation.hydrostatic import layered_pressure

pytestmark = pytest.mark.slow

RHO, G = 1000.0, 9.81


def run_case(out: Path, case: Path, *args: str) -> tuple[dict, dict[str, np.ndarray]]:
    result = run_slosh("run", str(case), "--out", str(out), *args, cwd=out.parent)
    assert result.returncode == 0, result.stderr
    probes = pq.read_table(out / "probes.parquet").to_pydict()
    return json.loads((out / "run.json").read_text()), {k: np.array(v) for k, v in probes.items()}


@pytest.fixture(scope="module")
def hydrostatic(tmp_path_factory):
    out = tmp_path_factory.mktemp("hydrostatic") / "out"
    record, probes = run_case(out, CASES / "hydrostatic.yaml")
    last = sorted((out / "snapshots").glob("*.parquet"))[-1]
    return record, probes, pq.read_table(last).to_pydict()


def test_hydrostatic_bottom_pressure(hydrostatic):
    record, probes, _ = hydrostatic
    depth = record["case"]["layers"][0]["depth_m"]
    end = record["case"]["time"]["end_s"]
    assert end >= 2.0
    window = probes["t_s"] >= end - 1.0 - 1e-9
    for name in ("P_bottom_mid", "P_bottom_left"):
        y = next(p["y_m"] for p in record["case"]["probes"] if p["name"] == name)
        theory = RHO * G * (depth - y)
        p = probes[name][window]
        assert abs(p.mean() - theory) < 0.02 * theory, f"{name}: mean {p.mean():.1f} Pa vs {theory:.1f} Pa"
        rms = np.sqrt(np.mean((p - p.mean()) ** 2))
        assert rms < 0.05 * theory, f"{name}: RMS fluctuation {rms:.1f} Pa ({rms / theory:.1%})"


def test_hydrostatic_tank_stays_at_rest(hydrostatic):
    record, _, last = hydrostatic
    assert record["case"]["time"]["end_s"] - last["t_s"][0] < 1e-9
    tank = record["case"]["tank"]
    kind = np.array(last["kind"])
    x, y = np.array(last["x_m"])[kind == 0], np.array(last["y_m"])[kind == 0]
    assert np.all((x > 0) & (x < tank["length_m"]) & (y > 0) & (y < tank["height_m"]))
    speed = np.hypot(np.array(last["u_m_s"]), np.array(last["v_m_s"]))[kind == 0]
    assert speed.max() < 0.05, f"max fluid speed {speed.max():.3f} m/s"


@pytest.mark.xfail(
    strict=True,
    reason="known failure, tolerance kept: the front leads Martin & Moyce by +18.1% at T = 1.10 (a/20), its speed within 5% "
    "(crates/mps-core/tests/dam_break.rs). Part of the lead is the experiment's slow start: every run crosses the "
    "table's first line (Z = 1.11) at its time and the next ones about 0.2 early in T (+7.4% with the common 0.175 "
    "shift in T); part is the solver's: the corrected gradient adds up to 8.7% of the released energy where the "
    "free surface cuts the kernel; `free_surface_head: pressure_gradient` halves that and reads +13.2%, and no setting "
    "tried passes at a/30 while keeping still water still and sloshing undamped (docs/stabilisation.md)",
)
def test_dam_break_front_follows_martin_and_moyce(tmp_path):
    record, probes = run_case(tmp_path / "out", CASES / "dam_break.yaml", "--end-time", "0.25")
    front = front_errors(probes["t_s"], probes["front"], record["case"]["blocks"][0]["x_m"][1], G)
    worst = int(np.argmax(np.abs(front["error"])))
    at = f"T = {front['T'][worst]:.2f}: Z = {front['Z'][worst]:.3f} against {front['expected'][worst]:.3f}"
    assert abs(front["error"][worst]) < 0.10, f"front off by {abs(front['error'][worst]):.1%} at {at}"


@pytest.fixture(scope="module")
def three_layer_rest(tmp_path_factory):
    out = tmp_path_factory.mktemp("three_layer_rest") / "out"
    record, probes = run_case(out, CASES / "three_layer_rest.yaml")
    snapshots = [pq.read_table(p).to_pydict() for p in sorted((out / "snapshots").glob("*.parquet"))]
    return load_case(CASES / "three_layer_rest.yaml"), record, probes, snapshots


def test_three_layer_rest_pressures_are_hydrostatic(three_layer_rest):
    case, record, probes, _ = three_layer_rest
    # The defaults' pair PPE carries the density jumps, so `auto` leaves density smoothing off.
    assert case.time.end_s >= 3.0 and not record["models"]["density_smoothing"]["enabled"]
    window = probes["t_s"] >= case.time.end_s - 1.0 - 1e-9
    readings = []
    for name, tolerance in (("P_bottom", 0.02), ("P_WD", 0.03), ("P_CW", 0.03)):
        y = next(p.y_m for p in case.probes if p.name == name)
        theory = layered_pressure(case, y)
        mean = probes[name][window].mean()
        readings.append((name, mean, theory, abs(mean - theory) / theory, tolerance))
    assert all(error < tol for *_, error, tol in readings), "; ".join(
        f"{n}: {m:.1f} Pa vs {t:.1f} Pa ({e:.2%}, limit {tol:.0%})" for n, m, t, e, tol in readings
    )


def test_three_layer_rest_interfaces_stay_put(three_layer_rest):
    case, _, probes, _ = three_layer_rest
    spacing = case.resolution.spacing_m
    names = [p.name for p in case.probes if getattr(p, "interface", "free_surface") != "free_surface"]
    drift = {name: float(np.nanmax(np.abs(probes[name]))) for name in names}
    assert all(np.isfinite(probes[name]).all() for name in names)
    assert max(drift.values()) < spacing, f"largest interface excursion (m) per probe: {drift}"


def test_three_layer_rest_phases_do_not_mix(three_layer_rest):
    from slosh.run.diagnostics import layer_bands, wrong_side

    case, record, _, snapshots = three_layer_rest
    phases = record["phases"]
    bands = layer_bands(case, phases)
    fluid_count = record["particles"]["by_kind"]["fluid"]
    worst = max(
        sum(wrong_side(np.column_stack([f["x_m"], f["y_m"]]), np.array(f["kind"]), np.array(f["phase"]), bands))
        for f in snapshots
    )
    final = sum(record["wrong_side"].values())
    assert max(worst, final) < 0.005 * fluid_count, (
        f"{max(worst, final)} of {fluid_count} particles on the wrong side; at the end {record['wrong_side']}"
    )
