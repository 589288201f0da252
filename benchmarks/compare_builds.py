"""Bitwise comparison of two builds of slosh on every case file.

A redesign that must not change behaviour (issue 17) is checked by running each file in `cases/`
for a short end time on the build before and the build after, on the same thread count, and
comparing what the runs wrote:

- `probes.parquet`, `diagnostics.parquet` and every snapshot: every column, value by value and bit
  by bit (NaN equal to NaN), and the schema's metadata;
- `checkpoint.npz`: every array but the wall time;
- `run.json`: every field but those that time the run or name the installation (`wall_s`,
  `phase_seconds`, `version`, `core_version`, `case_file`).

Usage, each build installed into its own environment:

    python benchmarks/compare_builds.py record --python BEFORE_ENV/bin/python --out runs/before
    python benchmarks/compare_builds.py record --python AFTER_ENV/bin/python --out runs/after
    python benchmarks/compare_builds.py compare runs/before runs/after

`compare` prints one line per case and exits 1 if any output differs.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

ROOT = Path(__file__).resolve().parents[1]
RUN_JSON_IGNORED = {"wall_s", "phase_seconds", "version", "core_version", "case_file"}
"""run.json fields that time the run or name the installation: they differ between any two runs."""
CHECKPOINT_IGNORED = {"wall_s"}
SNAPSHOTS_PER_RUN = 5
"""Snapshots taken over the short run, so that the state is compared along the way, not only at the end."""


def record(python: str, out: Path, end_time_s: float, threads: int, cases: list[Path]) -> None:
    """Runs every case with the interpreter `python` into out/<case file stem>."""
    for case in cases:
        target = out / case.stem
        command = [
            python, "-m", "slosh", "run", str(case),
            "--end-time", repr(end_time_s),
            "--threads", str(threads),
            "--set", f"time.snapshot_interval_s={end_time_s / SNAPSHOTS_PER_RUN!r}",
            "--out", str(target),
        ]  # fmt: skip
        done = subprocess.run(command, capture_output=True, text=True, check=False)
        status = json.loads((target / "run.json").read_text()).get("status") if (target / "run.json").exists() else None
        print(f"{case.stem}: exit {done.returncode}, {status}")
        if done.returncode != 0 and status is None:
            sys.exit(f"{case.stem} did not run:\n{done.stderr[-2000:]}")


def same_array(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal shape, dtype and bits (so NaN equals NaN and -0.0 differs from 0.0)."""
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype == object:
        return a.tolist() == b.tolist()
    return a.tobytes() == b.tobytes()


def parquet_differences(a: Path, b: Path) -> list[str]:
    """The columns (and the metadata) in which two Parquet files differ."""
    ta, tb = pq.read_table(a), pq.read_table(b)
    if ta.schema.names != tb.schema.names:
        return [f"columns {ta.schema.names} against {tb.schema.names}"]
    found = [name for name in ta.schema.names if not same_array(ta.column(name).to_numpy(), tb.column(name).to_numpy())]
    if (ta.schema.metadata or {}) != (tb.schema.metadata or {}):
        found.append("schema metadata")
    return found


def case_differences(a: Path, b: Path) -> list[str]:
    """Every output of one case that differs between the run folders a and b."""
    found: list[str] = []
    names_a = sorted(p.relative_to(a).as_posix() for p in a.rglob("*") if p.is_file())
    names_b = sorted(p.relative_to(b).as_posix() for p in b.rglob("*") if p.is_file())
    if names_a != names_b:
        found.append(f"files {sorted(set(names_a) ^ set(names_b))} in one run only")
    for name in sorted(set(names_a) & set(names_b)):
        fa, fb = a / name, b / name
        if name.endswith(".parquet"):
            found += [f"{name}: {what}" for what in parquet_differences(fa, fb)]
        elif name.endswith(".npz"):
            za, zb = np.load(fa), np.load(fb)
            keys = (set(za.files) | set(zb.files)) - CHECKPOINT_IGNORED
            found += [
                f"{name}: {k}"
                for k in sorted(keys)
                if k not in za.files or k not in zb.files or not same_array(za[k], zb[k])
            ]
        elif name == "run.json":
            ja, jb = json.loads(fa.read_text()), json.loads(fb.read_text())
            keys = (set(ja) | set(jb)) - RUN_JSON_IGNORED
            found += [f"run.json: {k}" for k in sorted(keys) if ja.get(k) != jb.get(k)]
        elif fa.read_bytes() != fb.read_bytes():
            found.append(name)
    return found


def compare(before: Path, after: Path) -> int:
    """Prints each case's verdict; the number of cases whose outputs differ."""
    cases = sorted(p.name for p in before.iterdir() if (p / "run.json").exists())
    missing = sorted(p.name for p in after.iterdir() if (p / "run.json").exists() and p.name not in cases)
    failures = len(missing)
    for name in missing:
        print(f"{name}: only in {after}")
    for name in cases:
        found = case_differences(before / name, after / name) if (after / name).exists() else [f"not in {after}"]
        print(f"{name}: {'identical' if not found else 'DIFFERS in ' + ', '.join(found[:8])}")
        failures += bool(found)
    return failures


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    rec = sub.add_parser("record", help="run every case file with one build")
    rec.add_argument("--python", default=sys.executable, help="interpreter of the build (default: this one)")
    rec.add_argument("--out", type=Path, required=True)
    rec.add_argument("--end-time", type=float, default=0.3, help="simulated seconds per case (default 0.3)")
    rec.add_argument("--threads", type=int, default=1, help="thread count, the same for both builds (default 1)")
    rec.add_argument("--cases", type=Path, nargs="*", default=sorted((ROOT / "cases").glob("*.yaml")))
    cmp = sub.add_parser("compare", help="compare two recorded sets")
    cmp.add_argument("before", type=Path)
    cmp.add_argument("after", type=Path)
    args = parser.parse_args(argv)
    if args.command == "record":
        record(args.python, args.out, args.end_time, args.threads, args.cases)
        return 0
    failures = compare(args.before, args.after)
    print(f"{failures} case(s) differ" if failures else "every case identical")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
