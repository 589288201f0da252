"""`slosh validate`: the verification set, its errors against theory and data, and their cost.

One module per check (`hydrostatic`, `dam_break`, `laplace`, `rayleigh_taylor`, `free_decay`,
`sway`, and the limit sweep `density_ratio`), each a `spec.Check`: how to set up a run at a
given spacing and how to measure its error. `knobs` sweeps the solver's settings on a few
checks, `suite` runs the set, `execute` one run, and `results`, `chart` and `report` write the
outputs. The tests import the set-ups and formulas from here.
"""
