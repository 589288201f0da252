"""Probes read exact heights, pressures and front positions on synthetic particle fields."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from slosh.case import ElevationProbe, FrontProbe, PressureProbe
from slosh.kinds import DUMMY_WALL, FLUID, WALL
from slosh.run.probes import ProbeSet, front_position, probe_pressure, surface_height

RHO, G = 1000.0, 9.81


def lattice(nx: int, ny: int, s: float, x0: float = 0.0, y0: float = 0.0) -> np.ndarray:
    """Points ((i + 1/2) s + x0, (j + 1/2) s + y0) of an nx x ny block."""
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    return np.column_stack([(i.ravel() + 0.5) * s + x0, (j.ravel() + 0.5) * s + y0])


def still_tank(nx: int, depth_cells: int, s: float, wall_layers: int = 3):
    """A rectangle of fluid (hydrostatic pressure) on a floor of wall particles."""
    fluid = lattice(nx, depth_cells, s)
    floor = lattice(nx, wall_layers, s, y0=-wall_layers * s)
    position = np.vstack([fluid, floor])
    kind = np.concatenate([np.full(len(fluid), FLUID), np.where(floor[:, 1] > -s, WALL, DUMMY_WALL)]).astype(np.uint8)
    pressure = RHO * G * (depth_cells * s - position[:, 1])
    return position, kind, pressure


@given(depth_cells=st.integers(1, 60), s=st.floats(1e-3, 0.05), x_cell=st.integers(0, 19))
def test_surface_height_of_a_still_layer_is_exact(depth_cells, s, x_cell):
    position, kind, _ = still_tank(20, depth_cells, s)
    x = (x_cell + 0.5) * s
    assert surface_height(position, kind, x, s, near_m=0.0) == pytest.approx(depth_cells * s, rel=1e-12)


def test_surface_nearest_the_rest_level_ignores_splashes_and_holes():
    s = 0.01
    position, kind, _ = still_tank(10, 30, s)
    keep = ~((np.abs(position[:, 1] - 0.155) < 1e-9) & (kind == FLUID))  # one missing row inside the fluid
    drops = np.array([[0.05, 0.405], [0.055, 0.415], [0.05, 0.6]])  # a splash above the surface
    position = np.vstack([position[keep], drops])
    kind = np.concatenate([kind[keep], np.full(len(drops), FLUID)]).astype(np.uint8)
    assert surface_height(position, kind, 0.05, s, near_m=0.3) == pytest.approx(0.3)
    # The splash: its particles at x = 0.05 and 0.055, the line between them read at x = 0.05.
    assert surface_height(position, kind, 0.05, s, near_m=0.38) == pytest.approx(0.41)


@pytest.mark.parametrize("tilt", [0.001, -0.001])
def test_a_wall_probe_reads_a_trough_as_deep_as_a_crest_is_high(tilt):
    # The surface tilted near the left wall, each column's top row raised by tilt times its
    # distance from the tank's middle column: the probe at 0.8 spacing from the wall reads the
    # line through the two columns beside it, whichever way the surface leans.
    s, depth = 0.0125, 20
    position, kind, _ = still_tank(8, depth, s)
    top = (kind == FLUID) & (np.abs(position[:, 1] - (depth - 0.5) * s) < 1e-9)
    position[top, 1] += tilt * (4 - position[top, 0] / s)
    x_m = 0.01
    expected = depth * s + tilt * (4 - x_m / s)
    assert surface_height(position, kind, x_m, s, near_m=depth * s) == pytest.approx(expected, abs=1e-12)


def test_dry_strip_reads_the_floor():
    s = 0.01
    position, kind, _ = still_tank(10, 5, s)
    assert surface_height(position, kind, 0.5, s, near_m=0.0) == 0.0


@pytest.mark.parametrize("y", [0.02, 0.1, 0.15])
def test_pressure_of_a_hydrostatic_field_is_exact(y):
    s = 0.01
    position, kind, pressure = still_tank(40, 30, s)
    expected = RHO * G * (0.3 - y)
    assert probe_pressure(position, kind, pressure, 0.2, y, 2 * s) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("jitter", [0.0, 0.2])
@pytest.mark.parametrize("interface_y", [0.1, 0.1025])
def test_pressure_about_an_interface_follows_the_phase_at_the_probe(jitter, interface_y):
    # A heavy layer (1300 kg/m^3) under water at rest: p(y) has a kink at the interface, which a
    # weighted mean across it reads high by (1300 - 1000) g <|y - y_i|> / 2 (+1.0% at y_i here).
    # The fit of the phase at the probe reads the field exactly at the interface and wherever the
    # nearest particle is of the phase the point is in.
    s, heavy, top = 0.01, 1300.0, 0.2
    position = lattice(40, 20, s)
    position += np.random.default_rng(3).uniform(-jitter, jitter, position.shape) * s
    phase = (position[:, 1] < interface_y).astype(np.uint32)
    kind = np.full(len(position), FLUID, dtype=np.uint8)

    def exact(y):
        return RHO * G * (top - np.maximum(y, interface_y)) + heavy * G * np.maximum(interface_y - y, 0.0)

    pressure = exact(position[:, 1])
    for y in (interface_y, interface_y - 0.012, interface_y + 0.012):
        assert probe_pressure(position, kind, pressure, 0.2, y, 2 * s, phase) == pytest.approx(exact(y), rel=1e-12)


def test_pressure_of_a_lone_row_is_its_weighted_mean():
    # One row of fluid gives no gradient across it: the probe below it reads the row's weighted
    # mean, not a fit extrapolated off the row.
    s = 0.01
    position = lattice(10, 1, s)
    kind = np.full(len(position), FLUID, dtype=np.uint8)
    pressure = 100.0 + 1000.0 * position[:, 0]
    r = np.hypot(position[:, 0] - 0.052, position[:, 1])
    w = np.where(r < 2 * s, 1 - r / (2 * s), 0.0)
    assert probe_pressure(position, kind, pressure, 0.052, 0.0, 2 * s) == pytest.approx(
        w @ pressure / w.sum(), rel=1e-12
    )


def test_pressure_uses_walls_but_not_dummy_walls_and_is_nan_far_away():
    s = 0.01
    position, kind, pressure = still_tank(40, 30, s)
    pressure = np.where(kind == DUMMY_WALL, 1e9, pressure)
    near_floor = probe_pressure(position, kind, pressure, 0.2, 0.0, 2 * s)
    assert near_floor == pytest.approx(RHO * G * 0.3, rel=0.01)
    assert math.isnan(probe_pressure(position, kind, pressure, 0.2, 0.9, 2 * s))


def test_front_is_the_leading_edge_on_the_floor():
    s = 0.0073
    column = lattice(20, 40, s)
    position = np.vstack([column, [[0.4, 0.2]]])  # a drop in the air is not the front
    kind = np.full(len(position), FLUID, dtype=np.uint8)
    assert front_position(position, kind, s) == pytest.approx(20 * s)
    assert math.isnan(front_position(position[:0], kind[:0], s))
    # A lone particle ahead on the floor is spray; a second one beside it makes a tongue of the surge.
    spray = np.vstack([position, [[20 * s + 2 * s, s / 2]]])
    assert front_position(spray, np.full(len(spray), FLUID, dtype=np.uint8), s) == pytest.approx(20 * s)
    tongue = np.vstack([column, [[19.5 * s + 1.2 * s, s / 2], [19.5 * s + 2.4 * s, s / 2]]])
    assert front_position(tongue, np.full(len(tongue), FLUID, dtype=np.uint8), s) == pytest.approx(19.5 * s + 2.9 * s)


def test_probe_set_reports_elevation_from_rest_and_describes_columns():
    s = 0.01
    position, kind, pressure = still_tank(40, 30, s)
    probes = [
        ElevationProbe(name="FS", kind="elevation", x_m=0.2),
        PressureProbe(name="P", kind="pressure", x_m=0.2, y_m=0.02),
        FrontProbe(name="front", kind="front"),
    ]
    probe_set = ProbeSet(probes, s, position, kind)
    raised = position.copy()
    raised[kind == FLUID, 1] += 0.004  # the whole layer lifted by 4 mm
    assert probe_set.sample(position, kind, pressure) == pytest.approx([0.0, RHO * G * 0.28, 0.4])
    assert probe_set.sample(raised, kind, pressure)[0] == pytest.approx(0.004)
    columns = probe_set.columns
    assert [(c.name, c.unit) for c in columns] == [("FS", "m"), ("P", "Pa"), ("front", "m")]
    assert columns[0].description["rest_height_m"] == pytest.approx(0.3)
    assert columns[1].description["radius_m"] == 2 * s


def test_max_and_mean_are_taken_over_the_observed_steps_and_start_afresh_at_each_sample():
    s = 0.01
    position, kind, pressure = still_tank(40, 30, s)
    probes = [
        PressureProbe(name="P_max", kind="pressure", x_m=0.2, y_m=0.02, statistic="max"),
        PressureProbe(name="P_mean", kind="pressure", x_m=0.2, y_m=0.02, statistic="mean"),
        PressureProbe(name="P", kind="pressure", x_m=0.2, y_m=0.02),
    ]
    probe_set = ProbeSet(probes, s, position, kind)
    assert probe_set.observes_every_step
    at_rest = RHO * G * 0.28
    # Before any step: the state's own reading.
    assert probe_set.sample(position, kind, pressure) == pytest.approx([at_rest] * 3)
    for scale in (1.0, 3.0, 2.0):  # three steps, the probe point's pressure 1, 3 and 2 times at rest
        probe_set.observe(position, kind, scale * pressure, np.zeros(len(kind), dtype=np.uint32))
    assert probe_set.sample(position, kind, 2.0 * pressure) == pytest.approx([3 * at_rest, 2 * at_rest, 2 * at_rest])
    probe_set.observe(position, kind, 0.5 * pressure, np.zeros(len(kind), dtype=np.uint32))
    assert probe_set.sample(position, kind, 0.5 * pressure) == pytest.approx([0.5 * at_rest] * 3)


def test_before_any_pressure_solve_every_pressure_probe_reads_nan_and_the_others_read_as_ever():
    s = 0.01
    position, kind, pressure = still_tank(40, 30, s)
    floor = np.flatnonzero(kind == WALL)
    faces = (floor.astype(np.uint64), np.tile([0.0, 1.0], (floor.size, 1)))
    probes = [
        ElevationProbe(name="FS", kind="elevation", x_m=0.2),
        PressureProbe(name="P", kind="pressure", x_m=0.2, y_m=0.02),
        PressureProbe(name="P_max", kind="pressure", x_m=0.2, y_m=0.02, statistic="max"),
        PressureProbe(name="S", kind="pressure", x_m=0.2, y_m=0.0, size_m=0.04),
        FrontProbe(name="front", kind="front"),
    ]
    probe_set = ProbeSet(probes, s, position, kind, faces=faces)
    fs, *pressures, front = probe_set.sample(position, kind, None)
    assert fs == pytest.approx(0.0) and front == pytest.approx(0.4)
    assert len(pressures) == 3 and all(math.isnan(p) for p in pressures)  # NaN, not None (null: not due)
    # Once solved, each reads its pressure again (the max over no observed step: the state's own).
    # The sensor averages the floor's first layer, whose centres lie half a spacing below the floor.
    solved = [RHO * G * 0.28, RHO * G * 0.28, RHO * G * (0.3 + s / 2)]
    assert probe_set.sample(position, kind, pressure)[1:4] == pytest.approx(solved)


def test_a_sensor_averages_the_wall_particles_whose_faces_it_covers():
    s = 0.01
    position, kind, pressure = still_tank(40, 30, s)
    floor = np.flatnonzero(kind == WALL)  # the floor's first layer: each has a face up, centre y = 0
    faces = (floor.astype(np.uint64), np.tile([0.0, 1.0], (floor.size, 1)))
    pressure = pressure + 100.0 * position[:, 0]  # a gradient along the floor
    sensor = PressureProbe(name="S", kind="pressure", x_m=0.2, y_m=0.0, size_m=0.04)
    probe_set = ProbeSet([sensor], s, position, kind, faces=faces)
    under = floor[np.abs(position[floor, 0] - 0.2) <= 0.02]
    assert under.size == 4  # faces centred at x = 0.185, 0.195, 0.205, 0.215
    assert probe_set.sample(position, kind, pressure) == [pytest.approx(pressure[under].mean(), rel=1e-12)]
    assert probe_set.columns[0].description["radius_m"] is None
