"""Command-line overrides of a case: `dotted.key=value`, applied to the raw data before validation.

The value is read as a YAML scalar or flow list (`1.0e-6`, `on`, `[0.5, 0.0]`); list items
are addressed by index (`layers.0.depth_m=0.3`). Missing mappings on the way are created,
so `physics.gamma=0.02` works on a case without a `physics:` key.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any

import yaml

from ..errors import CaseError


def apply_overrides(data: dict[str, Any], overrides: Sequence[str], source: str) -> dict[str, Any]:
    """A copy of `data` with each `dotted.key=value` override applied in order; raises CaseError."""
    data = copy.deepcopy(data)
    for text in overrides:
        key, sep, raw = text.partition("=")
        where = f"--set {text}"
        if not sep or not key.strip():
            raise CaseError(source, [(where, "expected dotted.key=value")])
        try:
            value = yaml.safe_load(raw)
        except yaml.YAMLError as e:
            raise CaseError(source, [(where, f"the value is not valid YAML: {getattr(e, 'problem', e)}")]) from None
        _set(data, key.strip().split("."), value, source, where)
    return data


def _set(node: Any, parts: list[str], value: Any, source: str, where: str) -> None:
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                owner = ".".join(parts[:depth]) or "the case"
                raise CaseError(
                    source, [(where, f"{owner} has {len(node)} items; {part!r} is not one of their indices")]
                )
            index: int | str = int(part)
        elif isinstance(node, dict):
            index = part
            if not last and node.get(part) is None:
                node[part] = {}
        else:
            raise CaseError(source, [(where, f"{'.'.join(parts[:depth])} is a value, not a mapping or a list")])
        if last:
            node[index] = value
        else:
            node = node[index]
