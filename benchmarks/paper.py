"""The seed paper's section 2 reproduced (Wen, Zhao & Wan 2021): its cases over its durations, the
counterparts of its Figs. 2-3 and 5-14, and each of its claims against our numbers, written to
docs/paper.md with the figures and a summary in docs/paper/.

    python benchmarks/paper.py run [--runs DIR] [--spacing M] [--only KEY ...]
    python benchmarks/paper.py report [--runs DIR] [--docs DIR]

`run` runs every case not yet completed in DIR (default runs/paper) one after another, each on
all cores; `report` reads them back (a run still going or killed is read up to its last sample).
Cases 1 and 2 run at `--spacing` (default 0.0125 m, 16 particles per 0.2 m layer; the seed's
figures are at 0.005 m), the violent case at 0.0125 m (its breaking shortens the step), the baffle
study at 0.02 m, the two-layer case at twice the seed's 0.002 m.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
from matplotlib import colormaps
from slosh import load_case, run
from slosh.analysis import signals
from slosh.case import Case
from slosh.plot.canvas import new_figure, save
from slosh.run.rundir import RunDir, open_run
from slosh.scene.motion import ramp_duration
from slosh.theory import interface_modes, modes, transient

ROOT = Path(__file__).resolve().parent.parent
CASES = ROOT / "cases"
THREE_LAYER_SPACING_M = 0.0125
VIOLENT_SPACING_M = 0.0125
TWO_LAYER_SPACING_M = 0.004
BAFFLE_SPACING_M = 0.02
MODE_COLUMNS = 40
"""Columns across the tank for the interface profiles (2.5 cm, two spacings at the default)."""
MODES = 5
"""Cosine modes of the interface profile reported (Fig. 9's first and third among them)."""
THEORY_DAMPING = 0.01
"""Modal damping ratio of the linear transient drawn beside the runs (`modes.DEFAULT_DAMPING`)."""
SNAPSHOT_COLUMNS = ["t_s", "x_m", "y_m", "phase", "kind"]


@dataclass(frozen=True)
class PaperCase:
    """One case of the seed's section 2: its case file, the changes from it, and what it is for."""

    key: str
    file: str
    title: str
    end_s: float
    overrides: tuple[str, ...] = ()
    spacing_m: float | None = None  # None: the three-layer spacing of the command line
    baffle_m: float | None = None
    snapshot_times_s: tuple[float, ...] = ()

    def case(self, spacing_m: float) -> Case:
        spacing = self.spacing_m or spacing_m
        overrides = [
            *self.overrides,
            f"resolution.spacing_m={spacing}",
            f"time.end_s={self.end_s}",
            "time.snapshot_interval_s=0.2",
        ]
        if self.baffle_m is not None:  # two spacings thick, as the case file's 0.01 m at 0.005 m
            overrides.append(f"tank.baffles.0.thickness_m={2 * spacing}")
        return load_case(CASES / self.file, overrides)


PAPER_CASES = [
    PaperCase("two_layer", "two_layer_xue.yaml", "two-layer sway (Figs. 2-3)", 20.0, snapshot_times_s=(4.0, 8.0, 12.0, 16.0), spacing_m=TWO_LAYER_SPACING_M),
    PaperCase("roll", "three_layer_roll.yaml", "case 1: roll 1 deg at 1.83 rad/s (Figs. 5, 7-9)", 90.0, snapshot_times_s=(30.0, 60.0, 84.0, 90.0)),
    PaperCase("sway", "three_layer_sway.yaml", "case 2: sway 0.01 m at 3.62 rad/s (Figs. 6-9)", 90.0, snapshot_times_s=(30.0, 60.0, 84.0, 90.0)),
    PaperCase("violent", "three_layer_violent.yaml", "violent: sway 0.04 m + roll 3 deg (Figs. 10-11)", 90.0, snapshot_times_s=(30.0, 60.0, 80.0, 90.0),
              spacing_m=VIOLENT_SPACING_M),
    PaperCase("roll3", "three_layer_roll.yaml", "roll 3 deg at 1.83 rad/s, no baffle (Figs. 13-14)", 60.0,
              ("motion.0.amplitude_deg=3.0", "name=three-layer roll 3 deg, no baffle"), BAFFLE_SPACING_M, snapshot_times_s=(60.0,)),
    *(
        PaperCase(f"baffle_{h}", f"three_layer_baffle_{h}.yaml", f"roll 3 deg, baffle 0.{h} m (Figs. 13-14)", 60.0,
                  spacing_m=BAFFLE_SPACING_M, baffle_m=int(h) / 1000, snapshot_times_s=(60.0,))
        for h in ("075", "225", "490")
    ),
]  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for name in ("run", "report"):
        p = sub.add_parser(name)
        p.add_argument(
            "--runs", type=Path, default=ROOT / "runs" / "paper", help="run directories (default runs/paper)"
        )
        p.add_argument("--spacing", type=float, default=THREE_LAYER_SPACING_M, help="three-layer spacing, m")
    sub.choices["run"].add_argument("--only", nargs="*", help="case keys to run (default all)")
    sub.choices["report"].add_argument("--docs", type=Path, default=ROOT / "docs", help="where paper.md and paper/ go")
    args = parser.parse_args()
    if args.command == "run":
        for pc in PAPER_CASES:
            if args.only and pc.key not in args.only:
                continue
            out = args.runs / pc.key
            if (out / "run.json").is_file() and json.loads((out / "run.json").read_text()).get("status") == "completed":
                continue
            run(pc.case(args.spacing), out)
    else:
        report(args.runs, args.docs, args.spacing)


# -- reading runs ---------------------------------------------------------------------------------


@dataclass
class Loaded:
    """A run of one paper case as the report uses it."""

    pc: PaperCase
    case: Case
    run: RunDir
    t: np.ndarray
    wall_s: float | None

    def probe(self, name: str) -> np.ndarray:
        return np.asarray(self.run.probes.column(name).to_numpy(zero_copy_only=False), dtype=float)

    @property
    def spacing_m(self) -> float:
        return self.case.resolution.spacing_m

    def snapshot_times(self) -> list[float]:
        """The case's snapshot times, scaled into the part of the run that exists."""
        scale = min(1.0, self.reached_s / self.pc.end_s)
        return [s * scale for s in self.pc.snapshot_times_s]

    @property
    def reached_s(self) -> float:
        return float(self.t[-1]) if self.t.size else 0.0

    def snapshot_near(self, t_s: float):
        """The snapshot table nearest `t_s`."""
        times = [float(pq.read_table(p, columns=["t_s"]).column(0)[0].as_py()) for p in self.run.snapshots]
        return pq.read_table(
            self.run.snapshots[int(np.argmin(np.abs(np.array(times) - t_s)))], columns=SNAPSHOT_COLUMNS
        )


def load(runs: Path, spacing_m: float) -> dict[str, Loaded]:
    out = {}
    for pc in PAPER_CASES:
        path = runs / pc.key
        if not (path / "run.json").is_file():
            continue
        r = open_run(path)
        if r.probes is None:
            continue
        case = pc.case(spacing_m)
        ran = r.record["case"]["resolution"]["spacing_m"]
        if ran != case.resolution.spacing_m:
            raise SystemExit(
                f"{path}: ran at spacing {ran} m, the report expects {case.resolution.spacing_m} m (--spacing)"
            )
        t = np.asarray(r.probes.column("t_s").to_numpy(), dtype=float)
        out[pc.key] = Loaded(pc, case, r, t, r.record.get("wall_s"))
    return out


# -- measures -------------------------------------------------------------------------------------


def window_max(t: np.ndarray, x: np.ndarray, start_s: float, end_s: float) -> float:
    """Largest |x| over [start_s, end_s]."""
    m = (t >= start_s) & (t <= end_s) & np.isfinite(x)
    return float(np.abs(x[m]).max()) if m.any() else math.nan


def first_harmonic(t: np.ndarray, x: np.ndarray, omega_rad_s: float, start_s: float, end_s: float) -> float:
    """Amplitude of the first harmonic at omega fitted over [start_s, end_s]: what a probe's spikes
    and the particles' jitter change least."""
    m = (t >= start_s) & (t <= end_s) & np.isfinite(x)
    return signals.harmonic_fit(t[m], x[m], omega_rad_s).amplitude if m.sum() > 8 else math.nan


def rms_after(t: np.ndarray, x: np.ndarray, start_s: float) -> float:
    m = (t >= start_s) & np.isfinite(x)
    return float(np.sqrt(np.mean(x[m] ** 2)))


def profile_modes(lr: Loaded, top_phase: int | None) -> tuple[np.ndarray, np.ndarray]:
    """Times and cosine-mode amplitudes (m, shape (frames, MODES)) of an interface through the run."""
    length = lr.case.tank.length_m
    rest = None
    times, amps = [], []
    for path in lr.run.snapshots:
        frame = pq.read_table(path, columns=SNAPSHOT_COLUMNS)
        x, phase, kind = (frame.column(c).to_numpy() for c in ("x_m", "phase", "kind"))
        h = interface_modes.interface_profile(x, phase, kind, top_phase, length, lr.spacing_m, MODE_COLUMNS)
        rest = h if rest is None else rest
        times.append(frame.column("t_s")[0].as_py())
        amps.append(interface_modes.cosine_modes(h - rest, MODES))
    return np.array(times), np.array(amps)


def overturned_history(lr: Loaded, top_phase: int) -> tuple[np.ndarray, np.ndarray]:
    """Times and overturned area (as a fraction of the layer under the interface) through the run."""
    length = lr.case.tank.length_m
    layer_area = lr.case.layers[top_phase].depth_m * length
    times, areas = [], []
    for path in lr.run.snapshots:
        f = pq.read_table(path, columns=SNAPSHOT_COLUMNS)
        x, y, phase, kind = (f.column(c).to_numpy() for c in ("x_m", "y_m", "phase", "kind"))
        a = interface_modes.overturned_area(
            x, y, phase, kind, top_phase, length, lr.spacing_m, MODE_COLUMNS, 2 * lr.spacing_m
        )
        times.append(f.column("t_s")[0].as_py())
        areas.append(a / layer_area)
    return np.array(times), np.array(areas)


def theory(lr: Loaded, x_m: float, damping: float) -> dict[str, np.ndarray]:
    return transient.transient_elevation(lr.case, x_m, lr.t, damping)


# -- figures --------------------------------------------------------------------------------------


def snapshots_figure(items: list[tuple[Loaded, float, str]], path: Path, columns: int = 2) -> Path:
    """Particle images coloured by phase, one panel per (run, time, label)."""
    rows = math.ceil(len(items) / columns)
    first = items[0][0]
    aspect = first.case.tank.height_m / first.case.tank.length_m
    figure = new_figure(5.0 * columns, 5.0 * aspect * rows + 0.6)
    for k, (lr, t_s, label) in enumerate(items):
        frame = lr.snapshot_near(t_s)
        axes = figure.add_subplot(rows, columns, k + 1)
        kind, phase = frame.column("kind").to_numpy(), frame.column("phase").to_numpy()
        palette = np.array([colormaps["tab10"](i) for i in range(10)] + [(0.55, 0.55, 0.55, 1.0)])
        colour = palette[np.where(kind == 0, phase, 10)]
        points_per_m = 4.6 * 72 / lr.case.tank.length_m  # the panel's width, about 4.6 in
        axes.scatter(
            frame.column("x_m").to_numpy(),
            frame.column("y_m").to_numpy(),
            s=(lr.spacing_m * points_per_m) ** 2,
            c=colour,
            linewidths=0,
        )
        axes.set(aspect="equal", title=f"{label}, t = {frame.column('t_s')[0].as_py():.1f} s", xticks=[], yticks=[])
    return save(figure, path)


def histories_figure(
    panels: list[tuple[str, list[tuple[np.ndarray, np.ndarray, str, str]]]], path: Path, ylabel: str
) -> Path:
    """Stacked time histories: panels of (title, [(t, y, label, style)])."""
    figure = new_figure(9.0, 2.2 * len(panels) + 0.4)
    axes = figure.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    for ax, (title, lines) in zip(axes, panels, strict=True):
        for t, y, label, style in lines:
            ax.plot(t, y, style, lw=0.8, label=label)
        ax.set(title=title, ylabel=ylabel)
        ax.legend(loc="upper left", fontsize=7, ncols=4)
    axes[-1].set_xlabel("t (s)")
    return save(figure, path)


# -- the report -----------------------------------------------------------------------------------


@dataclass
class Claim:
    figure: str
    claim: str
    measured: str
    agrees: bool | None  # None: not decidable from our runs

    def row(self) -> str:
        verdict = {True: "yes", False: "**no**", None: "n/a"}[self.agrees]
        return f"| {self.figure} | {self.claim} | {self.measured} | {verdict} |"


def report(runs: Path, docs: Path, spacing_m: float) -> None:
    figures = docs / "paper"
    figures.mkdir(parents=True, exist_ok=True)
    loaded = load(runs, spacing_m)
    claims: list[Claim] = []
    summary: dict[str, object] = {"spacing_m": spacing_m, "runs": {}}
    sections: list[str] = []
    for key, lr in loaded.items():
        summary["runs"][key] = {"reached_s": lr.reached_s, "end_s": lr.pc.end_s, "spacing_m": lr.spacing_m,
                                "particles": lr.run.record.get("particles"), "wall_s": lr.wall_s,
                                "status": lr.run.record.get("status")}  # fmt: skip
    if "two_layer" in loaded:
        sections.append(two_layer_section(loaded["two_layer"], figures, claims, summary))
    for key in ("roll", "sway"):
        if key in loaded:
            sections.append(three_layer_section(loaded[key], figures, claims, summary))
    if "violent" in loaded:
        sections.append(violent_section(loaded["violent"], loaded.get("roll"), figures, claims, summary))
    baffles = {k: loaded[k] for k in ("roll3", "baffle_075", "baffle_225", "baffle_490") if k in loaded}
    if baffles:
        sections.append(baffle_section(baffles, figures, claims, summary))
    summary["claims"] = [c.__dict__ for c in claims]
    (figures / "summary.json").write_text(json.dumps(summary, indent=2, default=float) + "\n")
    (docs / "paper.md").write_text(document(loaded, claims, sections, spacing_m, summary.get("findings", [])))


def mm(x: float) -> str:
    return f"{1e3 * x:.1f} mm"


def after_ramp(lr: Loaded) -> float:
    return ramp_duration(lr.case)


def two_layer_section(lr: Loaded, figures: Path, claims: list[Claim], summary: dict) -> str:
    """Figs. 2-3: snapshots, elevations at the walls and the middle, pressures on the right wall."""
    t, start = lr.t, after_ramp(lr)
    snap = snapshots_figure(
        [(lr, s, "two-layer") for s in lr.snapshot_times()], figures / "fig02_two_layer_snapshots.png"
    )
    probes = {
        name: lr.probe(name) for name in ("eta2_left", "eta1_middle", "eta3_right", "DW_left", "DW_middle", "DW_right")
    }
    x_of = {"left": 0.004, "middle": 0.285, "right": 0.566}
    lin = {side: theory(lr, x, THEORY_DAMPING) for side, x in x_of.items()}
    panels = [
        (
            f"free surface, {side}",
            [
                (t, probes[p], "MPS", "-"),
                (t, lin[side]["free_surface"], f"linear theory, zeta = {THEORY_DAMPING}", "--"),
            ],
        )
        for side, p in (("left", "eta2_left"), ("middle", "eta1_middle"), ("right", "eta3_right"))
    ] + [
        (
            f"diesel/water interface, {side}",
            [(t, probes[p], "MPS", "-"), (t, lin[side]["diesel/water"], "linear theory", "--")],
        )
        for side, p in (("left", "DW_left"), ("middle", "DW_middle"), ("right", "DW_right"))
    ]
    elev = histories_figure(panels, figures / "fig03_two_layer_elevations.png", "elevation (m)")
    pressures = {p: lr.probe(p) for p in ("P1", "P2", "P3")}
    dynamic = {p: v - np.nanmean(v[(t > 0) & (t < 0.2)]) for p, v in pressures.items()}
    pres = histories_figure([("dynamic pressure on the right wall", [(t, v, p, "-") for p, v in dynamic.items()])],
                            figures / "fig03_two_layer_pressures.png", "p - p(0) (Pa)")  # fmt: skip
    rms = {k: rms_after(t, v, start) for k, v in probes.items()}
    mid_ratio = rms["DW_middle"] / (0.5 * (rms["DW_left"] + rms["DW_right"]))
    fs_ratio = rms["eta1_middle"] / (0.5 * (rms["eta2_left"] + rms["eta3_right"]))
    late = (t > start) & np.isfinite(probes["DW_left"]) & np.isfinite(probes["DW_right"])
    corr = float(np.corrcoef(probes["DW_left"][late], probes["DW_right"][late])[0, 1])
    fs_late = (t > start) & np.isfinite(probes["eta2_left"]) & np.isfinite(probes["eta3_right"])
    corr_fs = float(np.corrcoef(probes["eta2_left"][fs_late], probes["eta3_right"][fs_late])[0, 1])
    omega = lr.case.motion[0].omega
    natural = modes.wave_modes(modes.stack(lr.case), 1)[0].omega_rad_s
    peaks = signals.dominant_frequencies(t[t > start], probes["eta2_left"][t > start], count=2)
    tones = sorted(p.omega_rad_s for p in peaks)
    beating = len(tones) == 2 and abs(tones[0] - natural) < 0.05 * natural and abs(tones[1] - omega) < 0.02 * omega
    vs_theory = {k: rms[p] / rms_after(t, lin[side][iface], start)
                 for k, p, side, iface in (("free surface, left", "eta2_left", "left", "free_surface"), ("interface, left", "DW_left", "left", "diesel/water"))}  # fmt: skip
    summary["two_layer"] = {"rms_m": rms, "middle_over_walls_interface": mid_ratio, "middle_over_walls_free_surface": fs_ratio,
                            "left_right_correlation_interface": corr, "left_right_correlation_free_surface": corr_fs,
                            "tones_rad_s": tones, "n1_natural_rad_s": natural, "rms_over_linear_theory": vs_theory}  # fmt: skip
    claims += [
        Claim(
            "3",
            "the interfacial elevation at the middle is much smaller than at the walls",
            f"RMS middle / walls after the ramp: interface {mid_ratio:.2f}, free surface {fs_ratio:.2f}",
            mid_ratio < 0.5,
        ),
        Claim(
            "3",
            "the left and right wall curves are anti-symmetric",
            f"correlation left/right: interface {corr:.2f}, free surface {corr_fs:.2f}",
            corr < -0.8,
        ),
        Claim(
            "3",
            "a beating is seen",
            f"two tones at the left wall: {', '.join(f'{w:.2f}' for w in tones)} rad/s (forcing {omega:.2f}, first free-surface mode "
            f"{natural:.2f}): beat period {2 * math.pi / abs(omega - natural):.1f} s",
            beating,
        ),
        Claim(
            "3",
            "MPS agrees well with the IVOF simulation and the experiment",
            "their series could not be retrieved; against linear theory (zeta = 0.01) the RMS ratio is "
            + ", ".join(f"{k} {v:.2f}" for k, v in vs_theory.items()),
            None,
        ),
    ]
    return (
        f"## Two-layer sloshing (section 2.1, Figs. 2-3)\n\n{lr.case.name}: {lr.pc.title}; spacing {lr.spacing_m} m "
        f"(the seed: 0.002 m), {lr.reached_s:.0f} s of {lr.pc.end_s:.0f} s.\n\n"
        f"![snapshots]({rel(snap)})\n\n![elevations]({rel(elev)})\n\n![pressures]({rel(pres)})\n"
    )


def rel(path: Path) -> str:
    return f"paper/{path.name}"


def three_layer_section(lr: Loaded, figures: Path, claims: list[Claim], summary: dict) -> str:
    """Figs. 5-9 for one of the two cases: snapshots, left-wall elevations against linear theory,
    and the cosine modes of the CW interface."""
    key, t, start = lr.pc.key, lr.t, after_ramp(lr)
    omega = lr.case.motion[0].omega
    period = 2 * math.pi / omega
    fig_snap = "fig05" if key == "roll" else "fig06"
    snap = snapshots_figure([(lr, s, key) for s in lr.snapshot_times()], figures / f"{fig_snap}_{key}_snapshots.png")
    names = {"FS_left": "free_surface", "CW_left": "cyclohexane/water", "WD_left": "water/dichloromethane"}
    probes = {p: lr.probe(p) for p in names}
    undamped = theory(lr, 0.01, 0.0)
    damped = theory(lr, 0.01, THEORY_DAMPING)
    hist = histories_figure(
        [
            (
                f"{p} ({iface})",
                [
                    (t, probes[p], "MPS", "-"),
                    (t, damped[iface], f"linear theory, zeta = {THEORY_DAMPING}", "--"),
                    (t, undamped[iface], "linear theory, inviscid", ":"),
                ],
            )
            for p, iface in names.items()
        ],
        figures / f"fig07_08_{key}_left_wall.png",
        "elevation (m)",
    )
    tm, amps = profile_modes(lr, top_phase=1)  # CW: the top of the water (phase 1)
    mode_fig = histories_figure(
        [
            (
                "cosine modes of the CW interface, a_n of cos(n pi x / L)",
                [(tm, amps[:, n], f"n = {n + 1}", "-") for n in range(MODES)],
            )
        ],
        figures / f"fig09_{key}_cw_modes.png",
        "a_n (m)",
    )
    end = lr.reached_s
    tail = max(start, end - 10 * period)
    mid_window = (max(start, end / 2 - 5 * period), end / 2 + 5 * period)
    late = {p: first_harmonic(t, v, omega, tail, end) for p, v in probes.items()}
    mid = {p: first_harmonic(t, v, omega, *mid_window) for p, v in probes.items()}
    late_theory = {p: first_harmonic(t, damped[i], omega, tail, end) for p, i in names.items()}
    late_inviscid = {p: first_harmonic(t, undamped[i], omega, tail, end) for p, i in names.items()}
    mode_rms = np.sqrt(np.mean(amps[tm >= tail] ** 2, axis=0)) if (tm >= tail).any() else np.full(MODES, math.nan)
    dominant = int(np.argmax(mode_rms)) + 1
    steady = {p: signals.steady_from(t[t > start], v[t > start], omega) for p, v in probes.items()}
    early_window = (start, start + 3 * period)
    early = {
        p: first_harmonic(t, probes[p], omega, *early_window) / first_harmonic(t, damped[i], omega, *early_window)
        for p, i in names.items()
    }
    summary[key] = {"late_max_m": late, "mid_max_m": mid, "late_max_linear_m": late_theory, "late_max_inviscid_m": late_inviscid,
                    "cw_mode_rms_m": mode_rms.tolist(), "steady_from_s": steady, "window_s": [tail, end],
                    "early_over_linear": early}  # fmt: skip
    finding = (
        f"{lr.pc.title.split(':')[0]}: over the three periods after the ramp ({early_window[0]:.0f}-{early_window[1]:.0f} s) the "
        "MPS first harmonic is "
        + ", ".join(f"{p[:2]} {v:.2f}" for p, v in early.items())
        + " of linear theory (zeta = "
        f"{THEORY_DAMPING}); over the last ten periods "
        + ", ".join(f"{p[:2]} {late[p] / late_theory[p]:.2f}" for p in names)
        + "."
    )
    summary.setdefault("findings", []).append(finding)
    fs, cw, wd = late["FS_left"], late["CW_left"], late["WD_left"]
    measured_vs_theory = ", ".join(
        f"{p[:2]} {mm(late[p])} / {mm(late_theory[p])} / {mm(late_inviscid[p])}" for p in names
    )
    if key == "roll":
        claims += [
            Claim(
                "7",
                "case 1: the free surface stays small while the CW and WD elevations are much larger",
                f"first-harmonic amplitude at the left wall over {tail:.0f}-{end:.0f} s: FS {mm(fs)}, CW {mm(cw)}, WD {mm(wd)}",
                cw > 3 * fs and wd > 3 * fs,
            ),
            Claim(
                "7",
                "case 1: the CW and WD elevations keep growing until t = 90 s (first mode)",
                f"CW / WD first harmonic over {mid_window[0]:.0f}-{mid_window[1]:.0f} s: {mm(mid['CW_left'])} / {mm(mid['WD_left'])}; over the last ten periods: {mm(cw)} / {mm(wd)} (linear theory from rest "
                f"peaks at {ramp_duration(lr.case) / 2 + math.pi / (modes.wave_modes(modes.stack(lr.case), 1)[1].omega_rad_s - omega):.0f} s)",
                cw > mid["CW_left"] and wd > mid["WD_left"],
            ),
        ]
    else:
        steady_text = ", ".join(f"{p[:2]} {'none' if s is None else f'{s:.0f} s'}" for p, s in steady.items())
        settled = all(s is not None and s <= 35.0 for s in steady.values())
        claims += [
            Claim(
                "7",
                "case 2: the free surface and the interfaces reach a steady state at about t = 30 s",
                f"first harmonic steady within 5% from: {steady_text}",
                settled,
            ),
            Claim(
                "7",
                "case 2: the free surface elevation is larger than the CW and WD elevations (third mode)",
                f"first-harmonic amplitude at the left wall over {tail:.0f}-{end:.0f} s: FS {mm(fs)}, CW {mm(cw)}, WD {mm(wd)}",
                fs > cw and fs > wd,
            ),
        ]
    expected_mode = 1 if key == "roll" else 3
    claims += [
        Claim(
            "9",
            f"{'case 1' if key == 'roll' else 'case 2'}: the CW interface takes mode {expected_mode}",
            "RMS of a_1..a_5 over the last ten periods: "
            + ", ".join(f"{1e3 * a:.1f}" for a in mode_rms)
            + f" mm: mode {dominant} dominates",
            dominant == expected_mode,
        ),
        Claim(
            "8",
            f"{'case 1' if key == 'roll' else 'case 2'}: the elevations agree with the experiment",
            f"the experiment's series could not be retrieved; first harmonic over the last ten periods, MPS / linear theory zeta = "
            f"{THEORY_DAMPING} / inviscid: {measured_vs_theory}",
            None,
        ),
    ]
    return (
        f"## {lr.pc.title}\n\n{lr.case.name}; spacing {lr.spacing_m} m, {lr.reached_s:.0f} s of {lr.pc.end_s:.0f} s. {finding}\n\n"
        f"![snapshots]({rel(snap)})\n\n![left wall]({rel(hist)})\n\n![CW modes]({rel(mode_fig)})\n"
    )


def violent_section(lr: Loaded, roll: Loaded | None, figures: Path, claims: list[Claim], summary: dict) -> str:
    """Figs. 10-11: snapshots, left-wall elevations, the CW modes and the overturned liquid."""
    t = lr.t
    snap = snapshots_figure([(lr, s, "violent") for s in lr.snapshot_times()], figures / "fig10_violent_snapshots.png")
    names = ("FS_left", "CW_left", "WD_left")
    probes = {p: lr.probe(p) for p in names}
    hist = histories_figure(
        [(p, [(t, probes[p], "MPS", "-")]) for p in names], figures / "fig11_violent_left_wall.png", "elevation (m)"
    )
    tm, amps = profile_modes(lr, top_phase=1)
    to, cw_over = overturned_history(lr, top_phase=1)
    _, wd_over = overturned_history(lr, top_phase=0)
    figure = histories_figure(
        [("cosine modes of the CW interface", [(tm, amps[:, n], f"n = {n + 1}", "-") for n in range(3)]),
         ("liquid on the wrong side of a broken interface (fraction of the layer below it)",
          [(to, cw_over, "CW", "-"), (to, wd_over, "WD", "-")])],
        figures / "fig10_violent_modes_breaking.png", "",
    )  # fmt: skip
    peak_modes = np.abs(amps).max(axis=0)
    first_break = next((float(a) for a, f in zip(to, cw_over, strict=True) if f > 0.01), None)
    largest = {p: window_max(t, v, 0.0, lr.reached_s) for p, v in probes.items()}
    roll_largest = {p: window_max(roll.t, roll.probe(p), 0.0, roll.reached_s) for p in names} if roll else None
    summary["violent"] = {"cw_mode_peak_m": peak_modes.tolist(), "cw_overturned_first_1pc_s": first_break,
                          "cw_overturned_max": float(cw_over.max()), "wd_overturned_max": float(wd_over.max()),
                          "largest_m": largest, "roll_largest_m": roll_largest}  # fmt: skip
    claims += [
        Claim("10", "the first, second and third modes of the CW interface are all observed",
              "largest |a_1|, |a_2|, |a_3|: " + ", ".join(mm(a) for a in peak_modes[:3]), bool(np.all(peak_modes[:3] > 0.2 * peak_modes.max()))),
        Claim("10", "the internal wave breaks at about t = 90 s",
              f"water over cyclohexane (overturned CW) first exceeds 1% of the water layer at "
              f"{'no time' if first_break is None else f'{first_break:.0f} s'}; largest {100 * cw_over.max():.1f}% (WD {100 * wd_over.max():.1f}%)",
              None if first_break is None and lr.reached_s < 85 else (first_break is not None and 70.0 <= first_break <= 95.0)),
        Claim("11", "the free surface and the interfaces all reach large elevations",
              "largest |elevation| at the left wall: " + ", ".join(f"{p[:2]} {mm(v)}" for p, v in largest.items())
              + ("" if roll_largest is None else "; case 1 (roll 1 deg): " + ", ".join(f"{p[:2]} {mm(v)}" for p, v in roll_largest.items())),
              None if roll_largest is None else all(largest[p] > roll_largest[p] for p in names)),
    ]  # fmt: skip
    return (
        f"## Violent bichromatic motion (section 2.3, Figs. 10-11)\n\n{lr.case.name}; spacing {lr.spacing_m} m, "
        f"{lr.reached_s:.0f} s of {lr.pc.end_s:.0f} s.\n\n![snapshots]({rel(snap)})\n\n![left wall]({rel(hist)})\n\n"
        f"![modes and breaking]({rel(figure)})\n"
    )


def sloshing(lr: Loaded, probe: str) -> np.ndarray:
    """A left-wall elevation less the tank-frame tilt of an interface kept level in the earth frame:
    eta + theta (x - x_c), x_c the middle of the liquid's compartment, the half tank left of the
    baffle where the baffle rises above the interface's rest height, else the whole tank. Under a
    3 deg roll that tilt alone is 25 mm at the wall of the whole tank, 13 mm at a half tank's:
    what a baffle cannot remove and the paper's "nearly horizontal" does not count."""
    meta = next(p for p in lr.case.probes if p.name == probe)
    rest = {"free_surface": sum(layer.depth_m for layer in lr.case.layers)}
    bottom = 0.0
    for lower, upper in zip(lr.case.layers, lr.case.layers[1:], strict=False):
        bottom += lower.depth_m
        rest[f"{upper.fluid}/{lower.fluid}"] = bottom
    baffle = lr.case.tank.baffles[0] if lr.case.tank.baffles else None
    length = lr.case.tank.length_m
    centre = baffle.x_m / 2 if baffle is not None and baffle.height_m > rest[meta.interface] else length / 2
    return lr.probe(probe) + lr.probe("tank_theta_rad") * (meta.x_m - centre)


def baffle_section(runs: dict[str, Loaded], figures: Path, claims: list[Claim], summary: dict) -> str:
    """Figs. 13-14: the tank without a baffle and with the three baffle heights under roll 3 deg."""
    label = {
        "roll3": "no baffle",
        "baffle_075": "h_b = 0.075 m",
        "baffle_225": "h_b = 0.225 m",
        "baffle_490": "h_b = 0.490 m",
    }
    common = min(lr.reached_s for lr in runs.values())
    snap = snapshots_figure([(lr, common, label[k]) for k, lr in runs.items()], figures / "fig13_baffle_snapshots.png")
    names = ("FS_left", "CW_left", "WD_left")
    slosh = {k: {p: sloshing(lr, p) for p in names} for k, lr in runs.items()}
    hist = histories_figure([(f"{p}, less the tilt of a level interface", [(lr.t, slosh[k][p], label[k], "-") for k, lr in runs.items()])
                             for p in names], figures / "fig14_baffle_left_wall.png", "elevation (m)")  # fmt: skip
    period = 2 * math.pi / next(iter(runs.values())).case.motion[0].omega
    tail = max(0.0, common - 10 * period)
    omega = next(iter(runs.values())).case.motion[0].omega
    late = {k: {p: first_harmonic(lr.t, slosh[k][p], omega, tail, common) for p in names} for k, lr in runs.items()}
    with_tilt = {
        k: {p: first_harmonic(lr.t, lr.probe(p), omega, tail, common) for p in names} for k, lr in runs.items()
    }
    summary["baffles"] = {"window_s": [tail, common], "late_sloshing_m": late, "late_with_tilt_m": with_tilt}
    table = "; ".join(f"{label[k]}: " + "/".join(f"{1e3 * v[p]:.1f}" for p in names) for k, v in late.items())
    text = f"first harmonic of FS/CW/WD sloshing at the left wall over {tail:.0f}-{common:.0f} s, mm: {table}"
    ref = late.get("roll3")
    order = [k for k in ("roll3", "baffle_075", "baffle_225", "baffle_490") if k in late]
    falling = all(late[a][p] >= late[b][p] for p in ("CW_left", "WD_left") for a, b in itertools.pairwise(order))
    claims.append(Claim("14", "the CW and WD elevations fall as the baffle grows", text, falling if ref else None))
    if ref and "baffle_075" in late:
        low = late["baffle_075"]
        claims.append(Claim("13", "h_b = 0.075 m: the lowest layer is held back while the middle layer still sloshes",
                            f"WD {100 * low['WD_left'] / ref['WD_left']:.0f}% and CW {100 * low['CW_left'] / ref['CW_left']:.0f}% of the unbaffled tank",
                            low["WD_left"] / ref["WD_left"] < low["CW_left"] / ref["CW_left"] and low["CW_left"] > 0.5 * ref["CW_left"]))  # fmt: skip
    for k in ("baffle_225", "baffle_490"):
        if ref and k in late:
            v = late[k]
            worst = max(v["CW_left"] / ref["CW_left"], v["WD_left"] / ref["WD_left"])
            claims.append(
                Claim(
                    "14",
                    f"{label[k]}: the interfaces stay nearly unchanged",
                    f"CW and WD at most {100 * worst:.0f}% of the unbaffled tank",
                    worst < 0.2,
                )
            )
    if ref:
        spread = [late[k]["FS_left"] for k in order]
        claims.append(Claim("14", "the free surface is quiet and the baffle matters little to it",
                            "FS first harmonic " + ", ".join(f"{1e3 * s:.1f}" for s in spread) + " mm (no baffle to 0.490 m)",
                            max(spread) < 3 * min(spread) and max(spread) < max(ref["CW_left"], ref["WD_left"])))  # fmt: skip
    return (
        f"## Vertical baffles (section 2.4, Figs. 13-14)\n\nRoll 3 deg at 1.83 rad/s, spacing {next(iter(runs.values())).spacing_m} m, "
        f"baffle two spacings thick, {common:.0f} s. Each elevation is taken less theta (x - x_c), the tilt in the tank of an "
        "interface kept level in the earth frame (x_c the middle of its compartment), which no baffle removes: under the 3 deg "
        "roll it is 25 mm at the wall of the whole tank and 13 mm at a half tank's.\n\n"
        f"![snapshots]({rel(snap)})\n\n![left wall]({rel(hist)})\n"
    )


def document(
    loaded: dict[str, Loaded], claims: list[Claim], sections: list[str], spacing_m: float, findings: list[str]
) -> str:
    runs = "\n".join(
        f"| {lr.pc.key} | {lr.case.name} | {lr.spacing_m} | {lr.run.record['particles']['total']} | {lr.reached_s:.0f} / {lr.pc.end_s:.0f} | "
        f"{'-' if lr.wall_s is None else f'{lr.wall_s / 60:.0f}'} | {lr.run.record.get('status')} |"
        for lr in loaded.values()
    )
    agreed = sum(c.agrees is True for c in claims)
    decided = sum(c.agrees is not None for c in claims)
    return f"""# The seed paper's section 2, reproduced

Wen, Zhao & Wan (2021) run five scenes; this page runs them with slosh's defaults and sets each of
the paper's claims beside our number. Regenerate with

    python benchmarks/paper.py run --spacing {spacing_m}
    python benchmarks/paper.py report --spacing {spacing_m}

What differs from the paper, and why:
- **Resolution.** Cases 1 and 2 run at {spacing_m} m ({round(0.2 / spacing_m)} particles per
  0.2 m layer), the violent case at {VIOLENT_SPACING_M} m, the baffle study at {BAFFLE_SPACING_M} m ({round(0.2 / BAFFLE_SPACING_M)} per layer) and the two-layer case at
  {TWO_LAYER_SPACING_M} m, against the paper's 0.005 m and 0.002 m: the coarser runs had to fit a two-core machine. At 8 particles per layer our internal-wave frequency is within 3% of linear
  theory (tests/physics/test_free_decay.py), so the modes are resolved; breaking and splashes are coarser.
- **Geometry.** The tank length, layer depths and roll centre are not in the paper; the case files
  give the values assumed and why (docs/theory.md section 1). The baffle is two spacings thick.
- **Data.** The experiments' and the IVOF series could not be retrieved, so where the paper compares
  with them we compare with linear theory from rest (`slosh.theory.transient`, the modes of `slosh modes`
  with the same ramp), inviscid and with damping ratio {THEORY_DAMPING}.
- **Durations.** Cases 1 and 2 and the violent case run 90 s as in the paper; the baffle study
  60 s (the paper does not give its duration).
- **Frame.** Snapshots and probes are in the tank's frame (the solver's), elevations against the
  rest level in that frame; the paper's snapshots show the tank moving.
- **Fig. 12** (the paper's interfaces with and without its multiphase models) has its counterpart
  in tests rather than in a run here: `tests/physics/test_density_smoothing.py` (a layer five times as
  dense as water: under the per-step scheme +0.3% hydrostatic error with smoothing against +1.4%
  without; the defaults' pair PPE holds it to +0.3% without smoothing) and
  `tests/physics/test_collision.py` (a heavy drop's impact, closest pair 0.50 l0 with the collision
  model against 0.43 l0 without).

| run | case | spacing (m) | particles | simulated / planned (s) | wall (min) | status |
|---|---|---|---|---|---|---|
{runs}

## The paper's claims against our runs

{agreed} of the {decided} claims that our runs can decide agree.

Against linear theory from rest, the internal interfaces near resonance:
{chr(10).join(f"- {f}" for f in findings)}

Linear theory here takes every mode at a damping ratio of 0.01, above the laminar one (0.0045 for
the internal mode of `slosh validate`), so a resonant interface that outgrows it is not by itself
an error. Under the earlier per-step stabilisation (`physics.stabilisation: per_step`) the
interfaces of case 1 reached a quarter of theory or less: the stabilisers' damping, measured in
`docs/stabilisation.md` ("Where the method still fails", "Stabilisers per unit time").

| Fig. | the paper says | we measure | agrees |
|---|---|---|---|
{chr(10).join(c.row() for c in claims)}

{chr(10).join(sections)}
"""


if __name__ == "__main__":
    main()
