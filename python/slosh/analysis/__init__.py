"""Reading a run's probe logs: signal processing (first harmonic, decay, steady state) and `slosh analyze`."""
