"""The cost of load probes and per-step pressure statistics (issue 18), in one process on the
benchmark tank of run_tank.py (24,919 particles): the mean wall time of a step, of one load-probe
reading (the core's wall forces and the sums over the parts) and of one step's reading of a `max`
sensor, each repeated and interleaved so that the machine's drift falls on all alike. A load probe
is read once per sample, so its cost per step is its reading over the steps per sample; a `max`
sensor is read every step.

    python benchmarks/loads_cost.py [--rounds N] [--threads N]
"""

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

from run_tank import CASE
from slosh import _core, load_case
from slosh.run.probes import ProbeSet
from slosh.run.runner import simulation_of
from slosh.scene import build_scene

PROBES = """\
  - {name: L, kind: load, parts: [left, right, bottom, roof]}
  - {name: P_peak, kind: pressure, x_m: 0.0, y_m: 0.01, size_m: 0.01, statistic: max}
"""


def timed(action, repeats: int) -> float:
    """Mean wall seconds of `action()` over `repeats` calls."""
    start = time.perf_counter()
    for _ in range(repeats):
        action()
    return (time.perf_counter() - start) / repeats


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5, help="interleaved rounds (default 5)")
    parser.add_argument("--threads", type=int, default=0, help="worker threads (0: all cores)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "tank.yaml"
        path.write_text(CASE % {"end": 1.0} + PROBES)
        case = load_case(path, [f"solver.threads={args.threads}"])
    scene = build_scene(case, _core.default_params())
    sim, tank = simulation_of(case, scene)
    n = tank["kind"].shape[0]
    probes = ProbeSet(
        case.probes, case.resolution.spacing_m, tank["position"], tank["kind"], tank["phase"], scene.phases, case,
        sim.wall_faces(),
    )  # fmt: skip
    sim.advance(steps=5)  # past the first solves
    due = [True, False, False]  # the load probe only
    rows = []
    for _ in range(args.rounds):
        step = timed(lambda: sim.advance(steps=1), 5)
        load = timed(lambda: probes.sample(sim.position, sim.kind, sim.pressure, sim.phase, due, sim.wall_forces), 10)
        sensor = timed(lambda: probes.observe(sim.position, sim.kind, sim.pressure, sim.phase), 50)
        rows.append((step, load, sensor))
    step, load, sensor = (statistics.median(column) for column in zip(*rows, strict=True))
    dt = sim.advance(steps=1)["dt_s"]
    per_sample = max(1.0, case.time.probe_interval_s / dt)
    print(f"particles {n}; medians over {args.rounds} rounds")
    print(
        f"step {1e3 * step:.2f} ms (dt {1e3 * dt:.2f} ms: {per_sample:.1f} steps per {case.time.probe_interval_s} s sample)"
    )
    print(f"load probe reading {1e3 * load:.3f} ms: {100 * load / per_sample / step:.2f}% per step at that interval, "
          f"{100 * load / step:.2f}% if read every step")  # fmt: skip
    print(f"max sensor reading {1e3 * sensor:.3f} ms: {100 * sensor / step:.2f}% per step")


if __name__ == "__main__":
    sys.exit(main())
