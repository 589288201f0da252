"""Running a case: build the particles, advance the core, sample probes, write the outputs.

The compiled core is imported here, on first use, so the rest of the package works without it.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import yaml

from .._version import __version__
from ..case import Case
from ..case.size import MAX_PARTICLES, size_issues
from ..errors import CaseError, OutputError
from ..kinds import ESCAPED, FLUID, KIND_NAMES
from ..scene import Scene, build_scene, threads_warning
from ..scene.motion import TANK_COLUMNS, TankPose, motion_plan
from ..theory.pre_run import pre_run_report, pre_run_text
from .checkpoint import CHECKPOINT_FILE, Checkpoint, read_checkpoint, write_checkpoint
from .diagnostics import (
    HEALTH_MEANING,
    HEALTH_UNITS,
    PhaseDrift,
    accumulate_solves,
    escaped_by_phase,
    health,
    health_names,
    layer_bands,
    wrong_side,
)
from .motion_copy import keep_motion_table
from .output import (
    DIAGNOSTICS_STEM,
    FRAME,
    PARTS_DIR,
    PROBES_FILE,
    SNAPSHOTS_DIR,
    VTK_DIR,
    ProbeLog,
    drop_snapshots_from,
    read_parquet,
    write_run_json,
    write_snapshot,
)
from .owned import claim_output
from .paraview import ParticleSeries
from .probes import BEFORE_FIRST_SOLVE, SAMPLING_METHOD, ProbeColumn, ProbeSet
from .progress import PROGRESS_INTERVAL_S, Pace, Progress
from .rundir import read_probes, read_record, snapshot_files

RENAMED_PARAMS = {"ppe_rel_tolerance": "ppe_tolerance"}
"""Keys of run.json's `params` from earlier versions, each kept beside the core's present name (the
case's own key) so that scripts that read them go on working."""


@dataclass(frozen=True)
class RunResult:
    """A run and its outputs: what `run` returns, or `RunResult.open(out_dir)` reads back.

    `status` is run.json's: completed, diverged or interrupted once the run has ended (failed for
    an error of slosh's own); running while it goes, and after it was killed. `run_info` (also
    `record`, its earlier name) is run.json's content as it was read. `probes()`, `snapshots()` and
    `snapshot(i)` read the files each time they are called, so a run still going shows what it has
    written so far.
    """

    status: str
    out_dir: Path
    record: dict[str, Any]

    @classmethod
    def open(cls, out_dir: str | Path) -> RunResult:
        """The run in `out_dir`, finished or not; raises OutputError where it holds no run (no
        run.json, or one that is not a run's record: `slosh.run.rundir.read_record`)."""
        out_dir = Path(out_dir)
        record = read_record(out_dir)
        return cls(str(record.get("status", "unknown")), out_dir, record)

    @property
    def run_info(self) -> dict[str, Any]:
        """run.json's content: the case, the settings, the counts and timings, the status."""
        return self.record

    def probes(self) -> pa.Table:
        """The probe log as a pyarrow Table: `t_s`, a column per probe, the tank's motion (SI units;
        each field's unit and the log's descriptions in the schema's metadata). Read from
        probes.parquet, or from its parts while the run goes. Raises OutputError before the run
        has written any probe sample."""
        table = read_probes(self.out_dir)
        if table is None:
            raise OutputError(f"{self.out_dir}: no probe samples written yet: neither {PROBES_FILE} nor {PARTS_DIR}/")
        return table

    def probes_frame(self) -> Any:
        """The probe log as a pandas DataFrame (`probes()` converted: null samples become NaN, and
        the units stay in `probes().schema.metadata`). pandas is not among slosh's dependencies:
        raises ImportError saying so where it is not installed."""
        try:
            import pandas  # noqa: F401
        except ImportError:
            raise ImportError(
                "RunResult.probes_frame() needs pandas, which slosh does not install: install pandas, "
                "or read the same log as a pyarrow Table with RunResult.probes()"
            ) from None
        return self.probes().to_pandas()

    def snapshots(self) -> list[Path]:
        """The snapshot files (`snapshots/NNNNNN.parquet`), in frame order; `len` counts them."""
        return snapshot_files(self.out_dir)

    def snapshot(self, i: int) -> pa.Table:
        """The `i`-th snapshot as a pyarrow Table (columns `t_s, particle_id, x_m, y_m, u_m_s, v_m_s,
        p_pa, phase, kind, free_surface`); a negative `i` counts from the last. Raises IndexError
        naming how many snapshots the run has."""
        files = self.snapshots()
        n = len(files)
        if not -n <= operator.index(i) < n:
            valid = f": 0 to {n - 1}, or -{n} to -1 from the last" if n else ""
            raise IndexError(f"snapshot {i}: the run in {self.out_dir} has {n} snapshot{'' if n == 1 else 's'}{valid}")
        return read_parquet(files[i])


def run(
    case: Case,
    out_dir: str | Path,
    progress: bool = True,
    echo: Callable[[str], None] | None = None,
    resume: bool = False,
    vtk: bool = False,
    overwrite: bool = False,
    max_particles: int = MAX_PARTICLES,
    progress_interval_s: float = PROGRESS_INTERVAL_S,
) -> RunResult:
    """Run `case` from rest to `case.time.end_s`, writing into `out_dir`; with `resume`,
    continue the run in `out_dir` from its last checkpoint instead. With `vtk`, ParaView
    files of each snapshot go into `out_dir/vtk` too, as they are written. `out_dir` must be
    absent, empty, or hold an earlier run, which is replaced only with `overwrite` (its files
    only: see `slosh.run.owned`); anything else raises OutputError. A case estimated above
    `max_particles` or the memory available raises CaseError (`slosh.case.size`). With
    `progress`, a bar on a terminal or in a notebook, elsewhere a line on stderr every
    `progress_interval_s` wall seconds (`slosh.run.progress`).

    Raises CaseError for a model the installed core lacks or a run with nothing to resume,
    and `slosh._core.InputError` for input the core refuses; divergence and Ctrl-C end the
    run with everything written so far kept, and are reported in the result's status.
    """
    from .. import _core

    out_dir = Path(out_dir)
    too_large = size_issues(case, max_particles)
    if too_large:
        raise CaseError(case.source, too_large)
    if not resume and claim_output(out_dir, overwrite) and echo:
        echo(f"replacing the earlier run in {out_dir} (--overwrite)")
    scene = build_scene(case, _core.default_params())
    capped = threads_warning(scene)
    if capped is not None and echo:
        echo(capped)
    spacing = case.resolution.spacing_m
    sim, tank = simulation_of(case, scene)
    motion = motion_plan(case)
    if motion is not None:
        motion.apply(sim)
    roll_center = (0.0, 0.0) if motion is None else motion.center_m
    # The fluid's mean number density at rest: the reference of the volume drift.
    n_rest = float(np.mean(np.asarray(sim.number_density)[tank["kind"] == FLUID]))
    drift = PhaseDrift(scene.phases, tank["kind"], tank["phase"], np.asarray(sim.number_density))
    step_check = _fixed_step_check(case, sim)
    if step_check is not None and echo:
        echo(step_check["warning"])
    checkpoint = _resume_point(out_dir, tank, spacing) if resume else None
    if checkpoint is None:
        (out_dir / SNAPSHOTS_DIR).mkdir(exist_ok=True)
    else:
        checkpoint.apply(sim)
        drop_snapshots_from(out_dir, checkpoint.frames)
    earlier_wall_s = 0.0 if checkpoint is None else checkpoint.wall_s
    frames = 0 if checkpoint is None else checkpoint.frames
    record = _initial_record(case, scene, tank) | {"core_version": _core.__version__}
    record["motion_table"] = keep_motion_table(case, out_dir) if checkpoint is None else _earlier_table(out_dir)
    record["motion"] = None if motion is None else motion.formula
    record["resumed_from_s"] = None if checkpoint is None else checkpoint.time_s
    # How far the run has got, updated at every snapshot (a resumed run starts from its checkpoint's).
    record.update(_totals(sim, scene, earlier_wall_s, frames), eta_s=None)
    write_run_json(out_dir, record)
    if echo:
        echo(_header(case, record, out_dir))

    case_text = yaml.safe_dump(case.resolved(), sort_keys=False)
    # Rest heights are those of the flat layers, so an initial wave reads as its displacement.
    rest = tank if scene.rest_regions == scene.regions else _build_tank(_core, case, scene, scene.rest_regions)
    faces = sim.wall_faces()
    probes = ProbeSet(case.probes, spacing, rest["position"], rest["kind"], rest["phase"], scene.phases, case, faces)
    tank_columns = [ProbeColumn(name, unit, {"meaning": meaning}) for name, (unit, meaning) in TANK_COLUMNS.items()]
    motion_text = record["motion"] or "none: the tank is at rest"
    log = ProbeLog(
        out_dir, probes.columns + tank_columns, case_text, motion=motion_text, sampling=SAMPLING_METHOD,
        before_first_solve=BEFORE_FIRST_SOLVE,
    )  # fmt: skip
    bands = layer_bands(case, scene.phases)
    removes_escaped = scene.params["escaped"] == "remove"
    health_columns = _health_columns(scene.phases, bands is not None, removes_escaped)
    health_log = ProbeLog(out_dir, health_columns, case_text, stem=DIAGNOSTICS_STEM)
    if checkpoint is not None:
        log.keep_until(checkpoint.time_s)
        health_log.keep_until(checkpoint.time_s)
    # CG figures since the last diagnostics sample (after a resume: since the checkpoint).
    solves: dict[str, float] = {}
    tank_m = (case.tank.length_m, case.tank.height_m)
    series = ParticleSeries(out_dir / VTK_DIR, scene.phases) if vtk else None
    pace = Pace(case.time.end_s, sim.time_s, sim.step_count)

    # The time of the last snapshot on disk: a resumed run's is its checkpoint's.
    last_snapshot_s = None if checkpoint is None else checkpoint.time_s

    def snapshot() -> None:
        nonlocal frames, last_snapshot_s
        last_snapshot_s = sim.time_s
        tank = sim.tank_kinematics(sim.time_s)
        pose = TankPose(tank["x_m"], tank["y_m"], tank["theta_rad"], roll_center)
        path = write_snapshot(out_dir, frames, sim.time_s, _copy_fields(sim), pose)
        if series is not None:
            series.add(path)
        frames += 1
        # Every sample up to the checkpoint is on disk before it: a run killed later resumes
        # from it with nothing missing (the logs otherwise flush by wall time only).
        log.flush()
        health_log.flush()
        wall_s = earlier_wall_s + pace.elapsed_s()
        write_checkpoint(out_dir, sim, frames, wall_s)
        # run.json says how far the run has got, as of its last checkpoint.
        record.update(_totals(sim, scene, wall_s, frames), eta_s=pace.eta_s(sim.time_s))
        write_run_json(out_dir, record)

    def wall_forces() -> np.ndarray | None:
        # Before the first step no pressure has been solved for: the load is not known yet.
        return sim.wall_forces() if sim.step_count > 0 else None

    def sample(probes_due: list[bool], diagnostics_due: bool) -> None:
        tank = sim.tank_kinematics(sim.time_s)
        # Nor is the pressure (the particles' initial 0 Pa): the pressure probes read NaN, as the loads.
        pressure = sim.pressure if sim.step_count > 0 else None
        readings = probes.sample(
            sim.position, sim.kind, pressure, sim.phase, probes_due, wall_forces, tank["theta_rad"]
        )
        log.add(sim.time_s, [*readings, tank["x_m"], tank["y_m"], tank["theta_rad"]])
        if diagnostics_due:
            state = (sim.position, sim.kind, sim.phase, sim.number_density)
            escaped_phases = len(scene.phases) if removes_escaped else 0
            health_log.add(sim.time_s, health(*state, n_rest, tank_m, bands, solves, escaped_phases))
            drift.update(np.asarray(sim.number_density), np.asarray(sim.kind))
            solves.clear()

    def stop(due: list[bool], info: dict[str, float]) -> None:
        accumulate_solves(solves, info)
        snapshot_due, diagnostics_due, *probes_due = due
        if diagnostics_due or any(probes_due):
            sample(probes_due, diagnostics_due)
        if snapshot_due:
            snapshot()

    # Stop on every snapshot, every case-wide probe time (a probe-log row and the diagnostics)
    # and every time of each probe's own interval.
    intervals = [case.time.snapshot_interval_s, case.time.probe_interval_s, *(p.interval_s for p in case.probes)]
    try:
        if checkpoint is None:
            snapshot()
            sample([True] * len(case.probes), True)
        observe = (
            (lambda: probes.observe(sim.position, sim.kind, sim.pressure, sim.phase))
            if probes.observes_every_step
            else None
        )
        with Progress(pace, enabled=progress, interval_s=progress_interval_s) as bar:
            _advance_all(case.time.end_s, sim, intervals, stop, bar, observe)
        record["status"] = "completed"
    except _core.DivergedError as e:
        record["status"] = "diverged"
        record["diagnostic"] = {
            "reason": e.reason, "step": e.step, "time_s": e.time_s, "particle_id": e.particle_id,
            "message": str(e), "last_good_frame": frames,
        }  # fmt: skip
        if sim.time_s != last_snapshot_s:  # the last good state, unless a snapshot already holds it
            snapshot()
    except KeyboardInterrupt:
        record["status"] = "interrupted"
    finally:
        if record["status"] == "running":  # an unexpected error escaped
            record["status"] = "failed"
        log.merge()
        health_log.merge()
        record.update(_totals(sim, scene, earlier_wall_s + pace.elapsed_s(), frames), eta_s=None)
        record["wrong_side"] = _wrong_side(case, scene, sim)
        record["drift"] = drift.summary()
        record["fixed_step_check"] = step_check
        write_run_json(out_dir, record)
        for line in [*drift.warnings(), *_escaped_warning(record["escaped"])]:
            if echo:
                echo(line)
    return RunResult(record["status"], out_dir, record)


def _earlier_table(out_dir: Path) -> dict[str, Any] | None:
    """The motion table record of the run being resumed (its copy stays)."""
    return read_record(out_dir).get("motion_table")


def _fixed_step_check(case: Case, sim: Any) -> dict[str, Any] | None:
    """A fixed step against the longest the flow allows at the start (`Simulation.stable_time_step`):
    its figures and a warning where it is longer; None for the adaptive rule or a step within it."""
    step = case.solver.time_step
    if step.rule != "fixed" or step.dt_s is None:
        return None
    stable = sim.stable_time_step()
    if step.dt_s <= stable:
        return None
    return {
        "dt_s": step.dt_s,
        "stable_dt_s": stable,
        "warning": f"warning: solver.time_step.dt_s {step.dt_s:g} s is {step.dt_s / stable:.1f} times the longest "
        f"step the flow allows at the start ({stable:.3g} s: Courant 0.15, acceleration number 0.25); expect "
        "volume drift or divergence",
    }


def _resume_point(out_dir: Path, tank: dict[str, np.ndarray], spacing_m: float) -> Checkpoint:
    checkpoint = read_checkpoint(out_dir, tank["position"], tank["kind"], spacing_m)
    if checkpoint is None:
        raise CaseError(
            str(out_dir), [("--resume", f"no {CHECKPOINT_FILE} here: the run wrote no snapshot to resume from")]
        )
    return checkpoint


def simulation_of(case: Case, scene: Scene | None = None) -> tuple[Any, dict[str, np.ndarray]]:
    """A core simulation of `case` at rest, its tank's particles built, and those particles
    (`position`, `kind`, `phase`); `scene` is `build_scene`'s for the case (built here if not
    given). The motion is not set: `slosh.scene.motion.motion_plan(case).apply(sim)` does it."""
    from .. import _core

    scene = build_scene(case, _core.default_params()) if scene is None else scene
    tank = _build_tank(_core, case, scene, scene.regions)
    n = tank["kind"].shape[0]
    sim = _core.Simulation(
        tank["position"], np.zeros((n, 2)), tank["kind"], tank["phase"],
        scene.phase_table, case.resolution.spacing_m, scene.params, scene.domain_m,
    )  # fmt: skip
    return sim, tank


def _build_tank(core: Any, case: Case, scene: Scene, regions: list[Any]) -> dict[str, np.ndarray]:
    return core.build_tank(
        case.tank.length_m, case.tank.height_m, case.resolution.spacing_m, scene.wall_layers, regions, scene.baffles
    )


def _health_columns(phases: list[str], layered: bool, removes_escaped: bool) -> list[ProbeColumn]:
    def column(name: str) -> ProbeColumn:
        for per_phase in ("wrong_side", "escaped"):
            if name.startswith(f"{per_phase}_"):
                return ProbeColumn(name, "particles", {"meaning": HEALTH_MEANING[per_phase]})
        return ProbeColumn(name, HEALTH_UNITS[name], {"meaning": HEALTH_MEANING[name]})

    return [column(name) for name in health_names(phases, layered, removes_escaped)]


def _advance_all(
    end_s: float,
    sim: Any,
    intervals: list[float],
    stop: Callable[[list[bool], dict[str, float]], None],
    bar: Progress,
    observe: Callable[[], None] | None = None,
) -> None:
    """Advance to `end_s`, stopping on every multiple of each of `intervals` (counted from 0, not
    accumulated); after each advance `stop(due, info)` gets, per interval, whether one of its
    times is reached, and the advance's figures (steps, CG iterations). With `observe`, the advance
    goes step by step through the same steps, and `observe()` is called after each; `bar` shows
    the time reached after each advance."""
    tolerance = 1e-9 * min(intervals)
    # The next multiple of each interval after the current time (1 from rest; later on a resume).
    count = [math.floor((sim.time_s + tolerance) / dt) + 1 for dt in intervals]
    while sim.time_s < end_s - tolerance:
        target = min(end_s, *(k * dt for k, dt in zip(count, intervals, strict=True)))
        info = sim.advance(until_s=target) if observe is None else _observed_advance(sim, target, observe)
        due = [sim.time_s >= k * dt - tolerance for k, dt in zip(count, intervals, strict=True)]
        count = [
            math.floor((sim.time_s + tolerance) / dt) + 1 if now else k
            for k, dt, now in zip(count, intervals, due, strict=True)
        ]
        stop(due, info)
        bar.update(sim.time_s, sim.step_count)


def _observed_advance(sim: Any, until_s: float, observe: Callable[[], None]) -> dict[str, float]:
    """`sim.advance(until_s=until_s)` one step at a time, `observe()` after each; the figures of all."""
    total: dict[str, float] = {"steps": 0}
    fresh = True
    while (info := sim.advance(until_s=until_s, one_step=True, fresh=fresh))["steps"]:
        fresh = False
        observe()
        accumulate_solves(total, info)
        total["cg_residual_max"] = max(total.get("cg_residual_max", 0.0), info["cg_residual_max"])
        total |= {"time_s": info["time_s"], "dt_s": info["dt_s"]}
    return total


def _copy_fields(sim: Any) -> dict[str, np.ndarray]:
    """Copies of the core's live views (they are only valid until the next advance)."""
    names = ("particle_id", "position", "velocity", "pressure", "phase", "kind", "free_surface")
    return {name: np.array(getattr(sim, name), copy=True) for name in names}


def _initial_record(case: Case, scene: Scene, tank: dict[str, np.ndarray]) -> dict[str, Any]:
    kind, phase = tank["kind"], tank["phase"]
    return {
        "status": "running",
        "version": __version__,
        "case_file": case.source,
        "case": case.resolved(),
        "phases": scene.phases,
        "particles": {
            "total": int(kind.size),
            "by_kind": {name: int(np.sum(kind == code)) for code, name in enumerate(KIND_NAMES) if code != ESCAPED},
            "by_phase": {name: int(np.sum((kind == FLUID) & (phase == i))) for i, name in enumerate(scene.phases)},
        },
        "models": scene.models,
        "params": scene.params | {old: scene.params[new] for old, new in RENAMED_PARAMS.items()},
        "frame": FRAME,
        "pressure": "gauge, Pa",
        "diagnostic": None,
        "wrong_side": None,
        "pre_run": pre_run_report(case, scene),
    }


def _wrong_side(case: Case, scene: Scene, sim: Any) -> dict[str, int] | None:
    """Per phase, particles more than two spacings past their layer's interfaces; None unless layered."""
    bands = layer_bands(case, scene.phases)
    if bands is None:
        return None
    counts = wrong_side(sim.position, sim.kind, sim.phase, bands)
    return dict(zip(scene.phases, counts, strict=True))


def _totals(sim: Any, scene: Scene, wall_s: float, frames: int) -> dict[str, Any]:
    stats = sim.stats()
    return {
        "steps": int(stats["steps"]),
        "simulated_s": float(sim.time_s),
        "wall_s": wall_s,
        "cg_iterations_mean": float(stats["cg_iterations_mean"]),
        "cg_iterations_max": int(stats["cg_iterations_max"]),
        "phase_seconds": dict(stats["phase_seconds"]),
        "neighbour_rebuilds": int(stats["neighbour_rebuilds"]),
        "reference": {"n0": stats["n0"], "lambda": stats["lambda"]},
        "snapshots": frames,
        "escaped": _escaped(sim, scene),
    }


def _escaped_warning(escaped: dict[str, Any]) -> list[str]:
    """The end-of-run line on the particles removed, if any (run.json's `escaped`)."""
    if not escaped["total"]:
        return []
    phases = ", ".join(f"{n} {phase}" for phase, n in escaped["by_phase"].items() if n)
    return [
        f"warning: {escaped['total']} fluid particles left the tank and were removed from the flow ({phases}; "
        f"solver.escaped_limit {escaped['limit']}): their volume is lost to the run"
    ]


def _escaped(sim: Any, scene: Scene) -> dict[str, Any]:
    """run.json's `escaped`: the case's policy (`solver.escaped`), the most particles it lets the
    run lose (None under stop), and the fluid particles removed so far, in all and per phase."""
    counts = escaped_by_phase(np.asarray(sim.kind), np.asarray(sim.phase), len(scene.phases))
    return {
        "policy": scene.params["escaped"],
        "limit": sim.escape_limit,
        "total": sum(counts),
        "by_phase": dict(zip(scene.phases, counts, strict=True)),
    }


def _header(case: Case, record: dict[str, Any], out_dir: Path) -> str:
    counts = record["particles"]
    kinds = ", ".join(f"{n} {k}" for k, n in counts["by_kind"].items())
    line = f"slosh {record['version']}: {case.name}: {counts['total']} particles ({kinds})"
    if len(record["phases"]) > 1:
        fluids = ", ".join(f"{n} {phase}" for phase, n in counts["by_phase"].items())
        line += f" in {len(record['phases'])} phases ({fluids})"
    line += f", spacing {case.resolution.spacing_m:g} m, until t = {case.time.end_s:g} s -> {out_dir}"
    if record["motion"] is not None:
        line += f"\nmotion: {record['motion']}"
    return f"{line}\n{pre_run_text(record['pre_run'])}"
