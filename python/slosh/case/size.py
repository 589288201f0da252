"""The size of a case's problem before anything is built: its particle count and the memory a run
of it takes, so that a typo in the spacing is refused instead of taking a shared node down."""

from __future__ import annotations

import math
from pathlib import Path

from . import Case

MAX_PARTICLES = 5_000_000
"""The default limit on a run's particles (`--max-particles`)."""
BYTES_PER_PARTICLE = 3_000
"""Memory per particle, bytes: 2.4 kB measured on the 25k-particle benchmark tank (docs/benchmarks.md),
with a margin for the multigrid hierarchy of larger tanks."""
BASE_BYTES = 150_000_000
"""The interpreter with numpy, pyarrow and pydantic loaded, bytes (82 MB measured), with a margin."""
WALL_LAYERS = 4
"""Wall layers the estimate counts: the scene builds as many as its largest interaction radius
reaches, 4 at the default radii."""


def particle_estimate(case: Case) -> int:
    """The particles of the case's tank: its liquid (layers and blocks) and its walls' ring, one per
    spacing squared."""
    l0 = case.resolution.spacing_m
    length, height = case.tank.length_m, case.tank.height_m
    liquid = sum(layer.depth_m for layer in case.layers) * length
    liquid += sum((b.x_m[1] - b.x_m[0]) * (b.y_m[1] - b.y_m[0]) for b in case.blocks)
    ring = (length + 2 * WALL_LAYERS * l0) * (height + 2 * WALL_LAYERS * l0) - length * height
    baffles = sum(b.height_m * (b.thickness_m + 2 * WALL_LAYERS * l0) for b in case.tank.baffles)
    return math.ceil((min(liquid, length * height) + ring + baffles) / l0**2)


def memory_estimate(particles: int) -> int:
    """Bytes a run of `particles` takes."""
    return BASE_BYTES + BYTES_PER_PARTICLE * particles


def available_memory(meminfo: Path = Path("/proc/meminfo")) -> int | None:
    """The memory the machine has free for a new process, bytes (MemAvailable); None where unknown."""
    try:
        for line in meminfo.read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def size_issues(case: Case, max_particles: int = MAX_PARTICLES) -> list[tuple[str, str]]:
    """Why the case is too large to run here, naming both numbers; empty where it fits."""
    particles = particle_estimate(case)
    needed, free = memory_estimate(particles), available_memory()
    issues = []
    if particles > max_particles:
        issues.append(("resolution.spacing_m", f"about {particles:,} particles, above the limit of {max_particles:,} "
                                               "(--max-particles)"))  # fmt: skip
    if free is not None and needed > free:
        issues.append(("resolution.spacing_m", f"about {particles:,} particles need about {needed / 1e9:.1f} GB, "
                                               f"above the {free / 1e9:.1f} GB this machine has available"))  # fmt: skip
    return issues


def size_line(case: Case) -> str:
    """The estimate as `slosh check` prints it."""
    particles = particle_estimate(case)
    return f"estimate: about {particles:,} particles, about {memory_estimate(particles) / 1e6:,.0f} MB"
