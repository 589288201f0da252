"""Time `slosh run` on a tank of about 27,000 particles: the paper's two-layer
tank size (0.57 m long, 0.15 m of liquid, spacing 0.002 m). Single phase until
the multiphase models land. Prints ms per step, particle-steps per second, CG
iterations per step and the time per step phase from run.json.

    python benchmarks/run_tank.py [--end-time S] [--threads N]
"""

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CASE = """\
name: benchmark tank
tank: {length_m: 0.57, height_m: 0.30}
layers:
  - {fluid: water, depth_m: 0.15}
resolution: {spacing_m: 0.002}
time: {end_s: %(end)s, probe_interval_s: 0.01, snapshot_interval_s: 100.0}
probes:
  - {name: P_bottom, kind: pressure, x_m: 0.285, y_m: 0.01}
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--end-time", type=float, default=0.1, help="simulated seconds (default 0.1)")
    parser.add_argument("--threads", type=int, default=0, help="worker threads (0: all cores)")
    parser.add_argument(
        "--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
        help="a case override passed to slosh run, e.g. solver.ppe_preconditioner=jacobi",
    )  # fmt: skip
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        case = Path(tmp) / "tank.yaml"
        case.write_text(CASE % {"end": args.end_time})
        out = Path(tmp) / "out"
        command = ["slosh", "run", str(case), "--out", str(out), "--threads", str(args.threads)]
        command += [arg for override in args.overrides for arg in ("--set", override)]
        start = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - start
        record = json.loads((out / "run.json").read_text())
    steps = record["steps"]
    particles = record["particles"]["total"]
    step_seconds = sum(record["phase_seconds"].values())
    print(f"particles {particles}, steps {steps}, command wall {wall:.1f} s, stepping {step_seconds:.1f} s")
    print(
        f"ms per step {1e3 * step_seconds / steps:.2f}; particle-steps per second {particles * steps / step_seconds:.3g}"
    )
    print(f"CG iterations per step: mean {record['cg_iterations_mean']:.1f}, max {record['cg_iterations_max']}")
    for phase, seconds in record["phase_seconds"].items():
        print(f"  {phase:16s} {1e3 * seconds / steps:7.2f} ms/step")


if __name__ == "__main__":
    sys.exit(main())
