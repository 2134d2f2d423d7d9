"""A study: a base scenario, its factors, and the runs they make.

A spec (TOML, or the same as a dict)::

    [sweep]
    scenario = "square"        # a built-in name or a scenario file
    runs = 100                 # Monte Carlo samples per grid cell (default 1)
    seed = 2014                # the study's seed (default 0)

    [factors."params.m_load"]
    uniform = [0.21, 0.39]     # kg
    [factors."shaper.kind"]
    values = ["zv", "zvd"]

A factor is a **grid**, crossed with the other grids (``values = [...]`` or ``linspace =
[lo, hi, n]``), or a **distribution**, drawn for each run (``uniform = [lo, hi]``,
``normal = [mean, sd]``, ``lognormal = [mu, sigma]`` of the logarithm, ``choice =
[...]``). The runs are every cell of the grids, ``runs`` times each; a study with a
distribution needs ``runs``. Run ``i`` (its ``run_id``, in the order of the cells, then
of the samples) draws its distribution factors, in the order the spec gives them, from a
generator seeded by the study's seed and ``i`` alone (:func:`run_seed`): a run's values
and its seed never depend on which worker flies it, or when.

The factors a run can set, by name (:data:`FACTORS`):

- ``params.NAME``: the true plant's parameter ``NAME`` (any numeric field of
  :class:`~slungload.Params`); the controller keeps its own model;
- ``controller.model.NAME``: what the controller believes (``[controller.model]``);
- ``controller.kind``: the controller, by name;
- ``gains.NAME``: one gain of the controller (a number: all three axes alike for a
  per-axis gain);
- ``shaper.kind``: the shaper by name (``"none"`` for none), designed for the controller's
  model of the cable unless ``shaper.design_cable_length`` (m) says otherwise;
- ``initial.alpha``, ``initial.beta`` (rad), ``initial.yaw`` (rad): the start.

Everything in a spec is data: nothing is evaluated.
"""

from __future__ import annotations

import json
import math
import tomllib
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from slungload import validation as check
from slungload.control import registry as controllers
from slungload.params import Params
from slungload.scenario import ScenarioError, load_scenario

__all__ = ["SweepError", "Factor", "Study", "FACTORS", "GRID_KINDS", "DISTRIBUTION_KINDS",
           "load_study", "run_seed"]

#: Factor kinds crossed as a grid, and kinds drawn per run.
GRID_KINDS = ("values", "linspace")
DISTRIBUTION_KINDS = ("uniform", "normal", "lognormal", "choice")
_PARAM_FIELDS = tuple(f.name for f in fields(Params) if f.name != "inertia")
#: The factor names a run can set (``NAME`` a :class:`Params` field, a gain's name).
FACTORS = ("params.NAME", "controller.model.NAME", "controller.kind", "gains.NAME",
           "shaper.kind", "shaper.design_cable_length", "initial.alpha", "initial.beta",
           "initial.yaw")
_TEXT_FACTORS = ("controller.kind", "shaper.kind")
_WHOLE_NAMES = tuple(f for f in FACTORS if not f.endswith(".NAME"))
MAX_RUNS = 10_000_000


class SweepError(ValueError):
    """A study's spec is wrong; the message is one line naming the factor or the key."""


@dataclass(frozen=True)
class Factor:
    """One factor of a study.

    Parameters
    ----------
    name : str
        What it sets (see the module): ``"params.m_load"``, ``"shaper.kind"``, ...
    kind : str
        One of :data:`GRID_KINDS` or :data:`DISTRIBUTION_KINDS`.
    args : tuple
        The kind's arguments as the spec gives them (``linspace``: lo, hi, n).
    """

    name: str
    kind: str
    args: tuple

    @property
    def is_grid(self) -> bool:
        """Whether it is crossed (a grid) rather than drawn per run."""
        return self.kind in GRID_KINDS

    def levels(self) -> list:
        """A grid factor's values, in order.

        Returns
        -------
        list
            The values (numbers in the factor's unit, or names).
        """
        if self.kind == "values":
            return list(self.args)
        lo, hi, n = self.args
        return [float(v) for v in np.linspace(lo, hi, n)]

    def draw(self, rng: np.random.Generator) -> Any:
        """One value of a distribution factor.

        Parameters
        ----------
        rng : numpy.random.Generator
            The run's generator.

        Returns
        -------
        float or str
            The value drawn.
        """
        if self.kind == "uniform":
            return float(rng.uniform(*self.args))
        if self.kind == "normal":
            return float(rng.normal(*self.args))
        if self.kind == "lognormal":
            return float(rng.lognormal(*self.args))
        return self.args[int(rng.integers(len(self.args)))]  # choice


@dataclass(frozen=True)
class Study:
    """A parsed study: its scenario, factors, samples per cell and seed.

    Parameters
    ----------
    scenario : str
        A built-in scenario name or a scenario file's path.
    factors : tuple of Factor
        In the spec's order.
    runs : int
        Samples per grid cell.
    seed : int
        The study's seed.
    """

    scenario: str
    factors: tuple
    runs: int
    seed: int

    @property
    def n_runs(self) -> int:
        """How many runs the study makes."""
        cells = math.prod(len(f.levels()) for f in self.factors if f.is_grid)
        return cells * self.runs

    def values(self, run_id: int) -> dict:
        """The factor values of run ``run_id``, in the spec's order of the factors.

        Parameters
        ----------
        run_id : int
            In [0, :attr:`n_runs`).

        Returns
        -------
        dict
            Factor name to value.
        """
        if not 0 <= run_id < self.n_runs:
            raise SweepError(f"run_id = {run_id}: must be in [0, {self.n_runs})")
        grids = [f for f in self.factors if f.is_grid]
        cell = run_id // self.runs
        picked = {}
        for f in reversed(grids):  # the last grid factor varies fastest
            levels = f.levels()
            cell, i = divmod(cell, len(levels))
            picked[f.name] = levels[i]
        rng = np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(run_id,)))
        out = {}
        for f in self.factors:
            out[f.name] = picked[f.name] if f.is_grid else f.draw(rng)
        return out


def run_seed(study_seed: int, run_id: int) -> int:
    """The seed of run ``run_id`` of a study: from the study's seed and the id alone.

    Parameters
    ----------
    study_seed : int
        The study's seed (>= 0).
    run_id : int
        The run's id (>= 0).

    Returns
    -------
    int
        A 32-bit seed (for the run's turbulence, say).
    """
    ss = np.random.SeedSequence(study_seed, spawn_key=(run_id,))
    return int(ss.generate_state(1)[0])


def _is_int(v: Any) -> bool:
    return isinstance(v, int | np.integer) and not isinstance(v, bool)


def _err(factor: str, msg: str) -> SweepError:
    return SweepError(f"[factors.{json.dumps(factor[:60])}] {msg}")  # as TOML writes it


def _check_name(name: str) -> None:
    """Refuse a factor name nothing answers to (the controller's gains are checked when
    the run is built)."""
    head, _, field = name.rpartition(".")
    if name in _WHOLE_NAMES:
        return
    if head in ("params", "controller.model") and field in _PARAM_FIELDS:
        return
    if head == "gains" and field:
        return
    raise _err(name, "unknown factor; allowed are " + ", ".join(FACTORS)
               + " (NAME a Params field or a gain)")


def _number(name: str, key: str, v: Any) -> float:
    if not check.is_number(v) or not math.isfinite(float(v)):
        raise _err(name, f"{key}: {check.show(v, 40)} must be finite numbers")
    return float(v)


def _factor(name: Any, table: Any) -> Factor:
    if not isinstance(name, str):
        raise SweepError(f"[factors] {check.show(name, 40)}: a factor's name is a string")
    if not isinstance(table, dict):
        raise _err(name, "must be a table with one of "
                   + ", ".join(GRID_KINDS + DISTRIBUTION_KINDS))
    kinds = [k for k in table if k in GRID_KINDS + DISTRIBUTION_KINDS]
    unknown = [k for k in table if k not in GRID_KINDS + DISTRIBUTION_KINDS]
    if unknown:
        raise _err(name, f"unknown key {check.show(unknown[0], 40)}; allowed are one of "
                   + ", ".join(GRID_KINDS + DISTRIBUTION_KINDS))
    if len(kinds) != 1:
        raise _err(name, "give exactly one of " + ", ".join(GRID_KINDS + DISTRIBUTION_KINDS))
    kind = kinds[0]
    _check_name(name)
    arg = table[kind]
    if not isinstance(arg, list) or not arg:
        raise _err(name, f"{kind} = {check.show(arg, 40)}: must be a non-empty array")
    text = name in _TEXT_FACTORS
    if kind in ("values", "choice"):
        if text:
            bad = [v for v in arg if not isinstance(v, str)]
            if bad:
                raise _err(name, f"{kind}: {check.show(bad[0], 40)} must be a name (string)")
            return Factor(name, kind, tuple(arg))
        return Factor(name, kind, tuple(_number(name, kind, v) for v in arg))
    if text:
        raise _err(name, f"{kind}: a named factor takes values or choice")
    if kind == "linspace":
        if len(arg) != 3 or not _is_int(arg[2]) or arg[2] < 1:
            raise _err(name, f"linspace = {check.show(arg, 40)}: must be [lo, hi, n] with "
                       "n an integer >= 1")
        return Factor(name, kind, (_number(name, kind, arg[0]), _number(name, kind, arg[1]),
                                   int(arg[2])))
    a = tuple(_number(name, kind, v) for v in arg)
    if len(a) != 2:
        raise _err(name, f"{kind} = {check.show(arg, 40)}: must be two numbers")
    if kind == "uniform" and not a[0] < a[1]:
        raise _err(name, f"uniform = {check.show(arg, 40)}: must be [lo, hi] with lo < hi")
    if kind in ("normal", "lognormal") and not a[1] > 0.0:
        raise _err(name, f"{kind} = {check.show(arg, 40)}: the spread (second number) must "
                   "be > 0")
    return Factor(name, kind, a)


def load_study(spec: str | Path | dict) -> Study:
    """Read and check a study's spec.

    Parameters
    ----------
    spec : str, Path or dict
        A TOML file's path, or the spec as a dict (as :func:`tomllib.load` gives it).

    Returns
    -------
    Study

    Raises
    ------
    SweepError
        One line naming the key or the factor, and what is allowed.
    """
    if isinstance(spec, dict):
        data, src = spec, "spec"
    else:
        path = Path(spec)
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except OSError as exc:
            raise SweepError(f"{path}: cannot read it ({exc.strerror})") from None
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise SweepError(f"{path}: malformed TOML: {exc}") from None
        src = path.name
    extra = set(data) - {"sweep", "factors"}
    if extra:
        raise SweepError(f"{src}: unknown section [{sorted(extra)[0]}]; allowed are [sweep], "
                         "[factors]")
    head = data.get("sweep")
    if not isinstance(head, dict) or "scenario" not in head:
        raise SweepError(f"{src}: [sweep] scenario is required (a built-in name or a file)")
    unknown = set(head) - {"scenario", "runs", "seed"}
    if unknown:
        raise SweepError(f"{src}: [sweep] unknown key {sorted(unknown)[0]!r}; allowed are "
                         "scenario, runs, seed")
    scenario = head["scenario"]
    if not isinstance(scenario, str):
        raise SweepError(f"{src}: [sweep] scenario = {check.show(scenario, 40)}: must be a "
                         "name or a path")
    try:
        base = load_scenario(scenario)
    except ScenarioError as exc:
        raise SweepError(f"{src}: [sweep] {exc}") from None
    table = data.get("factors", {})
    if not isinstance(table, dict):
        raise SweepError(f"{src}: [factors] must be a table of factors")
    factors = tuple(_factor(k, v) for k, v in table.items())
    drawn = any(not f.is_grid for f in factors)
    runs = head.get("runs", None)
    if runs is None:
        if drawn:
            raise SweepError(f"{src}: [sweep] runs is required with a distribution factor "
                             "(how many samples)")
        runs = 1
    if not _is_int(runs) or not 1 <= runs <= MAX_RUNS:
        raise SweepError(f"{src}: [sweep] runs = {check.show(runs, 40)}: must be an integer "
                         f"in [1, {MAX_RUNS}]")
    seed = head.get("seed", 0)
    if not _is_int(seed) or seed < 0:
        raise SweepError(f"{src}: [sweep] seed = {check.show(seed, 40)}: must be an integer "
                         ">= 0")
    study = Study(scenario=scenario, factors=factors, runs=int(runs), seed=int(seed))
    if study.n_runs > MAX_RUNS:
        raise SweepError(f"{src}: the study makes {study.n_runs} runs, more than {MAX_RUNS}")
    kinds = {base.controller}
    for f in factors:
        if f.name == "controller.kind":
            for v in f.args:
                kinds.add(check.lookup(f"[factors.\"controller.kind\"] {f.kind}", v,
                                       controllers.CONTROLLERS, error=SweepError))
    gains = {g for k in kinds for g in controllers.make_gains(k).as_dict()}
    for f in factors:
        if f.name.startswith("gains.") and f.name[len("gains."):] not in gains:
            raise _err(f.name, "not a gain of " + ", ".join(sorted(kinds)) + "; their gains "
                       "are " + ", ".join(sorted(gains)))
    return study
