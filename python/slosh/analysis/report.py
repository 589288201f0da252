"""`slosh analyze`: the report of `slosh.analysis.analyze`, as a table or JSON."""

from __future__ import annotations

import json
import math
from typing import Any


def print_analysis(report: dict[str, Any], as_json: bool) -> None:
    if as_json:
        print(json.dumps(report, indent=2))
        return
    print(_excitation_line(report["excitation"]))
    width = max([16, *(len(name) for name in report["probes"])])
    print(
        f"{'probe':<{width}} {'quantity':<9} {'unit':<5} {'dominant omega rad/s (amplitude)':<48} "
        f"{'decay omega':>11} {'zeta':>7} {'steady s':>9} {'1st harm.':>10} {'phase rad':>9} {'peak':>10} {'at s':>7}"
    )
    for name, p in report["probes"].items():
        dominant = ", ".join(f"{d['omega_rad_s']:.4g} ({d['amplitude']:.3g})" for d in p["dominant"]) or "-"
        decay = p["free_decay"] or {}
        first, peak = p["first_harmonic"] or {}, p.get("peak") or {}
        cells = [
            _number(decay.get("omega_rad_s"), ".4f", 11),
            _number(decay.get("damping_ratio"), ".4f", 7),
            _number(p["steady_from_s"], ".3f", 9),
            _number(first.get("amplitude"), ".4g", 10),
            _number(first.get("phase_rad"), "+.3f", 9),
            _number(peak.get("value"), ".4g", 10),
            _number(peak.get("t_s"), ".3f", 7),
        ]
        print(f"{name:<{width}} {p['quantity']:<9} {p['unit']:<5} {dominant:<48} {' '.join(cells)}")


def _excitation_line(e: dict[str, Any]) -> str:
    if e["dof"] is None:
        return f"excitation: none ({e['note']}); no first harmonics"
    line = (
        f"excitation: {e['dof']} {e['amplitude']:g} {e['amplitude_unit']} sin({e['omega_rad_s']:.6g} t + "
        f"{e['phase_rad']:g}); first harmonic x = c + a sin(omega t + phase + phase_rad)"
    )
    return f"{line}\n  ({e['note']})" if e["note"] else line


def _number(value: float | None, spec: str, width: int) -> str:
    text = "-" if value is None or not math.isfinite(value) else format(value, spec)
    return f"{text:>{width}}"
