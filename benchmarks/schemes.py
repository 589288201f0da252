"""Steps and wall time per simulated second of a case under the per-step scheme (before issue 16)
and the per-unit-time scheme (the default), the two alternated back to back on one machine.

    python benchmarks/schemes.py [CASE] [--spacing M] [--end-time S] [--repeat N] [--threads N]

CASE defaults to cases/three_layer_roll.yaml (the seed's case 1). Prints one row per run: the
scheme, particles, steps, mean dt, steps per simulated second, wall per simulated second, core-s
per simulated second (wall times the solver threads; wall is run.json's, the whole run) and the mean CG iterations per step.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCHEMES = ("per_step", "per_unit_time")


def run_once(case: Path, scheme: str, spacing: float | None, end: float, threads: int) -> dict:
    """One `slosh run` of `case` under `scheme`; its run.json with the command's wall time added."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        sets = [f"physics.stabilisation={scheme}", f"time.end_s={end}", "time.snapshot_interval_s=1000"]
        if spacing is not None:
            sets.append(f"resolution.spacing_m={spacing}")
        command = ["slosh", "run", str(case), "--out", str(out), "--threads", str(threads)]
        command += [arg for s in sets for arg in ("--set", s)]
        start = time.perf_counter()
        done = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if done.returncode != 0:
            raise SystemExit(f"{scheme}: slosh run exited {done.returncode}:\n{done.stderr}")
        record = json.loads((out / "run.json").read_text())
        record["command_wall_s"] = time.perf_counter() - start
        return record


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case", nargs="?", type=Path, default=ROOT / "cases" / "three_layer_roll.yaml")
    parser.add_argument("--spacing", type=float, default=None, help="particle spacing, m (default the case's)")
    parser.add_argument("--end-time", type=float, default=2.0, help="simulated seconds (default 2)")
    parser.add_argument("--repeat", type=int, default=2, help="alternations of the two schemes (default 2)")
    parser.add_argument("--threads", type=int, default=0, help="solver threads (0: all cores)")
    args = parser.parse_args()
    threads = args.threads or os.cpu_count() or 1
    print("scheme        particles  steps  mean dt ms  steps/sim-s  wall/sim-s  core-s/sim-s  CG/step")
    for _ in range(args.repeat):
        for scheme in SCHEMES:
            r = run_once(args.case, scheme, args.spacing, args.end_time, threads)
            wall = r["wall_s"]
            steps = r["steps"]
            print(
                f"{scheme:13s} {r['particles']['total']:9d} {steps:6d} {1e3 * args.end_time / steps:11.3f}"
                f" {steps / args.end_time:12.0f} {wall / args.end_time:11.1f} {threads * wall / args.end_time:13.1f}"
                f" {r['cg_iterations_mean']:8.1f}",
                flush=True,
            )


if __name__ == "__main__":
    sys.exit(main())
