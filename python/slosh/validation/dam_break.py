"""Dam break: the surge front of a collapsing column against Martin & Moyce (1952), docs/theory.md 3.1.

The set-up of `cases/dam_break.yaml`: a water column a = 0.146 m wide and 2a high against the
left wall of a tank 4a long, Martin & Moyce's column of aspect ratio n^2 = 2. The front Z = x / a
is compared with their Table 2 against T = t sqrt(2 g / a) over WINDOW_T, where the front has
left the start-up (the experiment's gate opens slower than a column released at once) and has
not yet reached the far wall (T = 3.2).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ..case import GRAVITY_M_S2, Case, gravity_or_default
from .results import detail
from .spec import Check, Measurement, Run, probe_log, snapshots

COLUMN_M = 0.146
"""Column width a, m."""
MARTIN_MOYCE_T = (0.41, 0.84, 1.19, 1.43, 1.63, 1.83, 1.98, 2.20, 2.32, 2.51, 2.65, 2.83, 2.98, 3.11, 3.33)
MARTIN_MOYCE_Z = (1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67, 3.89, 4.11)
"""Martin & Moyce (1952), Table 2, n^2 = 2: surge front Z = x / a against T = t sqrt(2 g / a)."""
WINDOW_T = (1.0, 2.5)
"""The stretch of T compared."""
END_S = 0.25
"""T = 2.65: past the window."""


def scene(spacing_m: float) -> dict:
    a = COLUMN_M
    return {
        "name": "dam break",
        "tank": {"length_m": 4 * a, "height_m": 2.4 * a},
        "blocks": [{"fluid": "water", "x_m": [0.0, a], "y_m": [0.0, 2 * a]}],
        "resolution": {"spacing_m": spacing_m},
        "time": {"end_s": END_S, "probe_interval_s": 0.005, "snapshot_interval_s": END_S},
        "probes": [{"name": "front", "kind": "front"}],
    }


def front_errors(
    t_s: np.ndarray, front_m: np.ndarray, column_m: float, g: float = GRAVITY_M_S2
) -> dict[str, np.ndarray]:
    """T, Z and the relative error of Z against Martin & Moyce (interpolated in T) over WINDOW_T."""
    T = t_s * math.sqrt(2 * g / column_m)
    Z = front_m / column_m
    inside = (WINDOW_T[0] <= T) & (WINDOW_T[1] >= T)
    expected = np.interp(T[inside], MARTIN_MOYCE_T, MARTIN_MOYCE_Z)
    return {"T": T[inside], "Z": Z[inside], "expected": expected, "error": Z[inside] / expected - 1}


def arrival_lags(
    t_s: np.ndarray, front_m: np.ndarray, column_m: float, g: float = GRAVITY_M_S2
) -> dict[str, np.ndarray]:
    """For each of Martin & Moyce's lines Z_k the front reached: T_k minus the T at which it first got there.

    Martin & Moyce read the time at which the front crossed fixed lines a quarter inch apart (their
    Z are multiples of 1/9), so the comparison in time is the one their table makes. A lag that is
    the same on every line is a shift of the start, not an error of the surge's speed. The front
    is taken as the furthest it has been (spray left out by the probe); the crossing time is
    interpolated linearly between the two samples around it.
    """
    T = t_s * math.sqrt(2 * g / column_m)
    reached = np.maximum.accumulate(np.nan_to_num(front_m / column_m, nan=0.0))
    lines, lags = [], []
    for t_k, z_k in zip(MARTIN_MOYCE_T, MARTIN_MOYCE_Z, strict=True):
        after = int(np.searchsorted(reached, z_k))
        if after == len(reached):
            break
        if after == 0:
            crossing = T[0]
        else:
            z0, z1 = reached[after - 1], reached[after]
            crossing = T[after - 1] + (T[after] - T[after - 1]) * (z_k - z0) / (z1 - z0)
        lines.append(z_k)
        lags.append(t_k - crossing)
    return {"Z": np.array(lines), "lag_T": np.array(lags)}


def energy_ratio(out_dir: Path, column_m: float = COLUMN_M, g: float = GRAVITY_M_S2) -> dict[str, np.ndarray]:
    """T and the fluid's kinetic energy over the potential energy it has released, frame by frame.

    Before the surge meets the far wall nothing but viscosity should take energy out, and nothing
    puts any in, so the ratio of an incompressible inviscid column stays at or below 1. Every
    particle of one fluid has the same mass, which cancels. Frames before any release are left out.
    """
    t, kinetic, released = [], [], []
    first_y = None
    for frame in snapshots(out_dir):
        fluid = frame["kind"] == 0
        y, u, v = frame["y_m"][fluid], frame["u_m_s"][fluid], frame["v_m_s"][fluid]
        first_y = y.sum() if first_y is None else first_y
        t.append(frame["t_s"][0])
        kinetic.append(0.5 * np.sum(u * u + v * v))
        released.append(g * (first_y - y.sum()))
    t, kinetic, released = np.array(t), np.array(kinetic), np.array(released)
    moving = released > 0
    return {"T": t[moving] * math.sqrt(2 * g / column_m), "ratio": kinetic[moving] / released[moving]}


def runs(quick: bool) -> list[Run]:
    columns = (10, 15) if quick else (10, 20, 30)
    return [Run("dam_break", COLUMN_M / n, f"a/{n}", END_S) for n in columns]


def measure(out_dir: Path, case: Case) -> Measurement:
    """The front's relative error of largest magnitude over WINDOW_T; the arrival lags in `detail`."""
    log = probe_log(out_dir)
    g = gravity_or_default(case.physics.gravity_m_s2)
    front = front_errors(log["t_s"], log["front"], COLUMN_M, g)
    k = int(np.argmax(np.abs(front["error"])))
    lags = arrival_lags(log["t_s"], log["front"], COLUMN_M, g)
    facts = {
        "T": float(front["T"][k]),
        "rms_error": float(np.sqrt(np.mean(front["error"] ** 2))),
        "arrival_lag_T": {f"{z:.2f}": float(lag) for z, lag in zip(lags["Z"], lags["lag_T"], strict=True)},
    }
    return Measurement(float(front["Z"][k]), float(front["expected"][k]), float(front["error"][k]), facts)


def lag_notes(series: list[dict[str, Any]]) -> list[str]:
    """The report's table of arrival lags, one row per run of the spacing series that gave them."""
    measured = [(r["resolution"], lags) for r in series if (lags := detail(r).get("arrival_lag_T"))]
    if not measured:
        return []
    z = list(dict.fromkeys(k for _, lags in measured for k in lags))
    return [
        "Arrival lag on each of Martin & Moyce's lines: the table's T less the T at which the run's front "
        "first crossed the line (`arrival_lags`). A lag the same on every line is a shift of the start, not an "
        "error of the surge's speed.",
        "",
        "| resolution | " + " | ".join(f"Z = {k}" for k in z) + " |",
        "|---" * (len(z) + 1) + "|",
        *(
            f"| {name} | " + " | ".join(f"{lags[k]:+.2f}" if k in lags else "-" for k in z) + " |"
            for name, lags in measured
        ),
    ]


CHECK = Check(
    "dam_break",
    "Dam break",
    f"surge front x / a, worst over T = {WINDOW_T[0]}-{WINDOW_T[1]}",
    "Martin & Moyce (1952), Table 2",
    0.10,
    runs,
    lambda run: scene(run.spacing_m),
    measure,
    lag_notes,
)
