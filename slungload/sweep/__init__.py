"""Robustness studies: many runs of a scenario, their factors varied (grids, Monte Carlo).

:func:`load_study` reads a spec (:mod:`slungload.sweep.spec`), :func:`run_specs` gives
its runs, :func:`run_many` flies them, here or through any executor
(:mod:`slungload.sweep.runs`).
"""

from slungload.sweep.runs import RunSpec, run_many, run_one, run_specs
from slungload.sweep.spec import Factor, Study, SweepError, load_study, run_seed

__all__ = ["RunSpec", "run_one", "run_many", "run_specs", "Factor", "Study", "SweepError",
           "load_study", "run_seed"]
