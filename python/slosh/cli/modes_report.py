"""`slosh modes`: the linear modes and forced response of `slosh.theory.modes`, as tables or JSON."""

from __future__ import annotations

import json
from dataclasses import asdict

from ..case import Case, LoadProbe, Roll, Sway
from ..run.loads import about_point
from ..theory.damping import LAMINAR, laminar_damping_ratio
from ..theory.modes import DEFAULT_DAMPING, Mode, component_loads, natural_modes, probe_responses, stack


def modes_report(case: Case, modes: int, damping: float | str | None) -> dict:
    """{"modes": [...], "response": [...]}, every value SI (phase in degrees). `damping` is the forced
    response's modal damping ratio, or LAMINAR for each mode's own laminar ratio. Each response row
    carries the liquid's horizontal force on the tank under its component, `force_x_n_per_m`, and
    its moment, `moment_nm_per_m` (each {"amplitude", "phase_deg"}, tank frame), about a load
    probe's default centre (a rolling motion's centre, else the tank's); a load probe has a row
    of its own, without elevation, with the moment about its `about_m`."""
    layers = stack(case)
    rows = [
        {
            "n": m.n,
            "branch": m.branch,
            "omega_rad_s": m.omega_rad_s,
            "period_s": m.period_s,
            "shape": m.shape,
            "laminar_damping_ratio": laminar_damping_ratio(layers, m),
        }
        for m in natural_modes(layers, modes)
    ]
    zeta = DEFAULT_DAMPING if damping is None else damping

    def laminar(mode: Mode) -> float:
        return laminar_damping_ratio(layers, mode)

    modal_damping = laminar if zeta == LAMINAR else zeta
    components = {c.dof + str(k): c for k, c in enumerate(case.motion) if isinstance(c, (Sway, Roll))}
    default = about_point(LoadProbe(name="default", kind="load"), case)
    loads = {key: component_loads(case, c, default, modal_damping) for key, c in components.items()}
    key_of = {(c.dof, c.omega): key for key, c in components.items()}
    response = [
        asdict(r) | {"damping": zeta} | loads[key_of[(r.dof, r.omega_rad_s)]]
        for r in probe_responses(case, modal_damping)
    ]
    for probe in (p for p in case.probes if isinstance(p, LoadProbe)):
        response += [
            {"probe": probe.name, "interface": None, "x_m": None, "dof": c.dof, "omega_rad_s": c.omega,
             "amplitude_m": None, "phase_deg": None, "damping": zeta}
            | component_loads(case, c, about_point(probe, case), modal_damping)
            for c in components.values()
        ]  # fmt: skip
    return {"modes": rows, "response": response}


def print_modes(case: Case, modes: int, damping: float | str | None, as_json: bool) -> None:
    report = modes_report(case, modes, damping)
    if as_json:
        print(json.dumps(report, indent=2))
        return
    names = list(report["modes"][0]["shape"])
    print(f"{'n':>3} {'branch':>6} {'omega rad/s':>12} {'T s':>9} {'zeta_BL':>8}  shape ({', '.join(names)})")
    for m in report["modes"]:
        shape = ", ".join(f"{v:+.3f}" for v in m["shape"].values())
        print(
            f"{m['n']:>3} {m['branch']:>6} {m['omega_rad_s']:>12.4f} {m['period_s']:>9.4f} "
            f"{m['laminar_damping_ratio']:>8.4f}  {shape}"
        )
    if report["response"]:
        zeta = report["response"][0]["damping"]
        how = "each mode's zeta_BL" if zeta == LAMINAR else f"{zeta:g}"
        print(f"\nsteady response, damping ratio {how} (a sin(omega t + phase + phi)):")
        print(
            f"{'probe':<16} {'dof':<5} {'omega rad/s':>12} {'a mm':>10} {'phi deg':>9} {'F_x N/m':>10} {'phi deg':>9}"
        )
        for r in report["response"]:
            force, moment = r["force_x_n_per_m"], r["moment_nm_per_m"]
            elevation = (
                f"{'-':>10} {'-':>9}"
                if r["amplitude_m"] is None
                else f"{1e3 * r['amplitude_m']:>10.3f} {r['phase_deg']:>9.1f}"
            )
            print(
                f"{r['probe']:<16} {r['dof']:<5} {r['omega_rad_s']:>12.4f} {elevation} "
                f"{force['amplitude']:>10.4g} {force['phase_deg']:>9.1f} {moment['amplitude']:>10.4g} {moment['phase_deg']:>9.1f}"
            )
