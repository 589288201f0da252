"""Stabilisers defined per unit time (`physics.stabilisation: per_unit_time`, docs/stabilisation.md,
"Stabilisers per unit time"): with the number-density error relaxed at a rate
(`density_relaxation_time_s`) instead of gamma's share per step, particle shifting and the free
surface's velocity smoothing set per second (`particle_shifting_rate_per_s`,
`velocity_smoothing_rate_per_s`), the contact repulsion without the confining head and the pair
PPE, the projection at the step's start, the surface head added after a p = 0 solve, no density
smoothing, the relaxation's error read
with a smooth kernel and the lattice-scale divergence error projected per unit time on steps
shorter than the lattice's response time (`divergence_relaxation_time_s`), a free internal wave
keeps its frequency and most of its energy, its damping does not follow the step, and the step
can follow the flow."""

from __future__ import annotations

import numpy as np
import pytest
from slosh import run
from slosh.kinds import FLUID
from slosh.theory.interface_modes import cosine_modes, interface_profile
from slosh.validation import free_decay as decay
from slosh.validation.spec import Run, build_case, snapshots

pytestmark = pytest.mark.slow

PER_UNIT_TIME = ("physics.stabilisation=per_unit_time",)
"""The scheme (`slosh.scene.PER_UNIT_TIME`, the default), named so that these checks hold whatever
the default; on a fixed step its own step rule is not in force."""
PER_STEP = ("physics.stabilisation=per_step",)
"""The earlier defaults, kept as an option."""
PER_LAYER = 8
PERIODS = 3.5
DAMPING_SPREAD = 0.2
"""Halving the step changes the damping ratio by less than 20% (issue's dt-independence check)."""
FREQUENCY_SPREAD = 0.01
STILL_FASTEST_M_S = 0.05
"""The still tank's limit on its fastest particle (issue 16's rest checks)."""


def internal_decay(tmp_path, dt_s: float | None, overrides: tuple[str, ...]):
    """The internal-mode free decay of `slosh validate` at 8 per layer, on a fixed step of `dt_s`
    or (None) on the adaptive rule. One thread: the multigrid smoother's blocks follow the thread
    count, and a check on one run each wants the same run on every machine."""
    spacing = decay.INTERNAL_LAYER_M / PER_LAYER
    end = PERIODS * decay.period_s(decay.internal_scene(spacing, 1.0), 1)
    step = () if dt_s is None else ("solver.time_step.rule=fixed", f"solver.time_step.dt_s={dt_s}")
    spec = Run("internal_decay", spacing, f"{PER_LAYER}/layer", end, overrides=(*overrides, *step, "solver.threads=1"))
    case = build_case(decay.internal_scene(spacing, end), spec)
    out = tmp_path / f"dt{dt_s}{len(overrides)}"
    run(case, out, progress=False)
    return decay.INTERNAL.measure(out, case)


@pytest.fixture(scope="module")
def decays(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("rates")
    return {dt: internal_decay(tmp, dt, PER_UNIT_TIME) for dt in (0.00125, 0.0025)}


def test_halving_the_step_keeps_the_internal_frequency(decays):
    # Measured (one thread): omega -2.5% at 1.25 ms and -2.9% at 2.5 ms.
    fine, coarse = decays[0.00125], decays[0.0025]
    shift = abs(fine.measured / coarse.measured - 1)
    assert shift < FREQUENCY_SPREAD, f"omega {fine.measured:.4f} at 1.25 ms, {coarse.measured:.4f} at 2.5 ms"


def test_halving_the_step_keeps_the_internal_damping(decays):
    # The issue's dt independence. Measured with the uniform surface head (one thread): see the
    # figures in docs/stabilisation.md, "The surface head after the solve". With the head in the
    # Dirichlet set instead, three realisations read 0.009-0.016 at 1.25 ms against 0.002-0.005
    # at 2.5 ms: the uneven set fed the waves on short steps. With the scheme's earlier settings
    # (the predicted positions, density smoothing on) the two read 0.040 and 0.041, alike because
    # the lattice's noise damped both; the per-step scheme on the same fixed steps read 0.20 and 0.090.
    fine, coarse = decays[0.00125], decays[0.0025]
    spread = abs(fine.damping_ratio / coarse.damping_ratio - 1)
    assert spread < DAMPING_SPREAD, f"zeta {fine.damping_ratio:.4f} at 1.25 ms, {coarse.damping_ratio:.4f} at 2.5 ms"


def test_internal_damping_is_a_fifth_of_the_per_step_schemes_or_less(tmp_path):
    # Each on its own adaptive step, as a user runs them. Measured: 0.0031 (laminar 0.0045;
    # 0.0072 with the lattice time at half the scheme's step) against the per-step scheme's 0.30. Run without the key: the scheme is the default.
    scheme, per_step = internal_decay(tmp_path, None, ()), internal_decay(tmp_path, None, PER_STEP)
    assert scheme.damping_ratio < 0.2 * per_step.damping_ratio, (
        f"{scheme.damping_ratio:.4f} against {per_step.damping_ratio:.4f}"
    )


def test_internal_damping_within_the_issue_limit(decays):
    # Issue 16's 0.02 at 8 per layer, on every step. Measured 0.009 at 1.25 ms and 0.002 at
    # 2.5 ms (0.018 / 0.010 with the lattice time at half the scheme's step); 0.028 at 1.25 ms before the lattice-scale divergence error was projected per unit
    # time (`divergence_relaxation_time_s`).
    assert max(m.damping_ratio for m in decays.values()) <= 0.02, [f"{m.damping_ratio:.4f}" for m in decays.values()]


def test_internal_damping_on_a_short_step_falls_with_the_divergence_relaxation(tmp_path, decays):
    # The same decay on the fixed 1.25 ms step with the relaxation off (every step projects all
    # of the lattice-scale error, as eq. 9): measured 0.028 against 0.009 with it.
    off = internal_decay(tmp_path, 0.00125, (*PER_UNIT_TIME, "physics.divergence_relaxation_time_s=0"))
    assert decays[0.00125].damping_ratio < 0.8 * off.damping_ratio, (
        f"{decays[0.00125].damping_ratio:.4f} against {off.damping_ratio:.4f}"
    )


def test_internal_frequency_within_3_percent(decays):
    # Measured -2.5% and -2.9%; -4.5% with density smoothing on, the density jump spread over the kernel.
    assert all(abs(m.error) < 0.03 for m in decays.values()), [f"{m.error:+.2%}" for m in decays.values()]


@pytest.fixture(scope="module")
def other_stacks(tmp_path_factory):
    """The internal decay of issue 16's two other stacks (`free_decay.OTHER_STACKS`), 8 across
    the thinner layer, PERIODS natural periods on the scheme's adaptive step, one thread."""
    tmp, measured = tmp_path_factory.mktemp("stacks"), {}
    for name, two_layers in decay.OTHER_STACKS.items():
        end = PERIODS * decay.period_s(two_layers.scene(PER_LAYER, 1.0), 1)
        scene = two_layers.scene(PER_LAYER, end)
        thinner = min(two_layers.lower_m, two_layers.upper_m) / PER_LAYER
        case = build_case(
            scene,
            Run("internal_decay", thinner, f"{PER_LAYER}/layer", end, overrides=(*PER_UNIT_TIME, "solver.threads=1")),
        )
        run(case, tmp / name, progress=False)
        measured[name] = decay.INTERNAL.measure(tmp / name, case)
    return measured


def test_internal_damping_on_other_stacks_within_the_issue_limit(other_stacks):
    # Issue 16's 0.02 at 8 per layer. Measured: light_deep 0.010 (laminar 0.0070), heavy_shallow
    # 0.001 (laminar 0.0073); at 16 per layer (not run here) 0.009 and 0.007.
    assert all(m.damping_ratio <= 0.02 for m in other_stacks.values()), {
        k: f"{m.damping_ratio:.4f}" for k, m in other_stacks.items()
    }


def test_internal_frequency_on_other_stacks_within_3_percent(other_stacks):
    # Measured: light_deep -0.9%, heavy_shallow +0.7%.
    assert all(abs(m.error) < 0.03 for m in other_stacks.values()), {
        k: f"{m.error:+.2%}" for k, m in other_stacks.items()
    }


FREE_SURFACE_PER_DEPTH = 20
FREE_SURFACE_PERIODS = 4.0
FREE_SURFACE_DAMPING = 0.005
"""The issue's limit on the free-surface mode's damping ratio at 20 per depth (laminar: 0.0011)."""


SURFACE_SNAPSHOT_S = 0.02
"""The free-surface decay's snapshot interval: about 22 a period of the mode, for its a_1."""
SURFACE_COLUMNS = 40


@pytest.fixture(scope="module")
def surface_decay(tmp_path_factory):
    """The free-surface mode's free decay of `slosh validate` at 20 per depth on the scheme's own
    adaptive step, one thread: its measurement and the mode-1 amplitude a_1 of the surface's
    profile (`slosh.theory.interface_modes`) at every snapshot, as (times, a_1)."""
    spacing = decay.FREE_SURFACE_DEPTH_M / FREE_SURFACE_PER_DEPTH
    end = FREE_SURFACE_PERIODS * decay.period_s(decay.free_surface_scene(spacing, 1.0), 0)
    scene = decay.free_surface_scene(spacing, end)
    scene["time"]["snapshot_interval_s"] = SURFACE_SNAPSHOT_S
    spec = Run("free_surface_decay", spacing, f"{FREE_SURFACE_PER_DEPTH}/depth", end,
               overrides=(*PER_UNIT_TIME, "solver.threads=1"))  # fmt: skip
    case = build_case(scene, spec)
    out = tmp_path_factory.mktemp("surface") / "out"
    run(case, out, progress=False)
    length = case.tank.length_m
    profiles = [
        (float(f["t_s"][0]), interface_profile(f["x_m"], f["phase"], f["kind"], None, length, spacing, SURFACE_COLUMNS))
        for f in snapshots(out)
    ]
    times = np.array([t for t, _ in profiles])
    flat = case.layers[0].depth_m
    a1 = np.array([cosine_modes(h - flat, 1)[0] for _, h in profiles])
    return decay.FREE_SURFACE.measure(out, case), times, a1


def test_the_projection_at_the_step_start_keeps_the_free_surface_wave(surface_decay):
    # With the projection at the predicted positions the scheme's 4-5 ms step damps this mode at
    # zeta 0.015 (a backward-Euler step on the gravity wave, about omega dt / 2); at the step's
    # start it is a symplectic Euler step. Measured: zeta 0.000 (damped fit, R^2 0.98), omega -0.8%;
    # at the predicted positions zeta 0.016.
    m, _, _ = surface_decay
    assert m.damping_ratio <= FREE_SURFACE_DAMPING, f"zeta {m.damping_ratio:.4f}"
    assert abs(m.error) < 0.03, f"omega {m.error:+.2%}"


@pytest.mark.xfail(
    strict=True,
    reason="the free-surface mode still gains energy: its a_1 grows at a damping ratio of -0.0023 over 4 periods "
    "(laminar +0.0011; about 2.5 times as fast with the head in the Dirichlet set), fed by the surface particles' XSPH "
    'through the projection (docs/stabilisation.md, "The surface head after the solve made the default")',
)
def test_the_free_surface_mode_does_not_grow(surface_decay):
    # The probe's damped fit bounds the damping below by zero, so the test above cannot see a
    # growing mode: a_1's largest magnitude in each half period of the mode, fitted by a decay.
    m, times, a1 = surface_decay
    half = np.pi / m.theory
    starts = np.arange(times[0], times[-1] - half + 1e-9, half)
    peaks = np.array([np.abs(a1[(times >= a) & (times < a + half)]).max() for a in starts])
    zeta = -np.polyfit(np.arange(len(peaks)), np.log(peaks), 1)[0] / np.pi
    assert zeta >= 0.0, f"a_1 half-period peaks {np.round(peaks * 1e3, 2).tolist()} mm: zeta {zeta:.4f}"


def still_stack_speeds(tmp_path, dt_s: float) -> tuple[float, float]:
    """The internal decay's two layers left flat for 1 s on a fixed step of `dt_s` under the scheme,
    one thread: the fluid's RMS speed averaged over the snapshots of the last half second, and the
    fastest particle of any snapshot, m/s."""
    spacing = decay.INTERNAL_LAYER_M / PER_LAYER
    scene = decay.internal_flat_scene(spacing, 1.0)
    scene["time"]["snapshot_interval_s"] = 0.05
    step = ("solver.time_step.rule=fixed", f"solver.time_step.dt_s={dt_s}", "solver.threads=1")
    case = build_case(scene, Run("still", spacing, f"{PER_LAYER}/layer", 1.0, overrides=(*PER_UNIT_TIME, *step)))
    out = tmp_path / f"still{dt_s}"
    run(case, out, progress=False)
    rms, fastest = [], 0.0
    for frame in snapshots(out):
        fluid = frame["kind"] == FLUID
        speed = np.hypot(frame["u_m_s"], frame["v_m_s"])[fluid]
        fastest = max(fastest, float(speed.max()))
        if frame["t_s"][0] >= 0.5:
            rms.append(float(np.sqrt(np.mean(speed**2))))
    return float(np.mean(rms)), fastest


def test_still_water_is_as_still_at_any_step(tmp_path):
    # The density relaxation's error by the smooth kernel: measured RMS 1.9 mm/s at 1.25 ms and
    # 1.4 at 5 ms, fastest 40 and 29 mm/s. By eq. (3)'s kernel the scheme with the step-start
    # projection and no density smoothing read 18.9 and 3.9 mm/s (fastest 94 and 22): the
    # relaxation's pressure shook the water the harder the shorter the step (docs/stabilisation.md).
    (fine, fine_max), (coarse, coarse_max) = still_stack_speeds(tmp_path, 0.00125), still_stack_speeds(tmp_path, 0.005)
    assert fine < 1.5 * coarse and coarse < 1.5 * fine, (
        f"RMS {fine * 1e3:.2f} mm/s at 1.25 ms, {coarse * 1e3:.2f} at 5 ms"
    )
    assert max(fine_max, coarse_max) < STILL_FASTEST_M_S, f"fastest {fine_max:.3f} and {coarse_max:.3f} m/s"


def test_a_still_two_layer_column_keeps_its_interface_and_surface(tmp_path):
    # Issue 16's rest check: over 10 s at rest the interface and the free surface stay within half a
    # spacing of their start. The pair-weighted gradient is exact for the hydrostatic kink only on
    # pairs that the interface halves, so the scheme's interface opens at first (1.6 mm/s at 0.1 s,
    # where the per-step scheme's gamma holds it to 0.05, tests/physics/test_projection_options.py) until the
    # relaxation balances it, the facing rows 0.16 l0 further apart. Measured: the interface within
    # 0.015 l0 of its start and the free surface within 0.063 l0.
    spacing = decay.INTERNAL_LAYER_M / PER_LAYER
    scene = decay.internal_flat_scene(spacing, 10.0)
    scene["time"]["snapshot_interval_s"] = 1.0
    run(
        build_case(scene, Run("still column", spacing, "8/layer", 10.0, overrides=PER_UNIT_TIME)),
        tmp_path / "out",
        progress=False,
    )
    frames = snapshots(tmp_path / "out")

    def levels(frame):
        """The interface (midway between the facing rows of the two layers) and the free surface
        (the top row), m, over the middle half of the column."""
        x, y, phase = frame["x_m"], frame["y_m"], frame["phase"]
        middle = (frame["kind"] == FLUID) & (np.abs(x - decay.INTERNAL_LENGTH_M / 2) < decay.INTERNAL_LENGTH_M / 4)
        lower, upper = middle & (phase == phase[middle].min()), middle & (phase == phase[middle].max())
        row = lambda ys, top: np.sort(ys)[-len(ys) // PER_LAYER :] if top else np.sort(ys)[: len(ys) // PER_LAYER]  # noqa: E731
        interface = 0.5 * (row(y[lower], True).mean() + row(y[upper], False).mean())
        return interface, row(y[upper], True).mean()

    start = np.array(levels(frames[0]))
    drift = np.array([levels(f) for f in frames]) - start
    worst = np.abs(drift).max(axis=0) / spacing
    assert worst.max() < 0.5, f"interface {worst[0]:.3f} l0, surface {worst[1]:.3f} l0 from their start"
