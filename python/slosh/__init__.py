"""slosh: a 2-D multiphase MPS solver for layered-liquid sloshing.

The curated API: `load_case` reads and validates a case file, `run` runs it into an
output directory and returns a `RunResult` (its probe log, snapshots and run.json; `RunResult.open`
reads any run directory back, finished or not), `Simulation` is the compiled solver (imported on first use, so case
handling works without it), `__version__` the package version. Errors: `SloshError` is the
base of every error slosh raises; `CaseError` (a case file), `OutputError` (a folder the output
commands cannot use), and the core's `InputError` (a value the core refuses), `DivergedError`
(a run stopped on a physical failure), `BusyError` (a simulation read while another thread
advances it) and `InternalError` (a failure inside the core that must not happen: a bug; no
panic of the core reaches Python otherwise) derive from it.
"""

from typing import Any

from ._version import __version__
from .case import Case, load_case
from .errors import CaseError, OutputError, SloshError
from .run.runner import RunResult, run

__all__ = [
    "BusyError", "Case", "CaseError", "DivergedError", "InputError", "InternalError", "OutputError", "RunResult",
    "Simulation", "SloshError", "__version__", "load_case", "run",
]  # fmt: skip
_FROM_CORE = ("Simulation", "InputError", "DivergedError", "InternalError", "BusyError")


def __getattr__(name: str) -> Any:
    if name in _FROM_CORE:
        from . import _core

        return getattr(_core, name)
    raise AttributeError(f"module 'slosh' has no attribute {name!r}")
