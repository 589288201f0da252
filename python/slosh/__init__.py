"""slosh: a 2-D multiphase MPS solver for layered-liquid sloshing.

The curated API: `load_case` reads and validates a case file, `run` runs it into an
output directory, `Simulation` is the compiled solver (imported on first use, so case
handling works without it), `__version__` the package version.
"""

from typing import Any

from ._version import __version__
from .case import Case, load_case
from .errors import CaseError
from .runner import RunResult, run

__all__ = ["Case", "CaseError", "RunResult", "Simulation", "__version__", "load_case", "run"]


def __getattr__(name: str) -> Any:
    if name == "Simulation":
        from ._core import Simulation

        return Simulation
    raise AttributeError(f"module 'slosh' has no attribute {name!r}")
