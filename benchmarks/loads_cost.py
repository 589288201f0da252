"""The cost of load probes and per-step pressure statistics (issue 18): `slosh run` on the
benchmark tank of run_tank.py (24,919 particles) without them, with a load probe with every part,
and with a `max` pressure sensor read at every step, alternated back to back so that the machine's
drift falls on all three alike. Prints the run's wall seconds per step (run.json's wall_s over its
steps: the probes' time included) and each variant's ratio to the plain run of the same round.

    python benchmarks/loads_cost.py [--end-time S] [--rounds N] [--threads N]
"""

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from run_tank import CASE

VARIANTS = {
    "plain": "",
    "load probe": "  - {name: L, kind: load, parts: [left, right, bottom, roof]}\n",
    "max sensor": "  - {name: P_peak, kind: pressure, x_m: 0.0, y_m: 0.01, size_m: 0.01, statistic: max}\n",
}


def wall_per_step(case_text: str, threads: int) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        case = Path(tmp) / "tank.yaml"
        case.write_text(case_text)
        out = Path(tmp) / "out"
        command = ["slosh", "run", str(case), "--out", str(out), "--threads", str(threads)]
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
        record = json.loads((out / "run.json").read_text())
    return record["wall_s"] / record["steps"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--end-time", type=float, default=0.05, help="simulated seconds per run (default 0.05)")
    parser.add_argument("--rounds", type=int, default=3, help="alternations of the three variants (default 3)")
    parser.add_argument("--threads", type=int, default=0, help="worker threads (0: all cores)")
    args = parser.parse_args()
    base = CASE % {"end": args.end_time}
    ratios: dict[str, list[float]] = {name: [] for name in VARIANTS}
    for k in range(args.rounds):
        walls = {name: wall_per_step(base + extra, args.threads) for name, extra in VARIANTS.items()}
        for name, wall in walls.items():
            ratios[name].append(wall / walls["plain"])
        print(f"round {k + 1}: " + ", ".join(f"{name} {1e3 * wall:.1f} ms/step" for name, wall in walls.items()))
    for name, values in ratios.items():
        print(f"{name:12s} median ratio to plain {statistics.median(values):.4f} (rounds {', '.join(f'{v:.4f}' for v in values)})")


if __name__ == "__main__":
    sys.exit(main())
