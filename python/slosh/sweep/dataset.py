"""results.parquet: one row per point of a sweep, its parameters, how it ended, the first-harmonic
amplitude and phase of every probe (`slosh.analysis.analyze`) and the linear theory (`slosh.theory.modes`).

Columns, in order (a field's `unit` metadata gives its unit; the file's `units` too):
    point_id, one column per varied key (named by the key), status (completed, diverged,
    failed, missing), error, wall_s, threads,
    excitation_dof, excitation_omega_rad_s, excitation_amplitude, excitation_amplitude_unit,
    excitation_phase_rad,
    per elevation or pressure probe P: P_amplitude_m (P_amplitude_pa), P_phase_rad, P_steady_from_s,
    per load probe L, the same of each of its columns C (L_fx_n_per_m, ...): C_amplitude_n_per_m
    (C_amplitude_nm_per_m for a moment), C_phase_rad, C_steady_from_s,
    per layer-interface elevation probe P: P_theory_amplitude_m, P_theory_phase_rad,
    per load probe L: L_theory_force_x_n_per_m, L_theory_force_x_phase_rad, L_theory_moment_nm_per_m,
    L_theory_moment_phase_rad (`slosh.theory.modes.wall_loads`, tank frame),
    theory_damping, and omega_n<n>_b<branch>_rad_s for n = 1..5 and every branch.
Values a point lacks (not finished, no steady state, no theory) are null.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from ..analysis.analyze import ANALYSED_KINDS
from ..case import Case, ElevationProbe, LoadProbe, PressureProbe
from ..errors import OutputError
from ..run.loads import load_columns
from .plan import Point
from .store import RESULTS_FILE, point_dir, read_finished
from .theory import Theory, linear_theory

Column = tuple[str, pa.DataType | None, str | None]
"""A results column: its name, type (None: inferred from the values) and unit."""


UNIT_NAMES = {"N/m": "n_per_m", "N m/m": "nm_per_m"}
"""A unit as it ends a column's name, where it is not its lower case (m, pa)."""


def probe_columns(name: str, unit: str) -> dict[str, str]:
    """The first-harmonic columns of a probe's column: what each holds -> its column name."""
    return {
        "amplitude": f"{name}_amplitude_{UNIT_NAMES.get(unit, unit.lower())}",
        "phase_rad": f"{name}_phase_rad",
        "steady_from_s": f"{name}_steady_from_s",
    }


def theory_columns(name: str) -> tuple[str, str]:
    """The linear-theory columns of an interface probe: amplitude (m), phase (rad)."""
    return f"{name}_theory_amplitude_m", f"{name}_theory_phase_rad"


LOAD_THEORY = {"force_x_n_per_m": "N/m", "moment_nm_per_m": "N m/m"}
"""The linear-theory loads of a load probe, by the key of `slosh modes`' response rows, and their units."""


def load_theory_columns(name: str, load: str) -> tuple[str, str]:
    """The linear-theory columns of one load of a load probe: amplitude, phase (rad)."""
    return f"{name}_theory_{load}", f"{name}_theory_{load.removesuffix('_n_per_m').removesuffix('_nm_per_m')}_phase_rad"


def natural_column(n: int, branch: int) -> str:
    """The column of the natural frequency of wave number n, branch b (0: free surface), rad/s."""
    return f"omega_n{n}_b{branch}_rad_s"


def results_table(record: dict[str, Any], points: list[Point], out_dir: Path, failures: dict[str, str]) -> pa.Table:
    """The results of `points` as they stand on disk; `failures` holds this sweep's errors by point id."""
    base = points[0].case
    columns = _columns(base, [a["key"] for a in record["vary"]], linear_theory(base))
    rows = [_row(p, read_finished(point_dir(out_dir, p.id)), failures.get(p.id)) for p in points]
    arrays = [pa.array([row.get(name) for row in rows], type=kind) for name, kind, _ in columns]
    fields = [
        pa.field(name, array.type, metadata={"unit": unit} if unit else None)
        for (name, _, unit), array in zip(columns, arrays, strict=True)
    ]
    units = {name: unit for name, _, unit in columns if unit}
    metadata = {"units": json.dumps(units), "sweep": json.dumps(record)}
    return pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata=metadata))


def _columns(base: Case, keys: list[str], theory: Theory | None) -> list[Column]:
    text, real = pa.string(), pa.float64()
    columns: list[Column] = [("point_id", text, None)]
    columns += [(key, None, None) for key in keys]  # typed by their values
    columns += [("status", text, None), ("error", text, None), ("wall_s", real, "s"), ("threads", pa.int64(), None)]
    columns += [
        ("excitation_dof", text, None), ("excitation_omega_rad_s", real, "rad/s"), ("excitation_amplitude", real, None),
        ("excitation_amplitude_unit", text, None), ("excitation_phase_rad", real, "rad"),
    ]  # fmt: skip
    for probe in base.probes:
        if isinstance(probe, (ElevationProbe, PressureProbe)):
            measured = [(probe.name, ANALYSED_KINDS[probe.kind])]
        elif isinstance(probe, LoadProbe):
            measured = load_columns(probe, base)
        else:
            continue
        for column, unit in measured:
            names = probe_columns(column, unit)
            columns += [(names["amplitude"], real, unit), (names["phase_rad"], real, "rad")]
            columns.append((names["steady_from_s"], real, "s"))
    if theory is not None:
        for probe in theory.response:
            amplitude, phase = theory_columns(probe)
            columns += [(amplitude, real, "m"), (phase, real, "rad")]
        for probe in theory.loads:
            for load, unit in LOAD_THEORY.items():
                amplitude, phase = load_theory_columns(probe, load)
                columns += [(amplitude, real, unit), (phase, real, "rad")]
        columns.append(("theory_damping", real, None))
        columns += [(natural_column(n, b), real, "rad/s") for n, b in theory.natural_rad_s]
    return columns


def _row(point: Point, finished: dict[str, Any] | None, error: str | None) -> dict[str, Any]:
    row: dict[str, Any] = {"point_id": point.id, **point.parameters}
    theory = linear_theory(point.case)
    if theory is not None:
        for probe, values in theory.response.items():
            row.update(zip(theory_columns(probe), values, strict=True))
        for probe, loads in theory.loads.items():
            for load, values in loads.items():
                row.update(zip(load_theory_columns(probe, load), values, strict=True))
        row["theory_damping"] = theory.damping
        row.update({natural_column(n, b): omega for (n, b), omega in theory.natural_rad_s.items()})
    if finished is None:
        return row | {"status": "failed" if error else "missing", "error": error}
    row |= {"status": finished["status"], "wall_s": finished["wall_s"], "threads": finished["threads"]}
    analysis = finished["analysis"]
    row |= {f"excitation_{key}": value for key, value in analysis["excitation"].items()}
    for name, probe in analysis["probes"].items():
        names = probe_columns(name, probe["unit"])
        harmonic = probe["first_harmonic"] or {}
        row |= {names["amplitude"]: harmonic.get("amplitude"), names["phase_rad"]: harmonic.get("phase_rad")}
        row[names["steady_from_s"]] = probe["steady_from_s"]
    return row


def write_results(out_dir: Path, table: pa.Table) -> Path:
    """Write results.parquet through a rename (a reader never sees half a file)."""
    path = out_dir / RESULTS_FILE
    partial = path.with_name(path.name + ".partial")
    pq.write_table(table, partial)
    partial.replace(path)
    return path


def read_results(out_dir: Path) -> pa.Table:
    """results.parquet of the sweep in `out_dir`; raises OutputError if there is none."""
    path = out_dir / RESULTS_FILE
    if not path.is_file():
        raise OutputError(f"{out_dir} is a sweep without {RESULTS_FILE}: run the sweep first")
    return pq.read_table(path)
