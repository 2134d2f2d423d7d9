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

``[sweep] sampling = "latin-hypercube"`` (default ``"random"``) stratifies the draws
instead: within each grid cell, each distribution factor's ``runs`` samples fall one in
each of ``runs`` equally likely strata of its distribution, in an order shuffled by the
study's seed, the cell and the factor alone (:func:`lhs_stratum`), each at a point of its
stratum drawn by the run's own generator. A run's values still depend on its id alone.

The factors a run can set, by name (:data:`FACTORS`):

- ``params.NAME``: the true plant's parameter ``NAME`` (any numeric field of
  :class:`~slungload.Params`); the controller keeps its own model;
- ``controller.model.NAME``: what the controller believes (``[controller.model]``);
- ``controller.kind``: the controller, by name;
- ``gains.NAME``: one gain of the controller (a number: all three axes alike for a
  per-axis gain);
- ``shaper.kind``: the shaper by name (``"none"`` for none), designed for the controller's
  model of the cable unless ``shaper.design_cable_length`` (m) says otherwise;
- ``initial.alpha``, ``initial.beta`` (rad), ``initial.yaw`` (rad): the start;
- ``duration`` (s): how long the run flies, > 0 (default the scenario's);
- ``scenario``: the scenario itself, by built-in name or file (each checked as the base
  ``scenario`` is; the environment factors must fit every one);
- ``environment.seed``: the seed of every Dryden turbulence of the scenario (an integer
  >= 0: one seed, one realisation);
- ``environment.wind.N.FIELD`` and ``disturbance.N.FIELD``: a number of the scenario's
  ``N``-th wind (``[[environment.wind]]``, counted from 0) or ``N``-th impact
  (``[[disturbance]]``), in that table's unit; ``FIELD.K`` for component ``K`` (0, 1, 2) of
  a vector (``environment.wind.0.velocity.0``). The field must be in the scenario's table.

``[sweep] keep`` keeps the full trajectories of some runs: ``"every 100"`` (runs 0, 100,
...) or a list of run ids; default none, only the metrics. ``[sweep] seed_turbulence =
true`` seeds every Dryden turbulence of each run with the run's ``seed`` (a Monte Carlo
over realisations); by default each run keeps the scenario's seeds (the same gusts for
every run, so that only the varied factors differ). A relative ``scenario`` path is read
from the spec file's folder (else from the working folder), and recorded as an absolute
one. :func:`load_study` also takes a built-in study's name
(:func:`builtin_studies`).

Everything in a spec is data: nothing is evaluated.
"""

from __future__ import annotations

import copy
import functools
import json
import math
import re
import tomllib
import warnings
from dataclasses import dataclass, field, fields
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from slungload import validation as check
from slungload.control import registry as controllers
from slungload.params import RANGES, UNITS, Params
from slungload.scenario import Scenario, ScenarioError, builtin_scenarios, load_scenario

__all__ = ["SweepError", "StudyStopped", "Factor", "Study", "FACTORS", "GRID_KINDS",
           "DISTRIBUTION_KINDS", "SAMPLINGS", "load_study", "run_seed", "lhs_stratum",
           "builtin_studies", "with_environment"]

#: Factor kinds crossed as a grid, and kinds drawn per run.
GRID_KINDS = ("values", "linspace")
DISTRIBUTION_KINDS = ("uniform", "normal", "truncnormal", "lognormal", "choice")
#: How the distribution factors are drawn: independently per run, or stratified.
SAMPLINGS = ("random", "latin-hypercube")
_PARAM_FIELDS = tuple(f.name for f in fields(Params) if f.name != "inertia")
#: The factor names a run can set (``NAME`` a :class:`Params` field, a gain's name).
FACTORS = ("scenario", "params.NAME", "controller.model.NAME", "controller.kind", "gains.NAME",
           "shaper.kind", "shaper.design_cable_length", "initial.alpha", "initial.beta",
           "initial.yaw", "duration", "environment.seed", "environment.wind.N.FIELD",
           "disturbance.N.FIELD")
_TEXT_FACTORS = ("scenario", "controller.kind", "shaper.kind")
_INTEGER_FACTORS = ("environment.seed",)
_WHOLE_NAMES = tuple(f for f in FACTORS if not f.endswith((".NAME", ".FIELD")))
#: environment.wind.N.FIELD[.K] and disturbance.N.FIELD[.K]
_ENV_NAME = re.compile(r"(environment\.wind|disturbance)\.(\d+)\.([A-Za-z_]\w*)(?:\.(\d))?")
MAX_RUNS = 10_000_000


class SweepError(ValueError):
    """A study's spec is wrong; the message is one line naming the factor or the key."""


class StudyStopped(RuntimeError):
    """A study stopped before its end (a worker died, an interrupt); the message says how
    many runs are kept and how to finish it."""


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
    def value_type(self) -> str:
        """What its values are: ``"str"`` (a name), ``"int"`` or ``"float"``."""
        return ("str" if self.name in _TEXT_FACTORS else
                "int" if self.name in _INTEGER_FACTORS else "float")

    @property
    def unit(self) -> str:
        """The unit of its values (``""`` for names, counts and gains)."""
        head, _, fld = self.name.rpartition(".")
        if head in ("params", "controller.model"):
            return UNITS.get(fld, "")
        if head == "initial":
            return "rad"
        return {"shaper.design_cable_length": "m", "duration": "s"}.get(self.name, "")

    @property
    def label(self) -> str:
        """Its name with its unit, for an axis: ``"params.m_load (kg)"``."""
        return f"{self.name} ({self.unit})" if self.unit else self.name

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
        if self.kind == "truncnormal":  # the inverse CDF of a uniform draw within its bounds
            return self.quantile(float(rng.uniform()))
        if self.kind == "lognormal":
            return float(rng.lognormal(*self.args))
        return self.args[int(rng.integers(len(self.args)))]  # choice

    def quantile(self, u: float) -> Any:
        """A distribution factor's value at the probability ``u`` (its inverse CDF).

        Parameters
        ----------
        u : float
            In (0, 1).

        Returns
        -------
        float or str
            ``lo + u (hi - lo)`` (uniform), ``mean + sd Phi^-1(u)`` (normal),
            ``mean + sd Phi^-1(Phi(a) + u (Phi(b) - Phi(a)))`` with ``a = (lo - mean) / sd``,
            ``b = (hi - mean) / sd`` (truncnormal, within [lo, hi]),
            ``exp(mu + sigma Phi^-1(u))`` (lognormal), or the ``floor(u n)``-th of the
            ``n`` choices.
        """
        from scipy.special import ndtr, ndtri  # here: import slungload need not load it

        if self.kind == "uniform":
            lo, hi = self.args
            return float(lo + u * (hi - lo))
        if self.kind == "normal":
            return float(self.args[0] + self.args[1] * ndtri(u))
        if self.kind == "truncnormal":
            mean, sd, lo, hi = self.args
            pa, pb = ndtr((lo - mean) / sd), ndtr((hi - mean) / sd)
            return float(min(max(mean + sd * ndtri(pa + u * (pb - pa)), lo), hi))
        if self.kind == "lognormal":
            return float(np.exp(self.args[0] + self.args[1] * ndtri(u)))
        return self.args[min(int(u * len(self.args)), len(self.args) - 1)]  # choice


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
    keep : tuple
        ``()`` (keep no trajectory), ``("every", n)`` or ``("ids", frozenset)``.
    spec : dict
        The spec as given, with scenario files as absolute paths (what a results folder
        records).
    seed_turbulence : bool
        Whether each run's Dryden turbulence is seeded by the run's seed.
    sampling : str
        One of :data:`SAMPLINGS`: how the distribution factors are drawn.

    Raises
    ------
    SweepError
        For a ``sampling`` not in :data:`SAMPLINGS`.
    """

    scenario: str
    factors: tuple
    runs: int
    seed: int
    keep: tuple = ()
    spec: dict = field(default_factory=dict, compare=False, repr=False)
    seed_turbulence: bool = False
    sampling: str = "random"

    def __post_init__(self) -> None:
        if self.sampling not in SAMPLINGS:
            raise SweepError(f"sampling = {self.sampling!r}: allowed are "
                             + ", ".join(repr(x) for x in SAMPLINGS))

    def kept(self, run_id: int) -> bool:
        """Whether run ``run_id`` keeps its full trajectory (``[sweep] keep``).

        Parameters
        ----------
        run_id : int
            The run's id.

        Returns
        -------
        bool
        """
        if not self.keep:
            return False
        if self.keep[0] == "every":
            return run_id % self.keep[1] == 0
        return run_id in self.keep[1]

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
        cell, sample = divmod(run_id, self.runs)
        out = {}
        for i, f in enumerate(self.factors):
            if f.is_grid:
                out[f.name] = picked[f.name]
            elif self.sampling == "random":
                out[f.name] = f.draw(rng)
            else:  # latin-hypercube (__post_init__ allows no other)
                # a point strictly inside stratum k: k + v is exact (v a multiple of
                # 2**-28, k < 2**24), and (k + v) / runs is below 1 for runs <= MAX_RUNS
                v = int(rng.integers(1, 2**28)) / 2.0**28
                k = lhs_stratum(self.seed, cell, i, self.runs, sample)
                out[f.name] = f.quantile((k + v) / self.runs)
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


def lhs_stratum(study_seed: int, cell: int, factor: int, runs: int, sample: int) -> int:
    """The stratum of a Latin hypercube sample: ``sample``'s place in a shuffle of
    ``range(runs)`` drawn from the study's seed, the grid cell and the factor alone.

    Parameters
    ----------
    study_seed : int
        The study's seed (>= 0).
    cell : int
        The grid cell (``run_id // runs``).
    factor : int
        The factor's place in the spec.
    runs : int
        Samples per cell: the number of strata.
    sample : int
        The sample in its cell (``run_id % runs``).

    Returns
    -------
    int
        In [0, runs): each stratum once over the cell's samples.
    """
    return int(_shuffle(study_seed, cell, factor, runs)[sample])


@functools.lru_cache(maxsize=8)
def _shuffle(study_seed: int, cell: int, factor: int, runs: int) -> np.ndarray:
    """The strata of a cell's samples for one factor (the spawn key, of three entries,
    is none of a run's, of one), kept for the next samples of the cell (4 bytes each)."""
    rng = np.random.default_rng(np.random.SeedSequence(study_seed,
                                                       spawn_key=(cell, factor, runs)))
    return rng.permutation(runs).astype(np.int32)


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
    if _ENV_NAME.fullmatch(name):
        return  # checked against the scenario's tables in load_study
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
    if name in _INTEGER_FACTORS:
        if kind not in ("values", "choice"):
            raise _err(name, f"{kind}: an integer factor takes values or choice")
        bad = [v for v in arg if not _is_int(v) or v < 0]
        if bad:
            raise _err(name, f"{kind}: {check.show(bad[0], 40)} must be an integer >= 0")
        return Factor(name, kind, tuple(int(v) for v in arg))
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
    if kind == "truncnormal":
        if len(a) != 4 or not a[1] > 0.0 or not a[2] < a[3]:
            raise _err(name, f"truncnormal = {check.show(arg, 40)}: must be [mean, sd, lo, "
                       "hi] with sd > 0 and lo < hi (a normal distribution kept within "
                       "[lo, hi])")
        from scipy.special import ndtr

        if not ndtr((a[3] - a[0]) / a[1]) - ndtr((a[2] - a[0]) / a[1]) > 1e-12:
            raise _err(name, f"truncnormal = {check.show(arg, 40)}: [lo, hi] lies too far "
                       "in the tail (probability below 1e-12); bring it nearer the mean")
        return Factor(name, kind, a)
    if len(a) != 2:
        raise _err(name, f"{kind} = {check.show(arg, 40)}: must be two numbers")
    if kind == "uniform" and not a[0] < a[1]:
        raise _err(name, f"uniform = {check.show(arg, 40)}: must be [lo, hi] with lo < hi")
    if kind in ("normal", "lognormal") and not a[1] > 0.0:
        raise _err(name, f"{kind} = {check.show(arg, 40)}: the spread (second number) must "
                   "be > 0")
    if kind == "normal":
        _outside_warning(name, a)
    return Factor(name, kind, a)


#: Share of a normal factor's draws beyond its field's range above which it warns.
OUTSIDE_WARN = 1e-3


def _outside_warning(name: str, args: tuple) -> None:
    """Warn of a normal factor on a parameter that draws values outside its range (runs
    that fail): a cable length of 1 m with a spread of 0.5 m is below 0 in 2.3 % of runs."""
    head, _, fld = name.rpartition(".")
    if head not in ("params", "controller.model") or fld not in RANGES:
        return
    from scipy.special import ndtr

    low, high = RANGES[fld]
    mean, sd = args
    share = float(ndtr((low - mean) / sd) + ndtr((mean - high) / sd))
    if share > OUTSIDE_WARN:
        unit = f" ({UNITS[fld]})" if UNITS.get(fld) else ""
        warnings.warn(f"[factors.{json.dumps(name[:60])}] normal = [{mean:g}, {sd:g}]: "
                      f"{100.0 * share:.3g} % of its draws fall outside {fld}'s range "
                      f"[{low:g}, {high:g}]{unit}, runs that fail; truncnormal = [mean, sd, "
                      "lo, hi] or lognormal = [mu, sigma] keeps them within",
                      check.InputWarning, stacklevel=4)


def builtin_studies() -> list[str]:
    """Names of the built-in studies.

    Returns
    -------
    list of str
        Sorted names of the specs shipped in ``slungload/sweep/studies`` (no suffix), each
        accepted by :func:`load_study`.
    """
    files = resources.files("slungload.sweep.studies")
    return sorted(p.name[:-5] for p in files.iterdir() if p.name.endswith(".toml"))


def _env_tables(env: dict, head: str) -> list:
    """The wind tables or the impact tables of an ``environment_spec``, as a list."""
    if head == "disturbance":
        return list(env.get("disturbance", []))
    winds = env.get("environment", {}).get("wind")
    return [] if winds is None else winds if isinstance(winds, list) else [winds]


def _env_target(sc: Scenario, name: str) -> str | None:
    """What is wrong with an environment factor's name for this scenario (None if fine)."""
    if name == "environment.seed":
        if not any(t.get("kind") == "dryden" for t in _env_tables(sc.environment_spec,
                                                                  "environment.wind")):
            return "the scenario has no Dryden turbulence to seed"
        return None
    head, n, fld, k = _ENV_NAME.fullmatch(name).groups()
    tables = _env_tables(sc.environment_spec, head)
    what = "[[environment.wind]]" if head == "environment.wind" else "[[disturbance]]"
    if int(n) >= len(tables):
        return f"the scenario has {len(tables)} {what} table(s), counted from 0"
    table = tables[int(n)]
    if fld not in table or fld == "kind":
        nums = [key for key, v in table.items() if key != "kind"]
        return f"{what} number {n} has no field {fld!r}; its fields are " + ", ".join(nums)
    v = table[fld]
    if isinstance(v, list) != (k is not None):
        return (f"{fld} is a vector: name a component, {name}.0 to .{len(v) - 1}"
                if k is None else f"{fld} is not a vector")
    if k is not None and int(k) >= len(v):
        return f"{fld} has {len(v)} components, counted from 0"
    if not check.is_number(v[int(k)] if k is not None else v):
        return f"{fld} is not a number"
    return None


def with_environment(env: dict, name: str, value: Any) -> dict:
    """An ``environment_spec`` with one environment factor set (the input unchanged).

    Parameters
    ----------
    env : dict
        A scenario's :attr:`~slungload.scenario.Scenario.environment_spec`.
    name : str
        ``environment.seed``, ``environment.wind.N.FIELD[.K]`` or
        ``disturbance.N.FIELD[.K]`` (see the module).
    value : int or float
        The value, in the field's unit.

    Returns
    -------
    dict
        A changed deep copy.
    """
    out = copy.deepcopy(env)
    if name == "environment.seed":
        for t in _env_tables(out, "environment.wind"):
            if t.get("kind") == "dryden":
                t["seed"] = int(value)
        return out
    head, n, fld, k = _ENV_NAME.fullmatch(name).groups()
    table = _env_tables(out, head)[int(n)]  # the same dicts as in out
    if k is None:
        table[fld] = value
    else:
        table[fld][int(k)] = value
    return out


def _resolve(name: str, folder: Path | None) -> str:
    """A scenario as a study records it: a built-in name, or a file's absolute path (a
    relative one read from the spec file's folder if it is there, else the working one)."""
    if check.name_key(name) in builtin_scenarios():
        return name
    if folder is not None and (folder / name).is_file():
        return str((folder / name).resolve())
    return str(Path(name).resolve()) if Path(name).is_file() else name


def _plain(value: Any) -> Any:
    """A spec's value as JSON can hold it (numpy scalars become Python numbers)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def _keep(src: str, keep: Any) -> tuple:
    if keep is None:
        return ()
    if isinstance(keep, str):
        m = re.fullmatch(r"every\s+(\d+)", keep.strip())
        if m and int(m.group(1)) >= 1:
            return ("every", int(m.group(1)))
    elif isinstance(keep, list) and all(_is_int(v) and v >= 0 for v in keep):
        return ("ids", frozenset(int(v) for v in keep))
    raise SweepError(f"{src}: [sweep] keep = {check.show(keep, 40)}: must be \"every N\" "
                     "(N >= 1) or a list of run ids")


def _read_spec(spec: str | Path | dict) -> tuple[dict, str, Path | None]:
    """The spec's tables, what to call it in messages, and the folder it was read from."""
    if isinstance(spec, dict):
        return spec, "spec", None
    builtin = {check.name_key(n): n for n in builtin_studies()}
    if isinstance(spec, str) and check.name_key(spec) in builtin:
        name = builtin[check.name_key(spec)]
        text = resources.files("slungload.sweep.studies").joinpath(f"{name}.toml").read_text(
            encoding="utf-8")
        return tomllib.loads(text), name, None
    path = Path(spec)
    if not path.is_file() and path.suffix != ".toml":
        raise SweepError(f"study {check.show(str(spec), 240)}: unknown; built-in studies are "
                         + ", ".join(builtin_studies()) + ", or give the path of a .toml file")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise SweepError(f"{check.show(str(path), 240)}: cannot read it ({exc.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise SweepError(f"{check.show(str(path), 240)}: malformed TOML: {exc}") from None
    return data, path.name, path.parent


def load_study(spec: str | Path | dict, quiet: bool = False) -> Study:
    """Read and check a study's spec.

    Parameters
    ----------
    spec : str, Path or dict
        A built-in study's name (:func:`builtin_studies`), a TOML file's path, or the spec
        as a dict (as :func:`tomllib.load` gives it).
    quiet : bool
        Give no warnings: for a spec read back from a study's folder, whose warnings were
        given when it was run.

    Returns
    -------
    Study

    Raises
    ------
    SweepError
        One line naming the spec's file (or ``spec`` for a dict), the key or the factor,
        and what is allowed.

    Warns
    -----
    slungload.validation.InputWarning
        For a ``normal`` factor whose draws fall outside its parameter's range (runs that
        fail), naming the file and the factor.
    """
    data, src, folder = _read_spec(spec)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", check.InputWarning)
        try:
            study = _load_study(data, src, folder)
        except SweepError as exc:
            if str(exc).startswith(f"{src}: "):
                raise
            raise SweepError(f"{src}: {exc}") from None
    for w in [] if quiet else caught:  # each said of the file, as the errors are
        if issubclass(w.category, check.InputWarning):
            warnings.warn(f"{src}: {w.message}", w.category, stacklevel=2)
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return study


def _load_study(data: dict, src: str, folder: Path | None) -> Study:
    """:func:`load_study` on the spec read: the study, or a :class:`SweepError`."""
    extra = set(data) - {"sweep", "factors"}
    if extra:
        raise SweepError(f"{src}: unknown section [{sorted(extra)[0]}]; allowed are [sweep], "
                         "[factors]")
    head = data.get("sweep")
    if not isinstance(head, dict) or "scenario" not in head:
        raise SweepError(f"{src}: [sweep] scenario is required (a built-in name or a file)")
    unknown = set(head) - {"scenario", "runs", "seed", "keep", "seed_turbulence", "sampling"}
    if unknown:
        raise SweepError(f"{src}: [sweep] unknown key {sorted(unknown)[0]!r}; allowed are "
                         "scenario, runs, seed, keep, seed_turbulence, sampling")
    sampling = check.lookup(f"{src}: [sweep] sampling", head.get("sampling", "random"),
                            SAMPLINGS, error=SweepError)
    scenario = head["scenario"]
    if not isinstance(scenario, str):
        raise SweepError(f"{src}: [sweep] scenario = {check.show(scenario, 40)}: must be a "
                         "name or a path")
    scenario = _resolve(scenario, folder)
    seed_turbulence = head.get("seed_turbulence", False)
    if not isinstance(seed_turbulence, bool):
        raise SweepError(f"{src}: [sweep] seed_turbulence = {check.show(seed_turbulence, 40)}"
                         ": must be true or false")
    try:
        base = load_scenario(scenario)
    except ScenarioError as exc:
        raise SweepError(f"{src}: [sweep] {exc}") from None
    table = data.get("factors", {})
    if not isinstance(table, dict):
        raise SweepError(f"{src}: [factors] must be a table of factors")
    factors = tuple(_factor(k, v) for k, v in table.items())
    scenarios = [base]
    for i, f in enumerate(factors):
        if f.name == "scenario":
            names = [_resolve(v, folder) for v in f.args]
            factors = factors[:i] + (Factor(f.name, f.kind, tuple(names)),) + factors[i + 1:]
            for v in names:
                try:
                    scenarios.append(load_scenario(v))
                except ScenarioError as exc:
                    raise _err(f.name, str(exc)) from None
    for f in factors:
        if f.name.startswith(("environment.", "disturbance.")):
            for sc in scenarios:
                wrong = _env_target(sc, f.name)
                if wrong:
                    raise _err(f.name, f"{sc.name}: {wrong}")
    if seed_turbulence:
        if any(f.name == "environment.seed" for f in factors):
            raise SweepError(f"{src}: [sweep] seed_turbulence and the factor environment.seed"
                             ": give one (the run's seed, or the factor's)")
        for sc in scenarios:
            if _env_target(sc, "environment.seed"):
                raise SweepError(f"{src}: [sweep] seed_turbulence: {sc.name}: the scenario "
                                 "has no Dryden turbulence to seed")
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
    study = Study(scenario=scenario, factors=factors, runs=int(runs), seed=int(seed),
                  keep=_keep(src, head.get("keep")), seed_turbulence=seed_turbulence,
                  sampling=sampling,
                  spec=_plain({"sweep": {**head, "scenario": scenario},
                               "factors": {**table, **{f.name: {f.kind: list(f.args)}
                                                       for f in factors
                                                       if f.name == "scenario"}}}))
    if study.n_runs > MAX_RUNS:
        raise SweepError(f"{src}: the study makes {study.n_runs} runs, more than {MAX_RUNS}")
    if study.keep and study.keep[0] == "ids" and max(study.keep[1], default=0) >= study.n_runs:
        raise SweepError(f"{src}: [sweep] keep: run id {max(study.keep[1])} is not in "
                         f"[0, {study.n_runs})")
    kinds = {sc.controller for sc in scenarios}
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
