"""ParaView output: `slosh vtk DIR` and `slosh run --vtk` write a .pvd series of .vtu particle files that
hold the snapshots' values and the phase names, and series of the fluid and of the walls apart; a
killed run keeps a series of the frames written so far."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import MINIMAL_CASE, run_slosh
from slosh.run.output import write_snapshot
from slosh.run.paraview import ParticleSeries
from slosh.scene.motion import TankPose

CASE = MINIMAL_CASE.replace("time: {end_s: 0.05}", "time: {end_s: 0.06, snapshot_interval_s: 0.02}")


@pytest.fixture(scope="module")
def vtk_run(tmp_path_factory) -> Path:
    tmp_path = tmp_path_factory.mktemp("vtk")
    (tmp_path / "case.yaml").write_text(CASE)
    result = run_slosh("run", "case.yaml", "--out", "out", "--vtk", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    return tmp_path / "out"


def series(vtk_dir: Path, name: str = "particles") -> list[tuple[float, Path]]:
    """(time, .vtu file) of each frame listed in `<name>.pvd`, in order."""
    root = ET.parse(vtk_dir / f"{name}.pvd").getroot()
    assert root.get("type") == "Collection"
    return [(float(d.get("timestep")), vtk_dir / d.get("file")) for d in root.iter("DataSet")]


def check_frame(vtu: Path, snapshot: Path, kinds: tuple[int, ...] = (0, 1, 2)) -> None:
    """The .vtu holds the snapshot's particles of these kinds, their values, and the phase names."""
    table = pq.read_table(snapshot)
    frame = table.filter(np.isin(table.column("kind").to_numpy(), kinds)).to_pydict()
    mesh = meshio.read(vtu)
    assert mesh.field_data == {"phase:water": [[0]]}
    n = len(frame["t_s"])
    assert mesh.points.shape == (n, 3)
    assert np.array_equal(mesh.points[:, 0], frame["x_m"]) and np.array_equal(mesh.points[:, 1], frame["y_m"])
    assert np.all(mesh.points[:, 2] == 0)
    data = {name: np.asarray(values).reshape(n, -1) for name, values in mesh.point_data.items()}
    assert set(data) == {"phase", "pressure", "velocity", "kind", "particle_id", "free_surface"}
    assert np.array_equal(data["pressure"][:, 0], frame["p_pa"])
    assert np.array_equal(data["velocity"], np.column_stack([frame["u_m_s"], frame["v_m_s"], np.zeros(n)]))
    for name in ("phase", "kind", "particle_id", "free_surface"):
        assert np.array_equal(data[name][:, 0], frame[name]), name


def test_run_with_vtk_writes_every_frame(vtk_run):
    snapshots = sorted((vtk_run / "snapshots").glob("*.parquet"))
    frames = series(vtk_run / "vtk")
    assert [vtu.name for _, vtu in frames] == [f"{k:06d}.vtu" for k in range(4)]
    assert [t for t, _ in frames] == pytest.approx([0.0, 0.02, 0.04, 0.06], abs=1e-12)
    for (_, vtu), snapshot in zip(frames, snapshots, strict=True):
        check_frame(vtu, snapshot)
    # The free-surface flag marks the fluid's top row (20 particles across the 0.2 m tank), no fluid below it.
    last = pq.read_table(snapshots[-1]).to_pydict()
    fluid = np.array(last["kind"]) == 0
    flagged = fluid & (np.array(last["free_surface"]) == 1)
    y = np.array(last["y_m"])
    assert flagged.sum() == 20 and np.all(y[flagged] > y[fluid].max() - 0.005)


def test_the_fluid_and_the_walls_have_series_of_their_own(vtk_run):
    snapshots = sorted((vtk_run / "snapshots").glob("*.parquet"))
    for name, kinds in (("fluid", (0,)), ("walls", (1, 2))):
        frames = series(vtk_run / "vtk", name)
        assert [vtu.relative_to(vtk_run / "vtk").as_posix() for _, vtu in frames] == [
            f"{name}/{k:06d}.vtu" for k in range(4)
        ]
        assert [t for t, _ in frames] == [t for t, _ in series(vtk_run / "vtk")]
        for (_, vtu), snapshot in zip(frames, snapshots, strict=True):
            check_frame(vtu, snapshot, kinds)


def test_vtk_command_converts_a_run(vtk_run):
    written = {name: (vtk_run / "vtk" / f"{name}.pvd").read_text() for name in ("particles", "fluid", "walls")}
    result = run_slosh("vtk", str(vtk_run), cwd=vtk_run.parent)
    assert result.returncode == 0, result.stderr
    assert {name: (vtk_run / "vtk" / f"{name}.pvd").read_text() for name in written} == written
    frames = [f"{k:06d}.vtu" for k in range(4)]
    assert sorted(p.name for p in (vtk_run / "vtk").iterdir()) == [
        *frames, "fluid", "fluid.pvd", "particles.pvd", "walls", "walls.pvd",
    ]  # fmt: skip
    for part in ("fluid", "walls"):
        assert sorted(p.name for p in (vtk_run / "vtk" / part).iterdir()) == frames


def test_phase_names_are_field_data_whatever_their_characters(tmp_path):
    (tmp_path / "snapshots").mkdir()
    # Eight particles, three of them fluid: meshio 5.3 maps raw appended offsets back by searching for
    # each, which mixes arrays up at some sizes (four particles, or two of fluid); VTK's readers take
    # the offsets as written.
    n = 8
    fields = {
        "particle_id": np.arange(n), "position": np.random.rand(n, 2), "velocity": np.random.rand(n, 2),
        "pressure": np.random.rand(n), "phase": np.array([0, 1, 1, 0, 0, 0, 0, 0]),
        "kind": np.array([0, 0, 0, 1, 2, 1, 2, 1]), "free_surface": np.zeros(n),
    }  # fmt: skip
    snapshot = write_snapshot(tmp_path, 0, 0.0, fields, TankPose(0.0, 0.0, 0.0, (0.0, 0.0)))
    phases = ["water", 'oil "light" & <cheap>']
    vtu = ParticleSeries(tmp_path / "vtk", phases).add(snapshot)
    assert meshio.read(vtu).field_data == {"phase:water": [[0]], 'phase:oil "light" & <cheap>': [[1]]}
    check = meshio.read(tmp_path / "vtk" / "fluid" / "000000.vtu")
    assert check.points.shape == (3, 3) and list(check.point_data["phase"].ravel()) == [0, 1, 1]


def test_a_killed_run_keeps_its_series(killed_run):
    snapshots = {p.stem: p for p in (killed_run / "snapshots").glob("*.parquet")}
    frames = series(killed_run / "vtk")
    assert len(frames) >= 3 and {vtu.stem for _, vtu in frames} <= set(snapshots)
    for _, vtu in frames:
        check_frame(vtu, snapshots[vtu.stem])
    result = run_slosh("vtk", str(killed_run), cwd=killed_run.parent)
    assert result.returncode == 0, result.stderr
    assert [vtu.stem for _, vtu in series(killed_run / "vtk")] == sorted(snapshots)
