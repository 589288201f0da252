"""Linear theory of layered sloshing (docs/theory.md): natural modes, laminar damping, the transient from rest,
interface modes, and the pre-run report with its warnings."""
