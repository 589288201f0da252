"""An initial standing wave on a layer's top: validation, the particles it builds, probes from the flat rest."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import run_slosh
from slosh import CaseError, _core, load_case
from slosh.kinds import FLUID
from slosh.run.diagnostics import layer_bands, wrong_side
from slosh.run.probes import ProbeSet
from slosh.scene import build_scene

pytestmark = pytest.mark.slow

S = 0.01  # spacing, m
L = 0.4  # tank length, m
WATER_TOP, DIESEL_TOP = 0.1, 0.16  # flat heights of the interface and the free surface, m


def two_layers(water_mode: int = 3, water_a: float = 0.025, diesel_a: float = -0.02) -> str:
    """Water under diesel, each with a wave on its top (the interface, the free surface)."""
    return f"""\
name: waved layers
tank: {{length_m: {L}, height_m: 0.25}}
layers:
  - {{fluid: water, depth_m: {WATER_TOP}, wave: {{mode: {water_mode}, amplitude_m: {water_a}}}}}
  - {{fluid: diesel, depth_m: {DIESEL_TOP - WATER_TOP:g}, wave: {{mode: 1, amplitude_m: {diesel_a}}}}}
resolution: {{spacing_m: {S}}}
time: {{end_s: 0.01}}
probes:
  - {{name: DW_left, kind: elevation, x_m: 0.0, interface: diesel/water}}
  - {{name: DW_right, kind: elevation, x_m: {L}, interface: diesel/water}}
  - {{name: FS_left, kind: elevation, x_m: 0.0}}
"""


def built(case):
    scene = build_scene(case, _core.default_params())
    tank = _core.build_tank(L, case.tank.height_m, S, scene.wall_layers, scene.regions, scene.baffles)
    rest = _core.build_tank(L, case.tank.height_m, S, scene.wall_layers, scene.rest_regions, scene.baffles)
    return scene, tank, rest


def expected_column(x: float, top: float) -> int:
    """Lattice points (j + 1/2) s below the height `top` in one column."""
    return sum(1 for j in range(1000) if (j + 0.5) * S < top)


@pytest.mark.parametrize("water_mode", [1, 2, 3])
def test_waves_set_the_phase_counts_and_the_interface_shape(write_case, water_mode):
    case = load_case(write_case(two_layers(water_mode)))
    scene, tank, _ = built(case)
    fluid = tank["kind"] == FLUID
    x, y, phase = tank["position"][fluid, 0], tank["position"][fluid, 1], tank["phase"][fluid]
    columns = (np.arange(round(L / S)) + 0.5) * S
    interface = WATER_TOP + 0.025 * np.cos(water_mode * math.pi * columns / L)
    surface = DIESEL_TOP - 0.02 * np.cos(math.pi * columns / L)
    water = sum(expected_column(c, top) for c, top in zip(columns, interface, strict=True))
    total = sum(expected_column(c, top) for c, top in zip(columns, surface, strict=True))
    assert np.sum(phase == scene.phases.index("water")) == water
    assert phase.size == total
    # Each column is water below the displaced interface and diesel above it, up to the displaced surface.
    left = np.abs(x - S / 2) < 1e-9
    top_water = y[left & (phase == 0)].max() + S / 2
    assert abs(top_water - (WATER_TOP + 0.025)) < S
    assert abs(y[left].max() + S / 2 - (DIESEL_TOP - 0.02)) < S
    expected_phase = (y > WATER_TOP + 0.025 * np.cos(water_mode * math.pi * x / L)).astype(np.uint32)
    assert np.array_equal(phase, expected_phase)


def test_probes_read_the_wave_from_the_flat_rest_height(write_case):
    case = load_case(write_case(two_layers(water_mode=1)))
    scene, tank, rest = built(case)
    probes = ProbeSet(case.probes, S, rest["position"], rest["kind"], rest["phase"], scene.phases)
    rest_heights = [c.description["rest_height_m"] for c in probes.columns]
    assert rest_heights == pytest.approx([WATER_TOP, WATER_TOP, DIESEL_TOP], abs=1e-12)
    pressure = np.zeros(tank["kind"].size)
    left, right, surface = probes.sample(tank["position"], tank["kind"], pressure, tank["phase"])
    # The particles stand for the wave to within one spacing (a lattice staircase).
    assert abs(left - 0.025) < S and abs(right + 0.025) < S and abs(surface + 0.02) < S
    # No particle of the waved start is counted as mixed into the other phase.
    bands = layer_bands(case, scene.phases)
    assert wrong_side(tank["position"], tank["kind"], tank["phase"], bands) == [0, 0]


BAD_WAVES = [
    # (wave of the water layer, diesel amplitude, field path, words of the reason)
    ("{mode: 1, amplitude_m: 0.05}", -0.02, "layers.0.wave.amplitude_m", "less than half the depth of layers.0"),
    ("{mode: 1, amplitude_m: -0.03}", -0.02, "layers.0.wave.amplitude_m", "less than half the depth of layers.1"),
    ("{mode: 1, amplitude_m: 0.01}", 0.03, "layers.1.wave.amplitude_m", "less than half the depth of layers.1"),
    ("{mode: 0, amplitude_m: 0.01}", 0.0, "layers.0.wave.mode", "greater than or equal to 1"),
    ("{mode: 1.5, amplitude_m: 0.01}", 0.0, "layers.0.wave.mode", "integer"),
    ("{mode: 1, amplitude: 0.01}", 0.0, "layers.0.wave.amplitude", "unknown key"),
]


@pytest.mark.parametrize(("wave", "diesel_a", "path", "reason"), BAD_WAVES, ids=[b[2] + ":" + b[3] for b in BAD_WAVES])
@pytest.mark.parametrize("command", ["check", "run"])
def test_bad_wave_exits_2_naming_the_field(write_case, tmp_path, wave, diesel_a, path, reason, command):
    text = two_layers(diesel_a=diesel_a).replace("{mode: 3, amplitude_m: 0.025}", wave)
    case = write_case(text)
    result = run_slosh(command, str(case), cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr
    assert result.stderr.startswith(f"error: {case}: {path}: "), result.stderr
    assert reason in result.stderr


def test_wave_needs_another_fluid_above_and_room_under_the_lid(write_case):
    same = two_layers().replace("fluid: diesel", "fluid: water")
    with pytest.raises(CaseError) as err:
        load_case(write_case(same))
    assert err.value.issues[0] == ("layers.0.wave", "the layer above is also water: there is no interface to displace")
    low_lid = two_layers(diesel_a=0.029).replace("height_m: 0.25", "height_m: 0.18")
    with pytest.raises(CaseError) as err:
        load_case(write_case(low_lid))
    assert err.value.issues[0][0] == "layers.1.wave.amplitude_m" and "above the lid" in err.value.issues[0][1]
