"""The true plant and the controller's model of it are apart (run_scenario, TOML).

The physics check: the model-based controller's position loop is a PD (no integrator)
and its thrust compensates the weight of the load it believes in, ``(m + m_b)(a_c + g)``
on a hanging load. Hovering a load of true mass ``m_t``, the vertical equilibrium
``(m + m_b)(a_c + g) = (m + m_t) g`` with ``a_c = k_p (z_d - z)`` puts the quadrotor at

    z - z_d = g (m_b - m_t) / (k_p (m + m_b)),

above the set-point for a lighter load than believed, and at the set-point when the
controller knows the load.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

import slungload as sl
from slungload.scenario import ScenarioError, load_scenario, run_scenario

G = 9.80665


def _offset(res: sl.SimResult) -> float:
    return float(res.state[-1, 2] - res.reference[-1, 2])


def _predicted(m: float, believed: float, true: float, kp: float) -> float:
    return G * (believed - true) / (kp * (m + believed))


def test_params_change_the_plant_only() -> None:
    nominal = sl.Params.sadr2014()
    light = nominal.replace(m_load=0.8 * nominal.m_load)
    res = run_scenario("hover", params=light, duration=20.0)
    assert res.info["params"]["m_load"] == light.m_load
    assert res.info["controller_params"]["m_load"] == nominal.m_load
    kp = res.info["gains"]["kp_pos"][2]
    want = _predicted(nominal.m, nominal.m_load, light.m_load, kp)
    assert want > 0.05  # a lighter load than believed: the quadrotor sits above
    assert _offset(res) == pytest.approx(want, rel=1e-6)
    knows = run_scenario("hover", params=light, controller_params=light, duration=20.0)
    assert abs(_offset(knows)) < 1e-9


def test_toml_controller_model(tmp_path: Path) -> None:
    path = tmp_path / "believes.toml"
    path.write_text(
        '[scenario]\nduration = 20.0\n\n[trajectory]\nkind = "hover"\n'
        'position = [0.0, 0.0, 2.0]\n\n[initial]\nposition = [0.0, 0.0, 2.0]\n\n'
        '[params]\nm_load = 0.3\n\n[controller]\nkind = "mba"\n\n'
        '[controller.model]\nm_load = 0.36\n', encoding="utf-8")
    sc = load_scenario(path)
    assert sc.params.m_load == 0.3 and sc.controller_params.m_load == 0.36
    assert sc.controller_params.m == sc.params.m  # the other keys from [params]
    res = run_scenario(sc)
    kp = res.info["gains"]["kp_pos"][2]
    assert _offset(res) == pytest.approx(_predicted(sc.params.m, 0.36, 0.3, kp), rel=1e-6)


def test_a_shaper_by_name_is_designed_for_the_belief() -> None:
    p15 = sl.Params.sadr2014(cable_length=1.5)
    believed = run_scenario("square", params=p15, shaper="zvd", duration=1.0)
    knows = run_scenario("square", params=p15, controller_params=p15, shaper="zvd",
                         duration=1.0)
    assert believed.info["shaper"]["frequency"] == pytest.approx(math.sqrt(G / 1.0))
    assert knows.info["shaper"]["frequency"] == pytest.approx(math.sqrt(G / 1.5))


def test_cli_cable_length_is_known_to_the_controller(tmp_path: Path) -> None:
    from slungload.cli import main

    out = tmp_path / "run"
    assert main(["run", "hover", "--duration", "0.5", "--cable-length", "1.5",
                 "--out", str(out)]) == 0
    metrics = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    assert metrics["params"]["cable_length"] == 1.5
    assert metrics["controller_params"]["cable_length"] == 1.5


def test_controller_params_only_for_a_named_controller() -> None:
    p = sl.Params.sadr2014()
    with pytest.raises(ScenarioError, match="controller_params: only for a controller"):
        run_scenario("hover", controller=sl.ModelBasedController(p), controller_params=p,
                     duration=0.1)
    with pytest.raises(ScenarioError, match="controller_params: expected a slungload.Params"):
        run_scenario("hover", controller_params={"m_load": 0.2}, duration=0.1)
