"""ParaView files of the particles: one `.vtu` per snapshot and a `particles.pvd` time series.

pyevtk writes both (`pointsToVTK`: the particles as vertex cells of an unstructured grid;
`VtkGroup`: the collection with each frame's time). The `.pvd` is rewritten after every
frame into a temporary file moved into place, so it always lists only complete `.vtu` files:
a run killed while writing keeps a series ParaView can open.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
from pyevtk.hl import pointsToVTK
from pyevtk.vtk import VtkGroup

from .output import VTK_DIR
from .owned import VTK_FILES, remove_owned
from .rundir import RunDir

SERIES_FILE = "particles.pvd"

POINT_DATA = {
    "phase": "phase",
    "p_pa": "pressure",
    "kind": "kind",
    "particle_id": "particle_id",
    "free_surface": "free_surface",
}
"""Snapshot column -> ParaView point array (plus the 3-component `velocity`, m/s). A column an
older snapshot lacks (free_surface) is left out."""


class ParticleSeries:
    """The ParaView series in `vtk_dir`, started as an empty `.pvd` (the files of an earlier series
    there are removed, a user's own files kept)."""

    def __init__(self, vtk_dir: Path):
        self._dir = vtk_dir
        if vtk_dir.is_dir():
            remove_owned(vtk_dir, VTK_FILES)
        vtk_dir.mkdir(parents=True, exist_ok=True)
        self._frames: list[tuple[Path, float]] = []
        self._write_series()

    @property
    def path(self) -> Path:
        """The `.pvd` file."""
        return self._dir / SERIES_FILE

    def add(self, snapshot: Path) -> Path:
        """Write the snapshot file `snapshot` as `<its frame number>.vtu` and list it in the series."""
        table = pq.read_table(snapshot)
        column = {name: np.ascontiguousarray(table.column(name).to_numpy()) for name in table.column_names}
        zeros = np.zeros(table.num_rows)
        data = {array: column[name] for name, array in POINT_DATA.items() if name in column}
        data["velocity"] = (column["u_m_s"], column["v_m_s"], zeros)
        vtu = Path(pointsToVTK(str(self._dir / snapshot.stem), column["x_m"], column["y_m"], zeros, data=data))
        self._frames.append((vtu, float(column["t_s"][0])))
        self._write_series()
        return vtu

    def _write_series(self) -> None:
        partial = self._dir / f".{self.path.stem}"  # VtkGroup adds the .pvd suffix
        group = VtkGroup(str(partial))
        for vtu, t_s in self._frames:
            group.addFile(filepath=str(vtu), sim_time=t_s)
        group.save()
        os.replace(partial.with_suffix(".pvd"), self.path)


def convert_run(run: RunDir) -> ParticleSeries:
    """Write every snapshot of `run` into `<run>/vtk/`; returns the series."""
    series = ParticleSeries(run.path / VTK_DIR)
    for snapshot in run.snapshots:
        series.add(snapshot)
    return series
