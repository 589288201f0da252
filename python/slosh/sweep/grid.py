"""The points of a sweep: each `--vary KEY=SPEC` is an axis, several axes form their full grid.

KEY is a dotted case key, as for `--set`. SPEC is a list of YAML scalars, `3.0,3.4,3.8` or
`[3.0, 3.4, 3.8]`, or a range `start:stop:count` of `count` evenly spaced numbers with both
ends included (`1.2:2.6:15`).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import yaml

from ..errors import CaseError

SPEC_HELP = "expected KEY=SPEC, SPEC a list a,b,c or a range start:stop:count (count >= 2, both ends included)"

MAX_POINTS = 10_000
"""Most points a sweep may have, over all its axes: a typo such as 1:2:100000000 must not hang the
validation of a hundred million cases."""

RANGE_DIGITS = 12
"""Significant digits kept of a range's values: 1.2:2.6:15 gives 1.3, not 1.3000000000000003,
so that the values, their point ids and their `--set` text are the same on every machine."""


@dataclass(frozen=True)
class Axis:
    """One varied case key and its values, in the order given."""

    key: str
    values: tuple[Any, ...]


def parse_vary(text: str, source: str) -> Axis:
    """The axis of one `--vary KEY=SPEC`; raises CaseError naming the option."""
    key, sep, spec = text.partition("=")
    key, spec = key.strip(), spec.strip()
    where = f"--vary {text}"
    if not sep or not key or not spec:
        raise CaseError(source, [(where, SPEC_HELP)])
    values = _range(spec, where, source) if ":" in spec and not spec.startswith("[") else _list(spec, where, source)
    return Axis(key, values)


def _list(spec: str, where: str, source: str) -> tuple[Any, ...]:
    try:
        loaded = yaml.safe_load(spec if spec.startswith("[") else f"[{spec}]")
    except yaml.YAMLError as e:
        problem = getattr(e, "problem", e)
        raise CaseError(source, [(where, f"the values are not valid YAML ({problem}); {SPEC_HELP}")]) from None
    if not isinstance(loaded, list) or not loaded or any(isinstance(v, (list, dict)) or v is None for v in loaded):
        raise CaseError(source, [(where, SPEC_HELP)])
    return tuple(loaded)


def _range(spec: str, where: str, source: str) -> tuple[float, ...]:
    parts = [yaml.safe_load(p) if p.strip() else None for p in spec.split(":")]
    numbers = len(parts) == 3 and all(isinstance(p, (int, float)) and not isinstance(p, bool) for p in parts)
    if not numbers or not isinstance(parts[2], int) or parts[2] < 2:
        raise CaseError(source, [(where, f"{spec!r} is not a range: {SPEC_HELP}")])
    start, stop, count = parts
    if count > MAX_POINTS:
        raise CaseError(source, [(where, f"{count} values: a sweep has at most {MAX_POINTS} points")])
    return tuple(float(f"{v:.{RANGE_DIGITS}g}") for v in np.linspace(start, stop, count))


def full_grid(axes: Sequence[Axis], source: str) -> list[dict[str, Any]]:
    """Every combination of the axes' values, the first axis varying slowest; raises CaseError if a
    key is varied twice."""
    keys = [a.key for a in axes]
    twice = sorted({k for k in keys if keys.count(k) > 1})
    if twice:
        raise CaseError(source, [(f"--vary {twice[0]}", "the key is varied twice: give all its values in one --vary")])
    total = math.prod(len(a.values) for a in axes)
    if total > MAX_POINTS:
        where = " ".join(f"--vary {a.key}" for a in axes)
        raise CaseError(source, [(where, f"{total} points over the axes: a sweep has at most {MAX_POINTS}")])
    return [dict(zip(keys, values, strict=True)) for values in itertools.product(*(a.values for a in axes))]


def overrides(parameters: dict[str, Any]) -> list[str]:
    """The `dotted.key=value` overrides (as `--set` takes them) that make a point of the base case."""
    return [f"{key}={_yaml_scalar(value)}" for key, value in parameters.items()]


def _yaml_scalar(value: Any) -> str:
    # safe_dump round-trips through safe_load: 1e-06 is written 1.0e-06, a string 'on' stays quoted.
    return yaml.safe_dump(value).removesuffix("...\n").strip()
