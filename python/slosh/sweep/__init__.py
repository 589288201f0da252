"""`slosh sweep`: a grid of runs of one case (response amplitude operators), on a Dask cluster.

`grid` turns `--vary KEY=SPEC` into values, `ids` names a point by its values, `plan` makes
each point's validated case, `store` is the sweep directory on disk, `point` runs one point
(on a worker), `cluster` schedules the points on `dask.distributed`, `progress` shows them,
`theory` gives a point's linear response (`slosh.theory.modes`), `dataset` writes the results table
and `execute` puts these together. Dask is imported only by `cluster`, when a sweep runs.
"""
