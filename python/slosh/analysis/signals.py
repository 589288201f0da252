"""Time-series analysis of one probe signal: spectrum peaks, free decay, first harmonic, steady state.

Pure functions of sample times `t` (s) and values `x` (any unit), so they can be checked on
synthetic signals. Frequencies are angular, rad/s. NaN samples (a probe that read nothing)
are left out; the spectrum interpolates over them.
"""

from __future__ import annotations

import cmath
import itertools
import math
from dataclasses import dataclass

import numpy as np

ZERO_PADDING = 4
"""The FFT is taken over this many times the record's length (rounded up to a power of two):
a finer grid under the peak makes the parabolic refinement's bias negligible."""

SIDE_LOBE_FLOOR = 0.03
"""Peaks weaker than this fraction of the strongest are not reported: beyond the first, the Hann
window's side lobes are below 0.009 of its main lobe (-41 dB), the rest is leakage and noise."""

ROUND_OFF = 1e-12
"""A signal varying by less than this fraction of its magnitude is constant: it has no tones."""

MIN_RESOLVED_BINS = 3.0
"""A peak must lie this many record bins (2 pi / record length) from zero frequency and from a
stronger peak: the Hann main lobe is two bins wide on each side and its first side lobe peaks
at 2.4 bins, and a period longer than a third of the record is not resolved."""

DECAY_HYSTERESIS = 0.05
"""The signal changes sign for the decay analysis only when it passes +-(this fraction of its
largest excursion): noise does not split a half-wave, and half-waves lost in the noise floor end
the analysis."""

MIN_HALF_WAVES = 6
"""Fewest successive half-wave heights (three periods) that make a decay: a few noise wiggles can
follow an exponential by chance."""

DECAY_MIN_R2 = 0.9
"""A decay's half-wave heights must follow one exponential this well (R^2 of log height on time)."""

DECAY_MIN_DROP = 0.1
"""...and the fitted envelope must fall by at least this fraction over them: a steady or growing
oscillation is not a decay."""

OMEGA_SEARCH = (0.3, 3.0)
SIGMA_SEARCH = 3.0
"""`damped_fit` looks for omega_d between these multiples of the guess and for sigma between 0 and
this multiple of it: a damping ratio up to 0.95 at the guess."""

STEADY_TOLERANCE = 0.05
"""Steady state by default: every one-period first harmonic from then on, as a complex amplitude
amplitude e^(i phase), lies within this fraction of their mean's modulus from their mean (so
the amplitude within 5% and the phase within about 0.05 rad). 5%, not less: particle noise
scatters one-period amplitudes of MPS probes by a few percent. The phase counts because a
transient at another frequency shows in it as much as in the amplitude."""

STEADY_PERIODS = 3
"""Fewest excitation periods a steady window holds."""

MIN_SAMPLES_PER_PERIOD = 8
"""Fewest samples per excitation period for a first-harmonic fit over one period."""

NO_READINGS = "no readings: the probe read NaN at every sample"
"""Why a probe that found nothing has no tone, decay, steady state or peak."""
NO_TONE = "no tone: the signal is constant, or its periods are longer than a third of the record"
"""Why `dominant_frequencies` found none in a signal with readings."""
NOT_A_DECAY = (
    f"not a decay: no {MIN_HALF_WAVES} successive half-waves whose heights follow one exponential "
    f"(R^2 >= {DECAY_MIN_R2:g}) and fall by {DECAY_MIN_DROP:.0%} or more"
)
"""Why `free_decay` found none in a signal with readings."""


@dataclass(frozen=True)
class Peak:
    """A spectral peak: angular frequency (rad/s) and amplitude of the sinusoid it stands for."""

    omega_rad_s: float
    amplitude: float


@dataclass(frozen=True)
class Decay:
    """A free decay x = c + A exp(-zeta omega_n t) cos(omega_d t + phi).

    `omega_rad_s` is the observed (damped) frequency omega_d; `half_waves` the number of
    half-wave heights it was measured on.
    """

    omega_rad_s: float
    damping_ratio: float
    half_waves: int


@dataclass(frozen=True)
class Harmonic:
    """x = amplitude sin(omega t + phase_rad) + offset."""

    amplitude: float
    phase_rad: float
    offset: float


def _finite(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The samples whose value is a number."""
    keep = np.isfinite(x)
    return t[keep], x[keep]


def dominant_frequencies(t: np.ndarray, x: np.ndarray, count: int = 3) -> list[Peak]:
    """The `count` strongest tones of the signal, strongest first.

    The signal is resampled onto a uniform grid and its least-squares line removed
    (`scipy.signal.detrend`); its periodogram (`scipy.signal.periodogram`, Hann window, zero-padded
    by ZERO_PADDING) gives the amplitude of the sinusoid each bin stands for, sqrt(2 P) =
    2 |X| / sum(window). Its local maxima (`scipy.signal.find_peaks`, MIN_RESOLVED_BINS from zero
    frequency and from a stronger one) are refined by a parabola through the log amplitudes of the
    bin and its two neighbours (exact for a Gaussian peak, and the Hann main lobe is close to one).
    """
    from scipy import signal  # here, not above: importing scipy would more than double every command's start-up

    t, x = _uniform(*_finite(t, x))
    if t.size < 4:
        return []
    varying = signal.detrend(x)
    if np.ptp(varying) <= ROUND_OFF * np.abs(x).max():
        return []
    n = t.size
    dt = (t[-1] - t[0]) / (n - 1)
    size = ZERO_PADDING * (1 << (n - 1).bit_length())
    frequency_hz, power = signal.periodogram(varying, 1 / dt, "hann", size, detrend=False, scaling="spectrum")
    magnitude = np.sqrt(2 * power)
    d_omega = 2 * math.pi * frequency_hz[1]
    resolved_bins = MIN_RESOLVED_BINS * size / n  # in bins of the padded transform
    # The bins nearer zero frequency hold no tone, and must not hide the tones beyond them.
    lowest = math.ceil(resolved_bins)
    i = signal.find_peaks(magnitude[lowest - 1 :], distance=resolved_bins)[0] + lowest - 1
    log_m = np.log(np.maximum(magnitude, np.finfo(float).tiny))
    left, centre, right = log_m[i - 1], log_m[i], log_m[i + 1]
    shift = 0.5 * (left - right) / (left - 2 * centre + right)  # the denominator < 0 at a strict maximum
    amplitudes = np.exp(centre - 0.25 * (left - right) * shift)
    omegas = (i + shift) * d_omega
    lowest_omega = resolved_bins * d_omega
    peaks = [Peak(float(omegas[k]), float(amplitudes[k])) for k in np.argsort(-amplitudes) if omegas[k] >= lowest_omega]
    return [p for p in peaks[:count] if p.amplitude >= SIDE_LOBE_FLOOR * peaks[0].amplitude]


def free_decay(t: np.ndarray, x: np.ndarray) -> Decay | None:
    """The frequency and damping ratio of a decaying oscillation by the logarithmic decrement; None if
    the signal is not one.

    The half-waves are the stretches between the signal's sign changes about its mean (with
    DECAY_HYSTERESIS); each one's extremum is the vertex of a parabola fitted to its cap. For
    c + A exp(-sigma t) cos(omega_d t + phi) the extrema are half a period apart and the heights
    between successive ones, |v_k+1 - v_k| (free of c), are proportional to exp(-sigma t_k), so
    a straight line through their logarithms against time gives sigma, and one through the
    extremum times against their count gives omega_d. Then omega_n^2 = omega_d^2 + sigma^2 and
    zeta = sigma / omega_n. The half-waves from the highest one on are used.
    """
    t, x = _finite(t, x)
    if t.size < 2 * MIN_HALF_WAVES + 1:
        return None
    times, values = _extrema(t, x - x.mean())
    heights = np.abs(np.diff(values))
    if heights.size == 0:
        return None
    first = int(np.argmax(heights))
    times, heights = times[first:], heights[first:]
    if heights.size < MIN_HALF_WAVES or np.any(heights <= 0):
        return None
    slope, r2 = _line(times[:-1], np.log(heights))
    sigma = -slope
    span = times[heights.size - 1] - times[0]
    if r2 < DECAY_MIN_R2 or math.exp(-sigma * span) > 1 - DECAY_MIN_DROP:
        return None
    half_period, _ = _line(np.arange(times.size, dtype=float), times)
    omega_d = math.pi / half_period
    return Decay(omega_d, sigma / math.hypot(omega_d, sigma), int(heights.size))


def damped_fit(t: np.ndarray, x: np.ndarray, omega_guess_rad_s: float) -> tuple[Decay, float] | None:
    """The least-squares damped oscillation about a drifting mean, c + d t + exp(-sigma t) (a cos(omega_d t)
    + b sin(omega_d t)), of the signal, and its R^2; None for fewer than 8 samples.

    For the decays too short or too damped for `free_decay`'s decrement: the model is linear in
    (a, b, c, d) at each (omega_d, sigma), so those are solved for and only (omega_d, sigma) searched,
    within OMEGA_SEARCH and SIGMA_SEARCH: on a grid, whose best point starts
    `scipy.optimize.least_squares`. `half_waves` of the returned Decay is 0 (no decrement was taken).
    """
    from scipy import optimize  # here, not above: see dominant_frequencies

    t, x = _finite(t, x)
    if t.size < 8:
        return None
    t = t - t[0]

    def residual(omega_sigma: np.ndarray) -> np.ndarray:
        omega, sigma = omega_sigma
        envelope = np.exp(-sigma * t)
        basis = np.column_stack([envelope * np.cos(omega * t), envelope * np.sin(omega * t), np.ones_like(t), t])
        return x - basis @ np.linalg.lstsq(basis, x, rcond=None)[0]

    omegas = omega_guess_rad_s * np.geomspace(OMEGA_SEARCH[0], OMEGA_SEARCH[1], 61)
    sigmas = omega_guess_rad_s * np.linspace(0.0, SIGMA_SEARCH, 31)
    start = min(itertools.product(omegas, sigmas), key=lambda point: float(np.sum(residual(np.array(point)) ** 2)))
    box = ([omegas[0], sigmas[0]], [omegas[-1], sigmas[-1]])
    fit = optimize.least_squares(residual, start, bounds=box, x_scale="jac")
    (omega, sigma), misfit = fit.x, float(fit.fun @ fit.fun)
    total = float(np.sum((x - x.mean()) ** 2))
    r2 = 1 - misfit / total if total > 0 else 0.0
    return Decay(float(omega), float(sigma / math.hypot(omega, sigma)), 0), r2


def harmonic_fit(t: np.ndarray, x: np.ndarray, omega_rad_s: float) -> Harmonic:
    """Least-squares a sin(omega t) + b cos(omega t) + c, returned as amplitude sin(omega t + phase) + c:
    amplitude = hypot(a, b), phase = atan2(b, a)."""
    basis = np.column_stack([np.sin(omega_rad_s * t), np.cos(omega_rad_s * t), np.ones_like(t)])
    (a, b, c), *_ = np.linalg.lstsq(basis, x, rcond=None)
    return Harmonic(float(math.hypot(a, b)), float(math.atan2(b, a)), float(c))


@dataclass(frozen=True)
class SteadyWindow:
    """Where the steady state starts (`steady_from`), or why there is none."""

    from_s: float | None
    why_not: str | None  # None when from_s is a time


def steady_from(t: np.ndarray, x: np.ndarray, omega_rad_s: float, tolerance: float = STEADY_TOLERANCE) -> float | None:
    """The time from which the first harmonic at `omega_rad_s` is steady within `tolerance`, or None.

    The record is cut into whole periods from its first sample; the first harmonic is fitted
    over each. Steady from the start of the earliest period from which every later period's
    first harmonic lies within `tolerance` of their mean (see STEADY_TOLERANCE), with at least STEADY_PERIODS
    periods; None when no such stretch exists or a period holds fewer than
    MIN_SAMPLES_PER_PERIOD samples (`steady_window` says which).
    """
    return steady_window(t, x, omega_rad_s, tolerance).from_s


def steady_window(
    t: np.ndarray, x: np.ndarray, omega_rad_s: float, tolerance: float = STEADY_TOLERANCE
) -> SteadyWindow:
    """`steady_from`'s time, or why there is none: no readings, too few whole periods, a period with
    too few readings, or no stretch steady within `tolerance`."""
    t, x = _finite(t, x)
    if t.size == 0:
        return SteadyWindow(None, NO_READINGS)
    starts = _period_starts(t, omega_rad_s)
    period = 2 * math.pi / omega_rad_s
    if starts.size < STEADY_PERIODS:
        return SteadyWindow(None, (
            f"the record holds {starts.size} whole excitation periods ({period:.4g} s), under {STEADY_PERIODS}"
        ))  # fmt: skip
    phasors = []
    for start in starts:
        inside = (t >= start) & (t < start + period)
        if inside.sum() < MIN_SAMPLES_PER_PERIOD:
            return SteadyWindow(None, (
                f"the excitation period from {start:.4g} s holds {inside.sum()} readings, under "
                f"{MIN_SAMPLES_PER_PERIOD}: sample the probe more often (interval_s)"
            ))  # fmt: skip
        fit = harmonic_fit(t[inside], x[inside], omega_rad_s)
        phasors.append(fit.amplitude * cmath.exp(1j * fit.phase_rad))
    phasors = np.array(phasors)
    for k in range(phasors.size - STEADY_PERIODS + 1):
        later = phasors[k:]
        mean = later.mean()
        if abs(mean) > 0 and np.all(np.abs(later - mean) <= tolerance * abs(mean)):
            return SteadyWindow(float(starts[k]), None)
    return SteadyWindow(None, (
        f"not steady: no {STEADY_PERIODS} or more periods to the end whose one-period first harmonics keep "
        f"within {tolerance:g} of their mean (a transient still beats, or the probe is noisy: --steady-tolerance)"
    ))  # fmt: skip


def steady_harmonic(t: np.ndarray, x: np.ndarray, omega_rad_s: float, from_s: float) -> Harmonic:
    """The first harmonic fitted over the whole periods from `from_s` to the end of the record."""
    t, x = _finite(t, x)
    period = 2 * math.pi / omega_rad_s
    periods = math.floor((t[-1] - from_s) / period + 1e-9)
    inside = (t >= from_s) & (t < from_s + periods * period)
    return harmonic_fit(t[inside], x[inside], omega_rad_s)


def _period_starts(t: np.ndarray, omega_rad_s: float) -> np.ndarray:
    """Starts of the whole periods of 2 pi / omega that fit between the first and the last sample."""
    if t.size < 2:
        return np.empty(0)
    period = 2 * math.pi / omega_rad_s
    # A period ending within half a sample of the record's end is complete.
    count = math.floor((t[-1] + np.median(np.diff(t)) / 2 - t[0]) / period)
    return t[0] + period * np.arange(count)


def _uniform(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The signal on a uniform grid of as many samples over the same span (linear interpolation)."""
    if t.size < 2:
        return t, x
    grid = np.linspace(t[0], t[-1], t.size)
    return grid, np.interp(grid, t, x)


def _extrema(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Time and value of the extremum of every complete half-wave of `y` (see `free_decay`)."""
    threshold = DECAY_HYSTERESIS * np.abs(y).max()
    sign = np.where(y > threshold, 1, np.where(y < -threshold, -1, 0))
    decided = np.flatnonzero(sign)
    if decided.size == 0:
        return np.empty(0), np.empty(0)
    flips = decided[np.flatnonzero(np.diff(sign[decided]))] + 1  # last index of each half-wave, plus one
    bounds = np.concatenate([[0], flips, [y.size]])
    if flips.size < 2:
        return np.empty(0), np.empty(0)
    # The cap fitted at each extremum spans an eighth of a period either side: wide enough to
    # average noise out, narrow enough for a parabola; its bias is the same fraction of every
    # half-wave, so it cancels in the decrement.
    reach = max(1, round(np.median(np.diff(flips)) / 4))
    times, values = [], []
    # The first half-wave may have begun before the record, the last may go on after it.
    for lo, hi in itertools.pairwise(bounds):
        segment = y[lo:hi] * sign[decided[np.searchsorted(decided, lo)]]
        k = lo + int(np.argmax(segment))
        if reach <= k < y.size - reach:
            tk, vk = _vertex(t[k - reach : k + reach + 1], y[k - reach : k + reach + 1], t[k])
            times.append(tk)
            values.append(vk)
    return np.array(times), np.array(values)


def _vertex(t: np.ndarray, y: np.ndarray, near: float) -> tuple[float, float]:
    """Vertex of the least-squares parabola through the points (t, y), t measured from `near`."""
    a, b, c = np.polyfit(t - near, y, 2)
    if a == 0:
        return near, float(c)
    return float(near - b / (2 * a)), float(c - b * b / (4 * a))


def _line(u: np.ndarray, v: np.ndarray) -> tuple[float, float]:
    """Slope of the least-squares line through (u, v), and its R^2 (0 when v is constant)."""
    slope, intercept = np.polyfit(u, v, 1)
    residual = np.sum((v - (slope * u + intercept)) ** 2)
    total = np.sum((v - v.mean()) ** 2)
    return float(slope), float(1 - residual / total) if total > 0 else 0.0
