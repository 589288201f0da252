"""Deterministic point ids: the same parameters give the same id, in any sweep and on any machine."""

from __future__ import annotations

import hashlib
import json
from typing import Any

ID_HEX_DIGITS = 12
"""48 bits: a collision among a sweep's points is out of reach (about 1e-8 for 2,000 points)."""


def point_id(parameters: dict[str, Any]) -> str:
    """A short hash of the varied keys and their values (order-independent; 3 and 3.0 are the same value)."""
    canonical = {key: _canonical(value) for key, value in parameters.items()}
    text = json.dumps(canonical, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:ID_HEX_DIGITS]


def _canonical(value: Any) -> Any:
    if isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value
