"""Multiphase scenes: phase table, layer boundaries, interface probes, `auto` decisions, wrong-side counts."""

from __future__ import annotations

import json
import math

import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import CASES, run_slosh
from hypothesis import given
from hypothesis import strategies as st
from slosh import _core, load_case
from slosh.case import ElevationProbe
from slosh.kinds import FLUID
from slosh.run.diagnostics import layer_bands, wrong_side
from slosh.run.probes import ProbeSet, interface_height, interface_heights
from slosh.scene import build_scene, core_params

# The installed core's parameters and defaults.
MULTIPHASE_CORE = _core.default_params()
G = 9.81

# The seed paper's three-layer stack (section 2.2): L = 1 m, 0.2 m per layer.
PAPER_STACK = """\
name: paper stack
tank: {length_m: 1.0, height_m: 1.0}
layers:
  - {fluid: dichloromethane, depth_m: 0.2}
  - {fluid: water, depth_m: 0.2}
  - {fluid: cyclohexane, depth_m: 0.2}
resolution: {spacing_m: 0.01}
time: {end_s: 1.0}
probes:
  - {name: CW, kind: elevation, x_m: 0.5, interface: cyclohexane/water}
  - {name: WD, kind: elevation, x_m: 0.5, interface: water/dichloromethane}
"""


def lattice(nx: int, ny: int, s: float, y0: float = 0.0) -> np.ndarray:
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    return np.column_stack([(i.ravel() + 0.5) * s, (j.ravel() + 0.5) * s + y0])


def stack(rows: list[int], s: float, nx: int = 10, shift: float = 0.0):
    """A lattice of layers `rows[k]` particles deep, phase k from the bottom, all raised by `shift`."""
    position = lattice(nx, sum(rows), s, y0=shift)
    bounds = np.cumsum(rows) * s + shift
    phase = np.searchsorted(bounds, position[:, 1]).astype(np.uint32)
    return position, np.full(len(position), FLUID, dtype=np.uint8), phase


def test_three_layer_scene_has_phases_counts_and_boundaries(write_case):
    case = load_case(write_case(PAPER_STACK))
    scene = build_scene(case, _core.default_params())
    assert scene.phases == ["dichloromethane", "water", "cyclohexane"]
    assert [p["density_kg_m3"] for p in scene.phase_table] == [1300.0, 1000.0, 780.0]
    assert [p["viscosity_pa_s"] for p in scene.phase_table] == [3.9e-4, 1.0e-3, 1.014e-3]
    assert [r[4] for r in scene.regions] == [0, 1, 2]
    assert np.array([r[:4] for r in scene.regions]) == pytest.approx(
        np.array([[0.0, 1.0, 0.0, 0.2], [0.0, 1.0, 0.2, 0.4], [0.0, 1.0, 0.4, 0.6]])
    )
    tank = _core.build_tank(1.0, 1.0, 0.01, scene.wall_layers, scene.regions, scene.baffles)
    fluid = tank["kind"] == FLUID
    y, phase = tank["position"][fluid, 1], tank["phase"][fluid]
    assert np.bincount(phase).tolist() == [2000, 2000, 2000]  # 100 columns x 20 rows each
    for k, (bottom, top) in enumerate([(0.0, 0.2), (0.2, 0.4), (0.4, 0.6)]):
        assert y[phase == k].min() == pytest.approx(bottom + 0.005) and y[phase == k].max() == pytest.approx(
            top - 0.005
        )


def test_blocks_of_other_fluids_extend_the_phase_table(write_case):
    text = PAPER_STACK.replace(
        "resolution:",
        "blocks:\n  - {fluid: diesel, x_m: [0.0, 0.1], y_m: [0.6, 0.7]}\n  - {fluid: water, x_m: [0.8, 0.9], y_m: [0.0, 0.1]}\nresolution:",
    )
    scene = build_scene(load_case(write_case(text)), MULTIPHASE_CORE)
    assert scene.phases == ["dichloromethane", "water", "cyclohexane", "diesel"]
    flat = ((0.0, 0.0), (0.0, 0.0))
    assert scene.regions[3:] == [(0.0, 0.1, 0.6, 0.7, 3, *flat), (0.8, 0.9, 0.0, 0.1, 1, *flat)]
    # Blocks move, so every pair of phases may meet, each named lighter/heavier like a layer interface.
    names = [i["interface"] for i in scene.models["surface_tension"]["interfaces"]]
    assert names == [
        "water/dichloromethane", "cyclohexane/dichloromethane", "diesel/dichloromethane",
        "cyclohexane/water", "diesel/water", "cyclohexane/diesel",
    ]  # fmt: skip
    assert len(scene.params["interfacial_tension_n_m"]) == 4


def test_a_drop_above_a_pool_gets_density_smoothing_before_it_lands(write_case):
    # A heavy block released over water touches nothing at the start; under the per-step scheme
    # `auto` must still smooth the density jump it will make when it lands.
    text = """\
name: drop over a pool
physics: {stabilisation: per_step}
tank: {length_m: 0.4, height_m: 0.5}
layers:
  - {fluid: water, depth_m: 0.15}
blocks:
  - {fluid: dichloromethane, x_m: [0.16, 0.24], y_m: [0.25, 0.33]}
resolution: {spacing_m: 0.01}
time: {end_s: 1.0}
"""
    scene = build_scene(load_case(write_case(text)), MULTIPHASE_CORE)
    assert "water/dichloromethane" in [i["interface"] for i in scene.models["surface_tension"]["interfaces"]]
    assert scene.models["density_smoothing"]["enabled"] and scene.params["density_smoothing"] is True


@given(
    lower_rows=st.integers(2, 30), upper_rows=st.integers(2, 30), s=st.floats(1e-3, 0.05),
    shift=st.floats(0.0, 0.999), x_cell=st.integers(0, 9),
)  # fmt: skip
def test_interface_height_of_a_still_stack_is_exact(lower_rows, upper_rows, s, shift, x_cell):
    position, kind, phase = stack([lower_rows, upper_rows], s, shift=shift * s)
    h = interface_height(position, kind, phase, 1, 0, (x_cell + 0.5) * s, s, near_m=0.0)
    assert h == pytest.approx((lower_rows + shift) * s, rel=1e-9)


def test_interface_of_the_middle_layer_ignores_the_other_phases():
    s = 0.01
    position, kind, phase = stack([20, 20, 20], s)
    assert interface_height(position, kind, phase, 2, 1, 0.05, s, near_m=0.0) == pytest.approx(0.4)
    assert interface_height(position, kind, phase, 1, 0, 0.05, s, near_m=0.0) == pytest.approx(0.2)


def test_interface_nearest_the_rest_level_ignores_strays():
    s = 0.01
    position, kind, phase = stack([20, 10, 20, 10], s)  # phases 0/1/0/1 bottom up: oil over water twice
    phase = np.where(phase >= 2, phase - 2, phase)
    strays = np.array([[0.05, 0.105], [0.055, 0.255], [0.05, 0.455], [0.055, 0.575]])  # one of each, in the other
    position = np.vstack([position, strays])
    phase = np.concatenate([phase, [1, 0, 1, 0]]).astype(np.uint32)
    kind = np.full(len(position), FLUID, dtype=np.uint8)
    assert interface_height(position, kind, phase, 1, 0, 0.05, s, near_m=0.0) == pytest.approx(0.2)
    assert interface_height(position, kind, phase, 1, 0, 0.05, s, near_m=0.45) == pytest.approx(0.5)
    assert interface_heights(position[phase == 0, 1], position[phase == 1, 1], s) == pytest.approx([0.2, 0.5])


def test_interface_of_a_strip_with_one_phase_or_none():
    s = 0.01
    y = (np.arange(15) + 0.5) * s
    assert interface_heights(y, y[:0], s) == pytest.approx([0.15])  # only the lower phase: its top
    assert interface_heights(y[:0], y + 0.3, s) == pytest.approx([0.3])  # only the upper: its bottom
    assert math.isnan(interface_heights(y[:0], y[:0], s)[0])
    assert math.isnan(interface_heights(y + 0.3, y, s)[0])  # the "lower" phase on top: no such interface


def test_probe_set_reports_interface_elevation_from_rest():
    s = 0.01
    position, kind, phase = stack([20, 20, 20], s)
    probes = [ElevationProbe(name="CW", kind="elevation", x_m=0.05, interface="cyclohexane/water")]
    phases = ["dichloromethane", "water", "cyclohexane"]
    probe_set = ProbeSet(probes, s, position, kind, phase, phases)
    assert probe_set.columns[0].description["rest_height_m"] == pytest.approx(0.4)
    assert "nearest the rest height" in probe_set.columns[0].description["method"]
    sunk = np.where((phase == 1) & (position[:, 1] > 0.39), 2, phase)  # the top row of water becomes oil
    assert probe_set.sample(position, kind, np.zeros(len(kind)), sunk) == pytest.approx([-s])
    with pytest.raises(ValueError, match="cyclohexane/water"):
        ProbeSet(probes, s, position, kind, phase, ["water"])


def test_auto_decisions_for_the_paper_stack(write_case):
    params, models = core_params(load_case(write_case(PAPER_STACK)), MULTIPHASE_CORE)
    smoothing, tension = models["density_smoothing"], models["surface_tension"]
    assert not smoothing["enabled"] and params["density_smoothing"] is False
    assert "pair PPE" in smoothing["why"]
    per_step_case = load_case(write_case(PAPER_STACK), ["physics.stabilisation=per_step"])
    per_step, per_step_models = core_params(per_step_case, MULTIPHASE_CORE)
    smoothing = per_step_models["density_smoothing"]
    assert smoothing["enabled"] and per_step["density_smoothing"] is True
    assert "density ratio 1.3)" in smoothing["why"] and "density ratio 1.282)" in smoothing["why"]
    assert not tension["enabled"] and params["surface_tension"] is False
    bonds = {i["interface"]: i["bond_number"] for i in tension["interfaces"]}
    # Bo = delta_rho g L^2 / sigma, sigma by Antonov's rule |sigma_a - sigma_b| from the library.
    assert bonds["water/dichloromethane"] == pytest.approx(300 * G / (0.0727 - 0.0278), rel=1e-12)  # 65546
    assert bonds["cyclohexane/water"] == pytest.approx(220 * G / (0.0727 - 0.0247), rel=1e-12)  # 44963
    assert "Bo = 6.55e+04" in tension["why"] and "Bo = 4.5e+04" in tension["why"]
    assert np.array(params["interfacial_tension_n_m"]) == pytest.approx(
        np.array([[0.0, 0.0449, 0.0031], [0.0449, 0.0, 0.048], [0.0031, 0.048, 0.0]]), rel=1e-9
    )
    assert params["free_surface_tension_n_m"] == [0.0, 0.0, 0.0]
    assert models["collision"]["enabled"] and models["viscosity_mean"]["setting"] == "harmonic"


def test_case_tension_small_tanks_and_free_surface_tension(write_case):
    case = load_case(write_case(PAPER_STACK + "interfacial_tension_n_m: {water/cyclohexane: 0.05}\n"))
    _, models = core_params(case, MULTIPHASE_CORE)
    cw = next(i for i in models["surface_tension"]["interfaces"] if i["interface"] == "cyclohexane/water")
    assert cw["sigma_n_m"] == 0.05 and cw["bond_number"] == pytest.approx(220 * G / 0.05)
    assert "in the case" in cw["sigma_source"]

    small = ["tank.length_m=0.02", "tank.height_m=0.03", "resolution.spacing_m=0.001", "probes=[]"]
    small += [f"layers.{k}.depth_m=0.005" for k in range(3)]
    params, models = core_params(load_case(write_case(PAPER_STACK), small), MULTIPHASE_CORE)
    assert models["surface_tension"]["enabled"] and params["surface_tension"] is True  # Bo = 18 at CW
    assert min(i["bond_number"] for i in models["surface_tension"]["interfaces"]) == pytest.approx(
        220 * G * 0.02**2 / 0.048
    )

    params, models = core_params(
        load_case(write_case(PAPER_STACK), ["physics.free_surface_tension=on"]), MULTIPHASE_CORE
    )
    assert models["surface_tension"]["enabled"] and "free_surface_tension" in models["surface_tension"]["why"]
    assert params["free_surface_tension_n_m"] == [0.0278, 0.0727, 0.0247]


def test_one_phase_turns_the_multiphase_models_off(write_case):
    params, models = core_params(
        load_case(write_case(PAPER_STACK), ["layers=[{fluid: water, depth_m: 0.3}]", "probes=[]"]), MULTIPHASE_CORE
    )
    assert not models["density_smoothing"]["enabled"] and "one phase" in models["density_smoothing"]["why"]
    assert not models["surface_tension"]["enabled"] and params["density_smoothing"] is False
    assert params["interfacial_tension_n_m"] == [[0.0]]


def test_model_parameters_reach_the_core(write_case):
    overrides = ["physics.surface_tension=on", "physics.surface_tension_radius=4.5", "physics.viscosity_mean=arithmetic",
                 "physics.density_smoothing=off"]  # fmt: skip
    scene = build_scene(load_case(write_case(PAPER_STACK), overrides), MULTIPHASE_CORE)
    assert scene.params["surface_tension"] is True and scene.params["surface_tension_radius"] == 4.5
    assert scene.params["viscosity_mean"] == "arithmetic" and scene.params["density_smoothing"] is False
    assert scene.wall_layers == 5  # ceil(4.5): the colour function's smoothing reaches into the walls


INTERFACE_ERRORS = [
    ("cyclohexane/oil", "probes.0.interface", "unknown fluid 'oil'"),
    ("cyclohexane/dichloromethane", "probes.0.interface", "not adjacent in the layer stack"),
    ("water/cyclohexane", "probes.0.interface", "names the lower fluid first"),
    ("cyclohexane/diesel", "probes.0.interface", "fluid 'diesel' is not in the tank"),
    ("water", "probes.0.interface", "must name two different fluids"),
]


@pytest.mark.parametrize(("pair", "path", "reason"), INTERFACE_ERRORS, ids=[e[2] for e in INTERFACE_ERRORS])
def test_bad_interface_probe_exits_2_naming_the_field(write_case, tmp_path, pair, path, reason):
    case = write_case(PAPER_STACK)
    result = run_slosh("run", str(case), "--set", f"probes.0.interface={pair}", cwd=tmp_path)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr.startswith(f"error: {case}: {path}: ") and reason in result.stderr, result.stderr


def test_bad_tension_pairs_exit_2(write_case, tmp_path):
    case = write_case(PAPER_STACK + "interfacial_tension_n_m: {water/cyclohexane: 0.05, cyclohexane/water: 0.04}\n")
    result = run_slosh("check", str(case), cwd=tmp_path)
    assert result.returncode == 2 and "interfacial_tension_n_m.cyclohexane/water: the pair" in result.stderr
    result = run_slosh("check", str(write_case(PAPER_STACK)), "--set", "physics.free_surface_tension=on",
                       "--set", "physics.surface_tension=off", cwd=tmp_path)  # fmt: skip
    assert result.returncode == 2 and "physics: free_surface_tension on needs surface_tension" in result.stderr


def test_wrong_side_counts_particles_past_their_interfaces(write_case):
    case = load_case(write_case(PAPER_STACK))
    s = 0.01
    bands = layer_bands(case, ["dichloromethane", "water", "cyclohexane"])
    assert np.array(bands) == pytest.approx(np.array([[(-math.inf, 0.22)], [(0.18, 0.42)], [(0.38, math.inf)]]))
    position, kind, phase = stack([20, 20, 20], s)
    assert wrong_side(position, kind, phase, bands) == [0, 0, 0]
    moved = position.copy()
    water = np.flatnonzero(phase == 1)
    moved[water[:3], 1] = [0.1799, 0.1801, 0.4201]  # two past an interface by more than 2 spacings, one not
    moved[np.flatnonzero(phase == 2)[0], 1] = 0.9  # a splash of the top layer counts for nothing
    moved[np.flatnonzero(phase == 0)[0], 1] = 0.2201
    assert wrong_side(moved, kind, phase, bands) == [1, 2, 0]
    assert (
        layer_bands(load_case(write_case(PAPER_STACK), ["blocks=[{fluid: water, x_m: [0, 0.1], y_m: [0.7, 0.8]}]"]), [])
        is None
    )


def test_interface_survives_a_mixed_bin_at_the_transition():
    s = 0.01
    position, kind, phase = stack([20, 20], s, nx=1)  # one column: one particle per bin
    ruffled = phase.copy()
    ruffled[[19, 20]] = [1, 0]  # the two particles either side of the interface at 0.2 m swapped
    heights = interface_heights(position[ruffled == 0, 1], position[ruffled == 1, 1], s)
    assert heights == pytest.approx([0.19, 0.21])  # the swap blurs it by a spacing either way, but keeps it
    assert abs(interface_height(position, kind, ruffled, 1, 0, 0.005, s, near_m=0.2) - 0.2) == pytest.approx(s)


def test_three_layer_run_records_phases_models_and_interfaces(tmp_path):
    result = run_slosh("run", str(CASES / "three_layer_rest.yaml"), "--out", "out", "--end-time", "0.02", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    record = json.loads((tmp_path / "out" / "run.json").read_text())
    assert record["phases"] == ["dichloromethane", "water", "cyclohexane"]
    assert record["particles"]["by_phase"] == {"dichloromethane": 400, "water": 400, "cyclohexane": 400}  # 40 x 10
    assert record["wrong_side"] == {"dichloromethane": 0, "water": 0, "cyclohexane": 0}
    assert record["models"]["density_smoothing"]["why"].startswith("auto: off: the pair PPE")
    bonds = [i["bond_number"] for i in record["models"]["surface_tension"]["interfaces"]]
    assert bonds == pytest.approx([300 * G * 0.2**2 / 0.0449, 220 * G * 0.2**2 / 0.048])  # 2622 and 1798
    probes = pq.read_table(tmp_path / "out" / "probes.parquet")
    meta = json.loads(probes.schema.metadata[b"probes"])
    assert [meta[n]["rest_height_m"] for n in ("WD_mid", "CW_mid", "WD_left", "CW_left")] == pytest.approx(
        [0.05, 0.1, 0.05, 0.1]
    )
    assert [probes.column(n)[0].as_py() for n in ("WD_mid", "CW_mid")] == [0.0, 0.0]
