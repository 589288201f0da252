"""ParaView files of the particles: per snapshot `NNNNNN.vtu` (every particle), `fluid/NNNNNN.vtu` and
`walls/NNNNNN.vtu` (the fluid, and the wall and dummy-wall particles, apart, so that the tank can be
hidden or drawn in its own way), each series listed with each frame's time in its `.pvd`:
`particles.pvd`, `fluid.pvd` and `walls.pvd`.

pyevtk writes them (`VtkFile`: the particles as vertex cells of an unstructured grid; `VtkGroup`:
the collection). Every `.vtu` holds, as field data, one array per phase named
`phase:<name>` whose one value is that phase's index in the `phase` point array (ParaView's
Information panel lists them). Each `.pvd` is rewritten after every frame into a temporary file
moved into place, so it always lists only complete `.vtu` files: a run killed while writing keeps
series ParaView can open.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any
from xml.sax.saxutils import escape

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq
from pyevtk.vtk import VtkFile, VtkGroup, VtkUnstructuredGrid, VtkVertex

from ..kinds import DUMMY_WALL, FLUID, WALL
from .output import VTK_DIR
from .owned import VTK_FILES, fresh_folder
from .rundir import RunDir

SERIES_FILE = "particles.pvd"
PARTS = {"fluid": (FLUID,), "walls": (WALL, DUMMY_WALL)}
"""The series of a part of the particles, in its own folder and `<name>.pvd`: name -> whether it
holds the fluid (else the wall and dummy-wall particles)."""
PHASE_NAME_PREFIX = "phase:"
"""Field data `phase:<name>` = [index]: the phase names of the `phase` point array."""

POINT_DATA = {
    "phase": "phase",
    "p_pa": "pressure",
    "kind": "kind",
    "particle_id": "particle_id",
    "free_surface": "free_surface",
}
"""Snapshot column -> ParaView point array (plus the 3-component `velocity`, m/s). A column an
older snapshot lacks (free_surface) is left out."""


class Series:
    """One `.pvd` time series of `.vtu` files, rewritten whole after each frame."""

    def __init__(self, path: Path):
        self.path = path
        self._frames: list[tuple[Path, float]] = []
        self._write()

    def add(self, vtu: Path, t_s: float) -> None:
        """List the complete file `vtu` as the frame at `t_s`."""
        self._frames.append((vtu, t_s))
        self._write()

    def _write(self) -> None:
        partial = self.path.parent / f".{self.path.stem}"  # VtkGroup adds the .pvd suffix
        group = VtkGroup(str(partial))
        for vtu, t_s in self._frames:
            group.addFile(filepath=str(vtu), sim_time=t_s)
        group.save()
        os.replace(partial.with_suffix(".pvd"), self.path)


class ParticleSeries:
    """The ParaView series in `vtk_dir`, started as empty `.pvd` files (the files of an earlier export
    there are removed, a user's own files kept). `phases` are the names the `phase` array indexes."""

    def __init__(self, vtk_dir: Path, phases: list[str]):
        self._dir = fresh_folder(vtk_dir, VTK_FILES)
        # pyevtk writes an array's name into its XML attribute as it is: escaped here, read back as the name.
        self._phase_names = {escape(f"{PHASE_NAME_PREFIX}{name}", {'"': "&quot;"}): np.array([i], dtype=np.int32)
                             for i, name in enumerate(phases)}  # fmt: skip
        self._particles = Series(vtk_dir / SERIES_FILE)
        self._parts: dict[str, Series] = {}
        for name in PARTS:
            (vtk_dir / name).mkdir(exist_ok=True)
            self._parts[name] = Series(vtk_dir / f"{name}.pvd")

    @property
    def path(self) -> Path:
        """The `.pvd` file of every particle."""
        return self._particles.path

    def add(self, snapshot: Path) -> Path:
        """Write the snapshot file `snapshot` as `<its frame number>.vtu`, and its fluid and walls apart,
        and list them in their series; returns the file of every particle."""
        table = pq.read_table(snapshot)
        t_s = float(table.column("t_s")[0].as_py())
        vtu = self._write_vtu(self._dir / snapshot.stem, table)
        for name, kinds in PARTS.items():
            part = table.filter(pc.is_in(table.column("kind"), pa.array(kinds, type=table.schema.field("kind").type)))
            self._parts[name].add(self._write_vtu(self._dir / name / snapshot.stem, part), t_s)
        self._particles.add(vtu, t_s)
        return vtu

    def _write_vtu(self, stem: Path, table: pa.Table) -> Path:
        """`<stem>.vtu` of the particles in `table`: the point arrays, and the phase names as field data.

        Written through pyevtk's `VtkFile` rather than its `pointsToVTK`, which puts field data inside
        the piece, where VTK's readers do not look for it: here it comes first in the grid, as VTK
        writes it. Every array goes into the appended block in the order of its header."""
        column = {name: np.ascontiguousarray(table.column(name).to_numpy()) for name in table.column_names}
        n = table.num_rows
        zeros = np.zeros(n)
        data = {array: column[name] for name, array in POINT_DATA.items() if name in column}
        data["velocity"] = (column["u_m_s"], column["v_m_s"], zeros)
        cells = {  # each particle a vertex cell of its own
            "connectivity": np.arange(n, dtype=np.int32),
            "offsets": np.arange(1, n + 1, dtype=np.int32),
            "types": np.full(n, VtkVertex.tid, dtype=np.uint8),
        }
        vtu = VtkFile(str(stem), VtkUnstructuredGrid)
        vtu.openGrid()
        _block(vtu, "Field", self._phase_names)
        vtu.openPiece(ncells=n, npoints=n)
        vtu.openElement("Points")
        vtu.addData("points", (column["x_m"], column["y_m"], zeros))
        vtu.closeElement("Points")
        vtu.openElement("Cells")
        for name, values in cells.items():
            vtu.addData(name, values)
        vtu.closeElement("Cells")
        _block(vtu, "Point", data, scalars="phase", vectors="velocity")
        vtu.closePiece()
        vtu.closeGrid()
        for values in [*self._phase_names.values(), (column["x_m"], column["y_m"], zeros), *cells.values(),
                       *data.values()]:  # fmt: skip
            vtu.appendData(values)
        vtu.save()
        return Path(vtu.getFileName())


def _block(vtu: VtkFile, kind: str, arrays: dict[str, Any], **attributes: str) -> None:
    """The `<kind>Data` element of `arrays`' headers (their values are appended later, in this order)."""
    vtu.openData(kind, **attributes)
    for name, values in arrays.items():
        vtu.addData(name, values)
    vtu.closeData(kind)


def convert_run(run: RunDir) -> ParticleSeries:
    """Write every snapshot of `run` into `<run>/vtk/`; returns the series."""
    series = ParticleSeries(run.path / VTK_DIR, run.record["phases"])
    for snapshot in run.snapshots:
        series.add(snapshot)
    return series
