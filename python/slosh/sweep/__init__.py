"""`slosh sweep`: a grid of runs of one case (response amplitude operators), on a Dask cluster.

`grid` turns `--vary KEY=SPEC` into points, `ids` names each point by its parameters, `store`
is the sweep directory on disk, `point` runs one point (on a worker), `cluster` schedules the
points on `dask.distributed`, `theory` gives the linear response of `slosh.modes` for a point,
`dataset` writes the results table. Dask is imported only by `cluster`.
"""
