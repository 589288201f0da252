"""Particle kind codes, as in `slosh._core` (FLUID, WALL, DUMMY_WALL)."""

FLUID = 0
WALL = 1  # first wall layer: takes part in the pressure solve
DUMMY_WALL = 2  # outer wall layers: complete the kernel support only
KIND_NAMES = ("fluid", "wall", "dummy_wall")
