"""Reading a run's probe logs: signal processing (first harmonic, decay, steady state) and `slosh analyze`."""

from .analyze import analyze_run

__all__ = ["analyze_run"]
