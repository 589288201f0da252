"""The `slosh` command.

Exit codes: 0 done; 1 the installation is broken; 2 bad input (a one-paragraph message, no traceback); 3 the run
diverged (outputs kept), or a sweep's point diverged or failed; 130 interrupted with Ctrl-C (outputs kept).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from pathlib import Path

import yaml

from .._version import DISTRIBUTION, __version__
from ..analysis.signals import STEADY_TOLERANCE
from ..case import Case, load_case, parse_case
from ..case.builtin import DEFAULT, builtin_named, builtin_names, builtin_path, builtin_title, copy_builtin
from ..case.size import MAX_PARTICLES, size_issues, size_line
from ..errors import CaseError, ClusterError, OutputError
from ..run.progress import PROGRESS_INTERVAL_S
from ..theory.damping import LAMINAR

EXIT_OK, EXIT_BROKEN, EXIT_INPUT, EXIT_DIVERGED, EXIT_INTERRUPTED = 0, 1, 2, 3, 130


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="slosh", description="2-D MPS solver for layered-liquid sloshing.")
    parser.add_argument("--version", action="version", version=f"slosh {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)

    def case_command(name: str, help: str) -> argparse.ArgumentParser:
        sub = commands.add_parser(name, help=help, description=help)
        sub.add_argument(
            "case",
            nargs="?",
            type=Path,
            help="case file (YAML), or the name of a built-in case where no such file exists (`slosh cases` "
            "lists them); default: the built-in example",
        )
        sub.add_argument(
            "--set",
            dest="overrides",
            action="append",
            default=[],
            metavar="KEY=VALUE",
            help="override a case field, e.g. solver.ppe_tolerance=1.0e-6 or layers.0.depth_m=0.3",
        )
        sub.add_argument("--end-time", type=float, metavar="S", help="shortcut for --set time.end_s=S")
        sub.add_argument("--spacing", type=float, metavar="M", help="shortcut for --set resolution.spacing_m=M")
        sub.add_argument("--threads", type=int, metavar="N", help="shortcut for --set solver.threads=N (0: all cores)")
        sub.add_argument(
            "--max-particles", type=_positive_int, default=MAX_PARTICLES, metavar="N",
            help=f"refuse a case estimated above N particles (default {MAX_PARTICLES:,}) or the memory available",
        )  # fmt: skip
        return sub

    run = case_command("run", "run a case")
    run.add_argument(
        "--out",
        type=Path,
        metavar="DIR",
        help="output directory (default runs/<case name>): absent, empty, or holding an earlier run, which is "
        "replaced only with --overwrite",
    )
    run.add_argument(
        "--overwrite",
        action="store_true",
        help="replace the earlier run in --out (only the files slosh wrote there; anything else is kept)",
    )
    run.add_argument(
        "--resume",
        type=Path,
        metavar="DIR",
        help="continue the stopped or killed run in DIR from its last checkpoint, with the case it ran "
        "(bitwise identical to an uninterrupted run on the same threads); --end-time may extend it",
    )
    run.add_argument("--vtk", action="store_true", help="also write ParaView files into DIR/vtk as the run goes")
    run.add_argument(
        "--progress-interval",
        type=_non_negative,
        default=PROGRESS_INTERVAL_S,
        metavar="S",
        help="where stderr is not a terminal, print a progress line (simulated t, steps, steps/s, ETA) every S "
        f"wall seconds (default {PROGRESS_INTERVAL_S:g}; 0: after every snapshot and probe sample)",
    )
    case_command("check", "validate a case and print it with every default filled in")
    modes = case_command("modes", "linear natural modes of the layers and the steady response at the elevation probes")
    modes.add_argument(
        "--modes",
        type=_mode_count,
        default=5,
        metavar="N",
        help=f"wave numbers n = 1..N (default 5, at most {MAX_MODES})",
    )
    modes.add_argument("--json", action="store_true", help="print JSON instead of tables")
    modes.add_argument(
        "--damping",
        type=_damping_ratio,
        metavar="Z",
        help="modal damping ratio of the forced response (default 0.01; 0 is infinite at resonance), "
        "or 'laminar' for each mode's own zeta_BL",
    )
    _sweep_command(case_command("sweep", "run a case over a grid of values (RAOs) on a Dask cluster"))
    _output_commands(commands)
    _validate_command(commands)
    _cases_command(commands)
    help = "print the case file's JSON Schema: every key with its type, default, range and description"
    schema = commands.add_parser("schema", help=help, description=help)
    schema.add_argument(
        "--markdown", action="store_true",
        help="print it as the Markdown reference instead: a table of the keys per object of the case file",
    )  # fmt: skip
    return parser


def _cases_command(commands: argparse._SubParsersAction) -> None:
    """`slosh cases` lists the built-in cases; `slosh cases copy NAME [DIR]` writes one out to edit."""
    help = "list the built-in cases (run one by name: slosh run NAME), or copy one out to edit"
    sub = commands.add_parser("cases", help=help, description=help)
    actions = sub.add_subparsers(dest="cases_action", title="commands")
    help = "write the built-in case NAME into DIR as NAME.yaml, to edit"
    copy = actions.add_parser("copy", help=help, description=help)
    copy.add_argument("name", metavar="NAME", help="a built-in case, as `slosh cases` lists them")
    copy.add_argument("dir", nargs="?", type=Path, default=Path("."), metavar="DIR",
                      help="the folder to write into (default: the current folder; made if absent)")  # fmt: skip
    copy.add_argument("--overwrite", action="store_true", help="replace DIR/NAME.yaml if it exists")


def _sweep_command(sweep: argparse.ArgumentParser) -> None:
    """`slosh sweep`'s own options; CASE, --set, --end-time, --spacing and --threads apply to every point."""
    sweep.add_argument(
        "--vary",
        action="append",
        required=True,
        metavar="KEY=SPEC",
        help="a dotted case key and its values: a list 3.0,3.4,3.8 or a range start:stop:count "
        "(both ends included); several --vary form a grid",
    )
    sweep.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on the Dask scheduler at ADDRESS (tcp://host:port), whose workers share DIR's file system; "
        "default: a local cluster",
    )
    for flag, what in (("--tls-ca-file", "the CA certificate"), ("--tls-cert", "this client's certificate"),
                       ("--tls-key", "this client's private key")):  # fmt: skip
        sweep.add_argument(
            flag, metavar="FILE", help=f"{what} for a tls:// scheduler (with the other two --tls- flags)"
        )
    sweep.add_argument(
        "--insecure",
        action="store_true",
        help="accept a plain tcp:// scheduler off this machine: whoever reaches it runs code as you (Dask pickles tasks)",
    )
    sweep.add_argument(
        "--workers",
        type=_positive_int,
        metavar="N",
        help="worker processes of the local cluster (default: one per core, at most one per point); "
        "with --scheduler, wait until N workers have joined",
    )
    sweep.add_argument(
        "--out",
        type=Path,
        metavar="DIR",
        help="sweep directory (default sweeps/<case name>); an earlier sweep of the case there is resumed",
    )
    _steady_tolerance_option(sweep)


def _validate_command(commands: argparse._SubParsersAction) -> None:
    """`slosh validate`: the verification set against theory and data, with its wall times."""
    from ..validation.checks import CHECKS

    help = "run the verification set: errors against theory and data, and wall times, charted"
    sub = commands.add_parser("validate", help=help, description=help)
    sub.add_argument("--quick", action="store_true", help="coarse spacings and short runs (minutes, not an hour)")
    sub.add_argument("--out", type=Path, default=Path("validation"), metavar="DIR",
                     help="where results.parquet, results.json and chart.png go (default validation/)")  # fmt: skip
    sub.add_argument("--report", type=Path, metavar="FILE", help="the Markdown report (default DIR/validation.md)")
    sub.add_argument("--only", type=_names(list(CHECKS)), metavar="CHECK[,CHECK]",
                     help=f"run these checks only: {', '.join(CHECKS)}")  # fmt: skip


def _output_commands(commands: argparse._SubParsersAction) -> None:
    """`slosh plot`, `slosh vtk` and `slosh analyze`: figures, ParaView files and probe analysis of a run
    directory, finished or not."""

    def output_command(name: str, help: str, what: str = "a run's output directory") -> argparse.ArgumentParser:
        sub = commands.add_parser(name, help=help, description=help)
        sub.add_argument("run_dir", type=Path, metavar="DIR", help=what)
        return sub

    plot = output_command(
        "plot",
        "plot a run's probes, motion and snapshots, or a sweep's RAO curves, into DIR/plots",
        "a run's output directory or a sweep directory",
    )
    plot.add_argument("--every", type=_positive_int, default=1, metavar="N", help="draw every N-th snapshot only")
    plot.add_argument("--movie", choices=("gif", "mp4"), help="also make a movie of the snapshot images")
    plot.add_argument(
        "--frame", choices=("earth", "tank"), default="earth",
        help="draw the snapshots in the earth frame, the tank where it was at its roll angle (default), or in "
        "the tank frame, as the solver and the probes see them",
    )  # fmt: skip
    plot.add_argument(
        "--color", dest="colour", choices=("phase", "pressure"), default="phase",
        help="colour the fluid by its phase (default) or by its gauge pressure, with a colour bar in Pa",
    )  # fmt: skip
    output_command(
        "vtk",
        "write a run's snapshots as ParaView files into DIR/vtk: .vtu files and .pvd series of every particle, "
        "of the fluid and of the walls",
    )
    export = output_command("export", "write a run's outputs in other formats into DIR")
    formats = export.add_mutually_exclusive_group(required=True)
    formats.add_argument(
        "--csv", action="store_true",
        help="the probe log as DIR/csv/probes.csv, a units row under the names (its metadata in probes.json)",
    )  # fmt: skip
    export.add_argument(
        "--snapshots", action="store_true", help="with --csv, also each snapshot as csv/snapshots/NNNNNN.csv"
    )
    analyze = output_command(
        "analyze",
        "frequencies, free decay, steady state and first harmonics of a run's probes, also written to "
        "DIR/analysis.json",
    )
    analyze.add_argument("--json", action="store_true", help="print JSON instead of a table")
    _steady_tolerance_option(analyze)


def _steady_tolerance_option(sub: argparse.ArgumentParser) -> None:
    """`--steady-tolerance F` of the probe analysis (`slosh analyze`, and of every point of `slosh sweep`)."""
    sub.add_argument(
        "--steady-tolerance",
        type=_fraction,
        default=STEADY_TOLERANCE,
        metavar="F",
        help="relative scatter of the one-period first harmonics allowed in the steady state "
        f"(default {STEADY_TOLERANCE})",
    )


def _non_negative(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not 0 <= value < math.inf:
        raise argparse.ArgumentTypeError(f"expected a number of seconds >= 0, got {text!r}")
    return value


def _fraction(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not 0 < value < 1:
        raise argparse.ArgumentTypeError(f"expected a number between 0 and 1, got {text!r}")
    return value


def _names(allowed: list[str]):
    """A parser of a comma-separated selection from `allowed`."""

    def parse(text: str) -> list[str]:
        names = [name.strip() for name in text.split(",") if name.strip()]
        unknown = [name for name in names if name not in allowed]
        if unknown or not names:
            what = ", ".join(unknown) or repr(text)
            raise argparse.ArgumentTypeError(f"unknown check {what}; choose from {', '.join(allowed)}")
        return names

    return parse


def _damping_ratio(text: str) -> float | str:
    if text == LAMINAR:
        return text
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not value >= 0:
        raise argparse.ArgumentTypeError(f"expected a damping ratio >= 0 or '{LAMINAR}', got {text!r}")
    return value


MAX_MODES = 1000
"""Most wave numbers `slosh modes` lists: a mode shorter than the tank's height a thousand times over
says nothing a sloshing study reads, and a typo must not run for hours."""


def _mode_count(text: str) -> int:
    count = _positive_int(text)
    if count > MAX_MODES:
        raise argparse.ArgumentTypeError(f"{count} modes: at most {MAX_MODES}")
    return count


def _positive_int(text: str) -> int:
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return int(text)


def _load(args: argparse.Namespace) -> Case:
    if getattr(args, "resume", None) is not None:
        return _load_resumed(args)
    overrides = list(args.overrides)
    for value, key in (
        (args.end_time, "time.end_s"),
        (args.spacing, "resolution.spacing_m"),
        (args.threads, "solver.threads"),
    ):
        if value is not None:
            overrides.append(f"{key}={value}")
    name = DEFAULT if args.case is None else builtin_named(args.case)
    if name is None:
        return load_case(args.case, overrides)
    with builtin_path(name) as path:
        return load_case(path, overrides)


def _load_resumed(args: argparse.Namespace) -> Case:
    """The case a run in args.resume ran, as its run.json resolved it (only --end-time may change)."""
    run_dir = args.resume
    clashing = [flag for flag, value in (
        ("CASE", args.case), ("--out", args.out), ("--set", args.overrides),
        ("--spacing", args.spacing), ("--threads", args.threads),
    ) if value]  # fmt: skip
    if clashing:
        raise CaseError(str(run_dir), [("--resume", f"continues the run's own case: drop {', '.join(clashing)}")])
    from ..run.motion_copy import resumed_table
    from ..run.rundir import read_record

    try:
        record = read_record(run_dir)
        resolved, case_file = record["case"], record["case_file"]
    except (OutputError, KeyError) as e:
        raise CaseError(
            str(run_dir), [("--resume", f"not a slosh run directory with a readable run.json ({e})")]
        ) from None
    overrides = [] if args.end_time is None else [f"time.end_s={args.end_time}"]
    try:
        table = resumed_table(run_dir, record)
    except OutputError as e:
        raise CaseError(str(run_dir), [("--resume", str(e))]) from None
    if table is not None:
        # The copy the run kept, wherever the resume is started from.
        resolved["motion"] = [c | {"file": str(table)} if c.get("dof") == "table" else c for c in resolved["motion"]]
    text = yaml.safe_dump(resolved, sort_keys=False)
    return parse_case(text, case_file, Path(case_file).parent, overrides)


def _slug(name: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-") or "case"


def _run(args: argparse.Namespace, case: Case) -> int:
    try:
        from .. import _core
    except ImportError as e:
        print(
            f"error: the compiled solver slosh._core cannot be loaded ({e}); reinstall {DISTRIBUTION}", file=sys.stderr
        )
        return EXIT_BROKEN
    from ..run.runner import run

    resume = args.resume is not None
    out_dir = args.resume if resume else args.out if args.out is not None else Path("runs") / _slug(case.name)
    try:
        result = run(
            case, out_dir, progress=True, echo=lambda line: print(line, file=sys.stderr), resume=resume, vtk=args.vtk,
            overwrite=args.overwrite, max_particles=args.max_particles, progress_interval_s=args.progress_interval,
        )  # fmt: skip
    except _core.InputError as e:
        print(f"error: {case.source}: {e}", file=sys.stderr)
        return EXIT_INPUT
    record = result.record
    summary = f"{record['steps']} steps to t = {record['simulated_s']:.4g} s in {record['wall_s']:.1f} s wall"
    if result.status == "diverged":
        d = record["diagnostic"]
        # The core's message names the step, the time, the particle and what failed.
        print(f"error: {d['message']} [reason: {d['reason']}]; outputs kept in {out_dir}", file=sys.stderr)
        return EXIT_DIVERGED
    if result.status == "interrupted":
        print(f"interrupted after {summary}; outputs kept in {out_dir}", file=sys.stderr)
        return EXIT_INTERRUPTED
    print(f"completed: {summary}; outputs in {out_dir}", file=sys.stderr)
    return EXIT_OK


def _check(case: Case) -> int:
    """`slosh check`: the case with every value filled in, as the core will run it, on stdout; why
    each `auto` switch went its way, the pre-run report's warnings and the size estimate, on stderr."""
    from ..theory.pre_run_checks import pre_run_warnings, warning_line

    warnings = [warning_line(w) for w in pre_run_warnings(case)]
    try:
        from .. import _core
    except ImportError as e:
        print(yaml.safe_dump(case.resolved(), sort_keys=False), end="")
        print(f"warning: the compiled solver slosh._core cannot be loaded ({e}): the physics and solver "
              "values it fills in are left null", file=sys.stderr)  # fmt: skip
        print(*warnings, size_line(case), sep="\n", file=sys.stderr)
        return EXIT_OK
    from ..scene import SWITCHES, build_scene, resolved_case, threads_warning

    scene = build_scene(case, _core.default_params())
    print(yaml.safe_dump(resolved_case(case, scene), sort_keys=False), end="")
    for key in SWITCHES:
        if scene.models[key]["setting"] == "auto":
            print(f"physics.{key}: {scene.models[key]['why']}", file=sys.stderr)
    capped = threads_warning(scene)
    if capped is not None:
        print(capped, file=sys.stderr)
    print(*warnings, size_line(case), sep="\n", file=sys.stderr)
    return EXIT_OK


def _output(args: argparse.Namespace) -> int:
    """`slosh plot`, `slosh vtk`, `slosh export` and `slosh analyze`; the plotting and VTK libraries are
    imported only here."""
    from ..run.output import PLOTS_DIR
    from ..run.rundir import open_run
    from ..sweep.store import is_sweep

    if args.command == "plot" and is_sweep(args.run_dir):
        return _plot_sweep(args)
    if args.command == "analyze":
        from ..analysis.analyze import analyze_run
        from ..analysis.report import print_analysis

        print_analysis(analyze_run(args.run_dir, steady_tolerance=args.steady_tolerance), args.json)
        return EXIT_OK
    run = open_run(args.run_dir)
    if args.command == "vtk":
        from ..run.paraview import convert_run

        series = convert_run(run)
        print(f"wrote {len(run.snapshots)} frames into {series.path}", file=sys.stderr)
        return EXIT_OK
    if args.command == "export":
        from ..run.csv_export import export_csv
        from ..run.output import CSV_DIR

        written = export_csv(run, snapshots=args.snapshots)
        print(f"wrote {len(written)} files into {args.run_dir / CSV_DIR}", file=sys.stderr)
        return EXIT_OK
    from ..plot import plot_run

    written = plot_run(run, every=args.every, movie=args.movie, frame=args.frame, colour=args.colour)
    print(f"wrote {len(written)} files into {args.run_dir / PLOTS_DIR}", file=sys.stderr)
    return EXIT_OK


def _plot_sweep(args: argparse.Namespace) -> int:
    from ..plot import plot_sweep
    from ..run.output import PLOTS_DIR

    if args.every != 1 or args.movie is not None or args.frame != "earth" or args.colour != "phase":
        raise OutputError(
            f"{args.run_dir} is a sweep: --every, --movie, --frame and --color are for the snapshots of a run"
        )
    written = plot_sweep(args.run_dir)
    print(f"wrote {len(written)} files into {args.run_dir / PLOTS_DIR}", file=sys.stderr)
    return EXIT_OK


def _sweep(args: argparse.Namespace, base: Case) -> int:
    """`slosh sweep`: 0 when every point completed, 3 when one diverged or failed (rerun to resume)."""
    from ..sweep.cluster import Access
    from ..sweep.execute import run_sweep
    from ..sweep.grid import parse_vary

    axes = [parse_vary(text, base.source) for text in args.vary]
    out_dir = args.out if args.out is not None else Path("sweeps") / _slug(base.name)
    access = Access(args.tls_ca_file, args.tls_cert, args.tls_key, args.insecure)
    result = run_sweep(base, axes, out_dir, args.scheduler, args.workers, args.steady_tolerance, access)
    counts = ", ".join(f"{n} {status}" for status, n in sorted(result.statuses.items()))
    print(f"sweep: {counts} ({result.skipped} finished before); results in {result.results}", file=sys.stderr)
    if set(result.statuses) == {"completed"}:
        return EXIT_OK
    print("error: not every point completed; run the same command again to rerun the failed ones", file=sys.stderr)
    return EXIT_DIVERGED


def _cases(args: argparse.Namespace) -> int:
    """`slosh cases`: one line per built-in case, its name and its title; `slosh cases copy`."""
    if args.cases_action == "copy":
        target = copy_builtin(args.name, args.dir, args.overwrite)
        print(f"wrote {target}", file=sys.stderr)
        return EXIT_OK
    names = builtin_names()
    width = max(map(len, names))
    for name in names:
        print(f"{name:<{width}}  {builtin_title(name)}")
    return EXIT_OK


def _schema(args: argparse.Namespace) -> int:
    """`slosh schema`: the case file's JSON Schema, or with --markdown its reference, on stdout."""
    schema = Case.model_json_schema()
    if args.markdown:
        from ..case.reference import reference_markdown

        print(reference_markdown(schema), end="")
    else:
        print(json.dumps(schema, indent=2))
    return EXIT_OK


def _validate(args: argparse.Namespace) -> int:
    from ..validation.suite import validate

    command = " ".join(["slosh", *sys.argv[1:]]) if sys.argv[1:2] == ["validate"] else "slosh validate"
    rows = validate(
        args.out, args.quick, args.only, args.report, command, echo=lambda line: print(line, file=sys.stderr)
    )
    failed = sum(r["status"] != "ok" for r in rows)
    print(f"{len(rows)} runs, {failed} without a result (recorded); results in {args.out}", file=sys.stderr)
    return EXIT_OK


def main(argv: list[str] | None = None) -> int:
    """Entry point of the `slosh` console script; returns the exit code."""
    args = _parser().parse_args(argv)
    try:
        if args.command in ("plot", "vtk", "export", "analyze"):
            return _output(args)
        if args.command == "validate":
            return _validate(args)
        if args.command == "cases":
            return _cases(args)
        if args.command == "schema":
            return _schema(args)
        case = _load(args)
        if args.command in ("check", "run", "sweep"):
            issues = size_issues(case, args.max_particles)
            if issues:
                raise CaseError(case.source, issues)
        if args.command == "check":
            return _check(case)
        if args.command == "modes":
            from .modes_report import print_modes

            print_modes(case, args.modes, args.damping, args.json)
            return EXIT_OK
        if args.command == "sweep":
            return _sweep(args, case)
        return _run(args, case)
    except CaseError as e:
        print(e, file=sys.stderr)
        return EXIT_INPUT
    except (OutputError, ClusterError) as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader stopped early (`| head`): what it took was printed; the rest goes nowhere, so
        # that the interpreter's last flush at exit does not fail too.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
