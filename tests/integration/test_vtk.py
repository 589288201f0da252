"""ParaView output: `slosh vtk DIR` and `slosh run --vtk` write a .pvd series of .vtu particle files that
hold the snapshots' values; a killed run keeps a series of the frames written so far."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np
import pyarrow.parquet as pq
import pytest
from helpers import MINIMAL_CASE, run_slosh

CASE = MINIMAL_CASE.replace("time: {end_s: 0.05}", "time: {end_s: 0.06, snapshot_interval_s: 0.02}")


@pytest.fixture(scope="module")
def vtk_run(tmp_path_factory) -> Path:
    tmp_path = tmp_path_factory.mktemp("vtk")
    (tmp_path / "case.yaml").write_text(CASE)
    result = run_slosh("run", "case.yaml", "--out", "out", "--vtk", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    return tmp_path / "out"


def series(vtk_dir: Path) -> list[tuple[float, Path]]:
    """(time, .vtu file) of each frame listed in the .pvd, in order."""
    root = ET.parse(vtk_dir / "particles.pvd").getroot()
    assert root.get("type") == "Collection"
    return [(float(d.get("timestep")), vtk_dir / d.get("file")) for d in root.iter("DataSet")]


def check_frame(vtu: Path, snapshot: Path) -> None:
    """The .vtu holds the snapshot's particles and values."""
    frame = pq.read_table(snapshot).to_pydict()
    mesh = meshio.read(vtu)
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


def test_vtk_command_converts_a_run(vtk_run):
    written = (vtk_run / "vtk" / "particles.pvd").read_text()
    result = run_slosh("vtk", str(vtk_run), cwd=vtk_run.parent)
    assert result.returncode == 0, result.stderr
    assert (vtk_run / "vtk" / "particles.pvd").read_text() == written
    assert sorted(p.name for p in (vtk_run / "vtk").iterdir()) == [f"{k:06d}.vtu" for k in range(4)] + ["particles.pvd"]


def test_a_killed_run_keeps_its_series(killed_run):
    snapshots = {p.stem: p for p in (killed_run / "snapshots").glob("*.parquet")}
    frames = series(killed_run / "vtk")
    assert len(frames) >= 3 and {vtu.stem for _, vtu in frames} <= set(snapshots)
    for _, vtu in frames:
        check_frame(vtu, snapshots[vtu.stem])
    result = run_slosh("vtk", str(killed_run), cwd=killed_run.parent)
    assert result.returncode == 0, result.stderr
    assert [vtu.stem for _, vtu in series(killed_run / "vtk")] == sorted(snapshots)
