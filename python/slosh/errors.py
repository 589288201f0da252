"""The errors of bad input: a case the front-end cannot run, a run directory the output commands cannot use."""

from __future__ import annotations


class CaseError(ValueError):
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


class OutputError(ValueError):
    """A directory that is not a run directory, or output that cannot be made here (`slosh plot`, `slosh vtk`)."""


class ClusterError(RuntimeError):
    """A sweep's Dask cluster cannot be reached, has no workers, or cannot be started (`slosh sweep`)."""
