"""One RAO point per probe: first-harmonic amplitude over the excitation amplitude, and its phase.

    python examples/rao_point.py RUN_DIR [STEADY_TOLERANCE]

Uses `slosh.analysis.analyze_run` (the same numbers as `slosh analyze RUN_DIR`). The phase
is the probe's lead over the excitation: x = c + a sin(omega t + phase_e + phase). Run a
sweep of omega, one run each, and collect these points to draw the RAO curve against
omega / omega_1 (`slosh modes CASE` gives omega_1); a coarse run's noisy probes may need a
looser steady tolerance than the default 0.05.
"""

import sys
from pathlib import Path

from slosh.analysis.analyze import analyze_run
from slosh.analysis.signals import STEADY_TOLERANCE

run_dir = Path(sys.argv[1])
tolerance = float(sys.argv[2]) if len(sys.argv) > 2 else STEADY_TOLERANCE
report = analyze_run(run_dir, steady_tolerance=tolerance)
excitation = report["excitation"]
if excitation["omega_rad_s"] is None:
    sys.exit(f"{run_dir}: no harmonic excitation ({excitation['note']}), no RAO")
unit = excitation["amplitude_unit"]
print(f"{excitation['dof']} {excitation['amplitude']:g} {unit} at {excitation['omega_rad_s']:g} rad/s")
for name, probe in report["probes"].items():
    first = probe["first_harmonic"]
    if first is None:
        print(f"{name}: not steady, no RAO point")
        continue
    rao = first["amplitude"] / excitation["amplitude"]
    print(
        f"{name}: RAO {rao:.9g} {probe['unit']}/{unit}, phase {first['phase_rad']:+.4f} rad, "
        f"steady from {probe['steady_from_s']:.3f} s"
    )
