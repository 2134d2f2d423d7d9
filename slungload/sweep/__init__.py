"""Robustness studies: many runs of a scenario, their factors varied (grids, Monte Carlo).

:func:`run` flies a study and gives its table; :func:`load` reads a study's folder back and
:func:`to_xarray` gives a grid study one dimension per factor. Below them:
:func:`load_study` reads a spec (:mod:`slungload.sweep.spec`), :func:`run_specs` gives its
runs, :func:`run_one` flies one and :func:`run_many` many, here or through any executor
(:mod:`slungload.sweep.runs`); :mod:`~slungload.sweep.store` keeps the rows on disk,
:mod:`~slungload.sweep.execute` sends the runs out, :mod:`~slungload.sweep.cluster` brings a
Dask cluster.
"""

from slungload.sweep.execute import local_pool, run
from slungload.sweep.runs import RunSpec, run_chunk, run_many, run_one, run_spec, run_specs
from slungload.sweep.spec import (
    Factor,
    Study,
    StudyStopped,
    SweepError,
    builtin_studies,
    load_study,
    run_seed,
)
from slungload.sweep.store import load, to_xarray

__all__ = ["run", "load", "to_xarray", "local_pool", "RunSpec", "run_one", "run_chunk",
           "run_many", "run_spec", "run_specs", "Factor", "Study", "StudyStopped", "SweepError",
           "builtin_studies", "load_study", "run_seed"]
