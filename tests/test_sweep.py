"""Studies of many runs (slungload.sweep): specs, seeds, rows, executors.

The physics check: a grid over the true load mass, the model-based controller keeping its
own 0.3 kg, holds the hovering quadrotor off its set-point by the closed form of
tests/test_plant_and_belief.py, ``g (m_b - m_t) / (k_p (m + m_b))``, run for run.
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import slungload as sl
from slungload.shaping.registry import design_from_spec
from slungload.sweep import (
    RunSpec,
    SweepError,
    load_study,
    run_many,
    run_one,
    run_seed,
    run_specs,
)

G = 9.80665


def _spec(factors: dict, **sweep) -> dict:
    return {"sweep": {"scenario": "hover", **sweep}, "factors": factors}


def test_grid_over_the_true_load_follows_the_closed_form() -> None:
    study = load_study(_spec({"params.m_load": {"values": [0.24, 0.3, 0.36]}}))
    assert study.n_runs == 3
    rows = run_many(run_specs(study))
    nominal = sl.Params.sadr2014()
    kp = sl.run_scenario("hover", duration=0.01).info["gains"]["kp_pos"][2]
    for row in rows:
        assert row["error"] is None and row["event"] is None and row["completed"]
        want = abs(G * (nominal.m_load - row["params.m_load"])
                   / (kp * (nominal.m + nominal.m_load)))
        assert row["final_position_error_m"] == pytest.approx(want, rel=1e-6, abs=1e-9)
    assert rows[1]["final_position_error_m"] < 1e-9  # the load it believes in


def test_grid_crossing_order_and_monte_carlo_draws() -> None:
    study = load_study(_spec({"params.m_load": {"linspace": [0.2, 0.4, 3]},
                              "controller.kind": {"values": ["mba", "pid"]},
                              "params.cable_length": {"uniform": [0.9, 1.1]}},
                             runs=4, seed=7))
    assert study.n_runs == 3 * 2 * 4
    vals = [study.values(i) for i in range(study.n_runs)]
    # the last grid factor varies fastest, each cell holds `runs` consecutive ids
    assert [v["controller.kind"] for v in vals[:9:4]] == ["mba", "pid", "mba"]
    assert [v["params.m_load"] for v in vals[::8]] == pytest.approx([0.2, 0.3, 0.4])
    lengths = [v["params.cable_length"] for v in vals]
    assert all(0.9 <= x < 1.1 for x in lengths) and len(set(lengths)) == len(lengths)
    # a run's values and seed depend on the study's seed and its id alone
    assert [study.values(i) for i in reversed(range(study.n_runs))][::-1] == vals
    assert run_seed(7, 5) == run_seed(7, 5) != run_seed(7, 6) != run_seed(8, 6)
    other = load_study(_spec({"params.cable_length": {"uniform": [0.9, 1.1]}}, runs=4,
                             seed=8))
    assert other.values(0) != study.values(0)


def test_latin_hypercube_puts_one_sample_in_each_stratum() -> None:
    """[sweep] sampling = "latin-hypercube": in each grid cell, each distribution factor's
    `runs` samples fall one in each of `runs` equally likely strata (its CDF at the
    sample, times runs, floored, is a permutation), the factors shuffled apart; a run's
    values depend on its id alone; the normal's stratified mean is far closer to the
    true mean than the sd / sqrt(n) of independent draws."""
    from scipy.special import ndtr

    n = 200
    study = load_study(_spec({"controller.kind": {"values": ["mba", "pid"]},
                              "params.m_load": {"uniform": [0.2, 0.4]},
                              "params.cable_length": {"normal": [1.0, 0.1]},
                              "initial.beta": {"lognormal": [-3.0, 0.5]},
                              "shaper.kind": {"choice": ["zv", "zvd", "ei", "none"]}},
                             runs=n, seed=11, sampling="latin-hypercube"))
    vals = [study.values(i) for i in range(study.n_runs)]
    for cell in (vals[:n], vals[n:]):
        m = np.array([v["params.m_load"] for v in cell])
        r = np.array([v["params.cable_length"] for v in cell])
        b = np.array([v["initial.beta"] for v in cell])
        strata = [np.floor((m - 0.2) / 0.2 * n), np.floor(ndtr((r - 1.0) / 0.1) * n),
                  np.floor(ndtr((np.log(b) + 3.0) / 0.5) * n)]
        for k in strata:
            assert sorted(k.astype(int)) == list(range(n))
        assert not np.array_equal(strata[0], strata[1])
        assert abs(r.mean() - 1.0) < 0.1 / np.sqrt(n) / 10
        counts = {x: sum(v["shaper.kind"] == x for v in cell) for x in ("zv", "zvd", "ei")}
        assert counts == {"zv": n // 4, "zvd": n // 4, "ei": n // 4}
    assert vals[0]["params.m_load"] != vals[n]["params.m_load"]  # cells shuffled apart
    assert [study.values(i) for i in reversed(range(study.n_runs))][::-1] == vals
    with pytest.raises(SweepError, match=r"\[sweep\] sampling = 'sobol': allowed are "):
        load_study(_spec({}, sampling="sobol"))


def test_a_process_pool_gives_the_same_rows() -> None:
    study = load_study(_spec({"params.m_load": {"normal": [0.3, 0.03]},
                              "initial.alpha": {"uniform": [-0.2, 0.2]}}, runs=6, seed=3))
    specs = run_specs(study)
    here = run_many(specs)
    ctx = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=2, mp_context=ctx) as pool:
        there = run_many(specs, executor=pool, chunk_size=2)
    assert there == here  # float for float, in the order of the specs
    assert [r["run_id"] for r in there] == list(range(6))


def test_a_failed_run_is_a_row_and_the_study_goes_on() -> None:
    study = load_study(_spec({"gains.kp_pos": {"values": [-1.0, 4.0]}}))
    bad, good = run_many(run_specs(study))
    assert bad["error"] is not None and "kp_pos" in bad["error"]
    assert bad.get("completed") is None
    assert good["error"] is None and good["completed"]
    row = run_one(RunSpec("hover", (("gains.no_such_gain", 1.0),)))  # a spec made by hand
    assert "no_such_gain" in row["error"]


def test_shaper_designed_for_another_cable() -> None:
    """A ZVD designed for the true 1 m cable leaves less swing than one designed for
    0.5 m (frequency ratio 1/sqrt(2), where ZVD's residual is cos^2(pi r / 2) ~ 0.19)."""
    study = {"sweep": {"scenario": "line_curve_line"},
             "factors": {"shaper.kind": {"values": ["zvd"]},
                         "shaper.design_cable_length": {"values": [1.0, 0.5]}}}
    right, wrong = run_many(run_specs(load_study(study)))
    assert right["error"] is None and wrong["error"] is None
    assert right["residual_swing_settled_deg"] < 0.5 * wrong["residual_swing_settled_deg"]


@pytest.mark.parametrize(("spec", "needle"), [
    (_spec({"params.no_such": {"values": [1.0]}}), '[factors."params.no_such"] unknown factor'),
    (_spec({"wind.speed": {"values": [1.0]}}), "unknown factor"),
    (_spec({"params.m_load": {"uniform": [0.4, 0.2]}}, runs=2), "lo < hi"),
    (_spec({"params.m_load": {"normal": [0.3, 0.0]}}, runs=2), "must be > 0"),
    (_spec({"params.m_load": {"linspace": [0.1, 0.2, 0]}}), "n an integer >= 1"),
    (_spec({"params.m_load": {"values": []}}), "non-empty array"),
    (_spec({"params.m_load": {"values": ["heavy"]}}), "finite numbers"),
    (_spec({"params.m_load": {"values": [1.0], "uniform": [0, 1]}}), "exactly one"),
    (_spec({"params.m_load": {"between": [0, 1]}}), "unknown key 'between'"),
    (_spec({"controller.kind": {"values": ["lqr9"]}}), "lqr9"),
    (_spec({"gains.kp_typo": {"values": [1.0]}}), '[factors."gains.kp_typo"] not a gain'),
    (_spec({"shaper.kind": {"uniform": [0, 1]}}, runs=2), "takes values or choice"),
    (_spec({"params.m_load": {"uniform": [0.2, 0.4]}}), "runs is required"),
    (_spec({}, runs=0), "runs = 0"),
    (_spec({}, seed=-1), "seed = -1"),
    ({"sweep": {"scenario": "no_such_scenario"}}, "no_such_scenario"),
    ({"sweep": {"scenario": "hover"}, "params": {}}, "unknown section [params]"),
    ({"sweep": {}}, "[sweep] scenario is required"),
])
def test_bad_specs_name_what_is_wrong(spec: dict, needle: str) -> None:
    with pytest.raises(SweepError) as info:
        load_study(spec)
    msg = str(info.value)
    assert needle in msg and "\n" not in msg


def test_spec_from_a_toml_file(tmp_path: Path) -> None:
    path = tmp_path / "study.toml"
    path.write_text('[sweep]\nscenario = "hover"\nruns = 2\nseed = 1\n\n'
                    '[factors."params.m_load"]\nuniform = [0.25, 0.35]\n', encoding="utf-8")
    study = load_study(path)
    assert study.n_runs == 2 and study.seed == 1
    bad = tmp_path / "bad.toml"
    bad.write_text("[sweep\n", encoding="utf-8")
    with pytest.raises(SweepError, match="malformed TOML"):
        load_study(bad)


@pytest.mark.parametrize("values", [
    (("params.m_load", 0.25),),
    (("shaper.kind", "zvd"), ("params.cable_length", 0.8)),
    (("shaper.kind", "ei"), ("shaper.design_cable_length", 1.3)),
])
def test_a_study_run_is_run_scenario_float_for_float(values: tuple) -> None:
    """The runs of a process share the scenario's remembered samples: the row is still
    the metrics of the same flight flown on its own by run_scenario, bit for bit, run
    after run (the second run takes the samples the first one made)."""
    v = dict(values)
    p = sl.Params.sadr2014().replace(**{k[len("params."):]: x for k, x in v.items()
                                        if k.startswith("params.")})
    shaper = v.get("shaper.kind")
    if "shaper.design_cable_length" in v:
        shaper = design_from_spec(shaper, cable_length=v["shaper.design_cable_length"])
    want = sl.run_scenario("line_curve_line", shaper=shaper, params=p).metrics()
    want.pop("event")
    for run_id in (0, 1):
        row = run_one(RunSpec("line_curve_line", values, 0, run_id))
        assert row["error"] is None
        assert {k: row[k] for k in want} == want
