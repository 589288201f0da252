"""Interface profiles across the tank, their cosine modes and the overturned-liquid measure
(slosh.theory.interface_modes) on particle lattices whose answer is known."""

from __future__ import annotations

import numpy as np
import pytest
from slosh.theory import interface_modes

L, SPACING = 1.0, 0.005
COLUMNS = 40


def two_layers(interface) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A lattice 0.4 m deep: phase 0 below y = interface(x), phase 1 above."""
    x, y = np.meshgrid(np.arange(SPACING / 2, L, SPACING), np.arange(SPACING / 2, 0.4, SPACING))
    x, y = x.ravel(), y.ravel()
    phase = np.where(y < interface(x), 0, 1)
    return x, y, phase, np.zeros_like(phase)


def test_a_standing_wave_profile_gives_its_own_mode():
    # eta = 20 mm cos(3 pi x / L): a_3 = 20 mm within 3% (the lattice's rows make the profile a
    # staircase of 5 mm steps), the other modes below 1 mm.
    x, _y, phase, kind = two_layers(lambda x: 0.2 + 0.02 * np.cos(3 * np.pi * x / L))
    h = interface_modes.interface_profile(x, phase, kind, 0, L, SPACING, COLUMNS)
    a = interface_modes.cosine_modes(h - 0.2, 5)
    assert a[2] == pytest.approx(0.02, rel=0.03)
    assert np.all(np.abs(np.delete(a, 2)) < 0.001)


def test_profile_heights_are_the_liquid_area_over_the_column_width():
    x, _y, phase, kind = two_layers(lambda x: 0.1 + 0.2 * x)  # a straight slope from 0.1 m to 0.3 m
    h = interface_modes.interface_profile(x, phase, kind, 0, L, SPACING, COLUMNS)
    centres = (np.arange(COLUMNS) + 0.5) / COLUMNS * L
    assert np.allclose(h, 0.1 + 0.2 * centres, atol=SPACING)
    free = interface_modes.interface_profile(x, phase, kind, None, L, SPACING, COLUMNS)
    assert np.allclose(free, 0.4)


def test_overturned_area_counts_lower_liquid_above_upper_liquid_only():
    steep = two_layers(lambda x: 0.2 + 0.05 * np.sin(6 * np.pi * x / L))
    assert interface_modes.overturned_area(*steep, 0, L, SPACING, COLUMNS, 2 * SPACING) == 0.0
    x, y, phase, kind = two_layers(lambda x: 0.2 + 0 * x)
    blob = (np.hypot(x - 0.5, y - 0.3) < 0.02) & (phase == 1)  # a parcel of lower liquid lifted into the upper layer
    phase = np.where(blob, 0, phase)
    area = interface_modes.overturned_area(x, y, phase, kind, 0, L, SPACING, COLUMNS, 2 * SPACING)
    assert area == pytest.approx(np.count_nonzero(blob) * SPACING**2, rel=0.35)
