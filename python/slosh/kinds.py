"""Particle kind codes, as in `slosh._core` (FLUID, WALL, DUMMY_WALL, ESCAPED)."""

FLUID = 0
WALL = 1  # first wall layer: takes part in the pressure solve
DUMMY_WALL = 2  # outer wall layers: complete the kernel support only
ESCAPED = 3  # a fluid particle that left the tank, removed from the flow (solver.escaped: remove)
KIND_NAMES = ("fluid", "wall", "dummy_wall", "escaped")
