"""Time a 12-point RAO sweep of cases/three_layer_sway.yaml on the local Dask cluster against the
same points run one after another (each `slosh run` on all cores), both coarse and short.
Prints the core count, both wall times and their ratio.

    python benchmarks/sweep_rao.py [--spacing M] [--end-time S] [--omegas START:STOP:COUNT] [--workers N]
"""

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pyarrow.parquet as pq
from slosh.sweep.cluster import available_cores

CASE = Path(__file__).resolve().parent.parent / "cases" / "three_layer_sway.yaml"
OMEGA = "motion.0.omega_rad_s"


def timed(command: list[str]) -> float:
    """Run `command` (its output discarded, failure fatal) and return its wall time in seconds."""
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spacing", type=float, default=0.02, help="particle spacing, m (default 0.02)")
    parser.add_argument("--end-time", type=float, default=2.0, help="simulated seconds per point (default 2)")
    parser.add_argument("--omegas", default="2.5:6.5:12", help="the sweep's omega_rad_s range (default 2.5:6.5:12)")
    parser.add_argument("--workers", type=int, help="local cluster workers (default: slosh sweep's choice)")
    args = parser.parse_args()
    common = [str(CASE), "--spacing", str(args.spacing), "--end-time", str(args.end_time)]
    with tempfile.TemporaryDirectory() as tmp:
        sweep = Path(tmp) / "sweep"
        command = ["slosh", "sweep", *common, "--vary", f"{OMEGA}={args.omegas}", "--out", str(sweep)]
        sweep_s = timed(command + (["--workers", str(args.workers)] if args.workers else []))
        rows = pq.read_table(sweep / "results.parquet", columns=[OMEGA, "status", "threads", "wall_s"]).to_pylist()
        serial_s = serial_runs_s = 0.0
        for row in rows:
            run = Path(tmp) / "run"
            command = ["slosh", "run", *common, "--set", f"{OMEGA}={row[OMEGA]}", "--threads", "0", "--out", str(run)]
            serial_s += timed(command)
            serial_runs_s += json.loads((run / "run.json").read_text())["wall_s"]
    statuses = sorted({row["status"] for row in rows})
    cores = available_cores()
    print(f"{len(rows)} points ({', '.join(statuses)}), spacing {args.spacing} m, {args.end_time} s each")
    print(f"{cores} cores")
    points_s = sum(row["wall_s"] for row in rows)
    print(f"sweep on the local cluster: {sweep_s:.1f} s wall ({rows[0]['threads']} solver threads per point, "
          f"the points' own wall times {points_s:.1f} s in all)")  # fmt: skip
    print(f"one after another, all cores each: {serial_s:.1f} s wall (the runs' own {serial_runs_s:.1f} s)")
    print(f"ratio (one after another / sweep): {serial_s / sweep_s:.2f}")


if __name__ == "__main__":
    sys.exit(main())
