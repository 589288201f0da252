"""The package's one error tree: `SloshError` and what derives from it.

The front-end's errors are defined here; the compiled core's (`InputError`, `DivergedError`) derive
from `SloshError` too and are exported from `slosh`, so `except slosh.SloshError` catches every
error slosh raises.
"""

from __future__ import annotations


class SloshError(Exception):
    """Base class of every error slosh raises."""


class CaseError(SloshError, ValueError):
    """A case file (or a command-line override of it) is invalid or asks for an unsupported feature.

    `issues` holds (field path, reason) pairs; the path is dotted, list items by index,
    e.g. ``layers.0.depth_m``.
    """

    def __init__(self, file: str, issues: list[tuple[str, str]]):
        self.file = file
        self.issues = issues
        super().__init__(str(self))

    def __str__(self) -> str:
        return "\n".join(f"error: {self.file}: {path}: {reason}" for path, reason in self.issues)


class OutputError(SloshError, ValueError):
    """A directory that is not a run directory, or output that cannot be made here (`slosh plot`, `slosh vtk`)."""


class ClusterError(SloshError, RuntimeError):
    """A sweep's Dask cluster cannot be reached, has no workers, or cannot be started (`slosh sweep`)."""


class UsageError(SloshError, ValueError):
    """A value handed to a function of the Python API that it cannot use (a stack without
    viscosities for the laminar damping, a probe naming a fluid the run does not have)."""
