"""`slosh analyze`: the report of `slosh.analysis.analyze`, as a table or JSON.

The table's columns are as wide as their widest cell. A value a probe lacks reads `-[k]`, and
footnote [k] under the table says why (the probe's `missing`), each reason once.
"""

from __future__ import annotations

import json
import math
from typing import Any

COLUMNS = (
    ("probe", "<"), ("quantity", "<"), ("unit", "<"), ("dominant omega rad/s (amplitude)", "<"),
    ("decay omega", ">"), ("zeta", ">"), ("steady s", ">"), ("1st harm.", ">"), ("phase rad", ">"),
    ("peak", ">"), ("at s", ">"),
)  # fmt: skip
"""The table's columns: heading and alignment (text left, numbers right)."""


def print_analysis(report: dict[str, Any], as_json: bool) -> None:
    if as_json:
        print(json.dumps(report, indent=2))
        return
    print(_excitation_line(report["excitation"]))
    notes: dict[str, int] = {}
    rows = [[heading for heading, _ in COLUMNS]]
    rows += [_row(name, p, notes) for name, p in report["probes"].items()]
    widths = [max(len(row[i]) for row in rows) for i in range(len(COLUMNS))]
    for row in rows:
        cells = (
            cell.ljust(w) if align == "<" else cell.rjust(w)
            for cell, w, (_, align) in zip(row, widths, COLUMNS, strict=True)
        )
        print(" ".join(cells).rstrip())
    for reason, k in notes.items():
        print(f"[{k}] {reason}")


def _row(name: str, p: dict[str, Any], notes: dict[str, int]) -> list[str]:
    """A probe's cells; each missing one `-[k]`, its reason added to `notes` (reason -> k) if new."""

    def missing(key: str) -> str:
        reason = p.get("missing", {}).get(key, "not a finite number")
        return f"-[{notes.setdefault(reason, len(notes) + 1)}]"

    def number(key: str, value: float | None, spec: str) -> str:
        return missing(key) if value is None or not math.isfinite(value) else format(value, spec)

    dominant = ", ".join(f"{d['omega_rad_s']:.4g} ({d['amplitude']:.3g})" for d in p["dominant"]) or missing("dominant")
    decay = p["free_decay"] or {}
    first, peak = p["first_harmonic"] or {}, p.get("peak") or {}
    return [
        name, p["quantity"], p["unit"], dominant,
        number("free_decay", decay.get("omega_rad_s"), ".4f"),
        number("free_decay", decay.get("damping_ratio"), ".4f"),
        number("steady_from_s", p["steady_from_s"], ".3f"),
        number("first_harmonic", first.get("amplitude"), ".4g"),
        number("first_harmonic", first.get("phase_rad"), "+.3f"),
        number("peak", peak.get("value"), ".4g"),
        number("peak", peak.get("t_s"), ".3f"),
    ]  # fmt: skip


def _excitation_line(e: dict[str, Any]) -> str:
    if e["dof"] is None:
        return f"excitation: none ({e['note']}); no first harmonics"
    line = (
        f"excitation: {e['dof']} {e['amplitude']:g} {e['amplitude_unit']} sin({e['omega_rad_s']:.6g} t + "
        f"{e['phase_rad']:g}); first harmonic x = c + a sin(omega t + phase + phase_rad)"
    )
    return f"{line}\n  ({e['note']})" if e["note"] else line
