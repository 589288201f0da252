"""A sweep's points as validated cases, so bad values stop the sweep before anything runs."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..case import Case
from ..case.size import size_issues
from ..errors import CaseError
from .grid import Axis, full_grid, overrides
from .ids import point_id
from .store import point_case


@dataclass(frozen=True)
class Point:
    """One run of a sweep: its id, its varied values and its case (solver.threads still unset)."""

    id: str
    parameters: dict[str, Any]
    case: Case


def plan_points(record: dict[str, Any], axes: list[Axis]) -> list[Point]:
    """The grid's points in order, repeats dropped; raises CaseError naming the `--vary` at fault."""
    points: dict[str, Point] = {}
    for parameters in full_grid(axes, record["case_file"]):
        try:
            case = point_case(record, parameters)
            too_large = size_issues(case)
            if too_large:
                raise CaseError(case.source, too_large)
        except CaseError as e:
            raise _blame_vary(e, parameters) from None
        key = point_id(parameters)
        points.setdefault(key, Point(key, parameters, case))
    return list(points.values())


def _blame_vary(error: CaseError, parameters: dict[str, Any]) -> CaseError:
    """The case's error as one of `--vary`: the option and value, then the field and reason."""
    where = " ".join(f"--vary {text}" for text in overrides(parameters))
    issues = [(f"{where}: {path}" if not path.startswith("--set") else where, reason) for path, reason in error.issues]
    return CaseError(error.file, issues)
