"""The house rules: layers, no import cycles, registries, the generated dispatch, templates.

Physics checks of the templates use closed forms (free fall, hover equilibrium); the
registration check copies the package, adds one registry line for the template controller,
regenerates the dispatch and flies it by name, as a contributor would.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import slungload as sl
from slungload.control import registry as controllers
from slungload.control.template import TemplateController
from slungload.environment.template import ConstantLoadForce
from slungload.models import registry as models
from slungload.models.state import N_STATE, N_STATE_WINCH, TAUT_CABLE
from slungload.models.template import RigidLoadModel
from slungload.models.winch import I_WINCH_FORCE
from slungload.sim import dispatch

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "slungload"


def test_dispatch_is_generated_from_the_registries():
    assert dispatch.DEFAULT_OUT.read_text(encoding="utf-8") == dispatch.generate_source(), (
        "slungload/sim/_dispatch.py is out of date: run python -m slungload.sim.dispatch")
    assert dispatch.main(["--check"]) == 0


def test_layers_contract_is_kept():
    grimp = pytest.importorskip("grimp")
    from importlinter.cli import lint_imports

    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        assert lint_imports(config_filename=str(ROOT / "pyproject.toml")) == 0
    finally:
        os.chdir(cwd)
    assert grimp  # the graph library the contract is checked with


def test_no_import_cycles():
    grimp = pytest.importorskip("grimp")
    graph = grimp.build_graph("slungload")
    # the package root re-exports everything; it is the one module allowed to import up
    nodes = {m for m in graph.modules if m != "slungload"}
    edges = {m: graph.find_modules_directly_imported_by(m) & nodes for m in nodes}
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> None:
        state[m] = 1
        stack.append(m)
        for n in sorted(edges[m]):
            if state.get(n) == 1:
                cycle = stack[stack.index(n):] + [n]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if n not in state:
                visit(n)
        stack.pop()
        state[m] = 2

    for m in sorted(nodes):
        if m not in state:
            visit(m)


def test_every_registered_controller_holds_a_hover():
    p = sl.Params.sadr2014()
    for name, cls in controllers.CONTROLLERS.items():
        assert "tuned" in cls.gains_class.PRESETS
        ctrl = controllers.make_controller(name, p)
        assert controllers.compiled_form(ctrl) is not None, f"{name} is not compiled in"
        res = sl.simulate(sl.NewtonEulerModel(p), ctrl, sl.trajectories.Hover((0, 0, 2)), 2.0)
        assert res.completed
        assert np.max(np.abs(res.position - [0, 0, 2])) < 1e-9, name
        c0, idx, names = cls.memory(ctrl.compiled().gains)
        assert c0.shape == (cls.state_size,) and len(idx) == len(names)


def test_every_registered_model_hangs_still_at_hover_thrust():
    # equilibrium: hover thrust (m + m_L) g, level, load hanging -> no acceleration,
    # tension m_L g (a winch model's pull, an input, set to it)
    p = sl.Params.sadr2014()
    for name, cls in models.MODELS.items():
        mdl = cls(p)
        assert mdl.name == name and mdl.layout.size in (N_STATE, N_STATE_WINCH)
        q = np.array([1.0, -2.0, 3.0, 0.0, 0.0, 0.4, 0.0, 0.0, p.cable_length])
        q = q[:mdl.layout.n_q]
        if mdl.layout.size == N_STATE_WINCH:
            mdl.p[I_WINCH_FORCE] = p.m_load * p.g
        qd = np.zeros(mdl.layout.n_q)
        qdd = mdl.accelerations(q, qd, [p.hover_thrust, 0, 0, 0])
        assert np.max(np.abs(qdd)) < 1e-12, name
        if mdl.layout.size == N_STATE:  # a winch model's tension is its input, set above
            assert mdl.cable_tension(q, qd, [p.hover_thrust, 0, 0, 0]) == \
                pytest.approx(p.m_load * p.g, rel=1e-12)
        assert models.model_code(mdl) == list(models.MODELS).index(name)


def test_state_layout_names_the_csv_columns():
    assert TAUT_CABLE.names[:8] == ("x", "y", "z", "phi", "theta", "psi", "alpha", "beta")
    assert TAUT_CABLE.index("beta_dot") == 15
    res = sl.simulate(None, [sl.Params.sadr2014().hover_thrust, 0, 0, 0], None, 0.01)
    assert res.layout is TAUT_CABLE
    from slungload.results import csv_columns

    assert csv_columns(res.layout)[1:17] == TAUT_CABLE.names
    with pytest.raises(ValueError, match="unknown; the state is"):
        TAUT_CABLE.index("gamma")


def test_template_model_free_fall_and_vertical_motion_match_newton_euler():
    p = sl.Params.sadr2014(k_l=0.0, k_r=0.0)
    tpl, ne = RigidLoadModel(p), sl.NewtonEulerModel(p)
    q = np.array([0.0, 0.0, 5.0, 0.0, 0.0, 0.3, 0.0, 0.0])
    qd = np.zeros(8)
    # no thrust: free fall at g
    np.testing.assert_allclose(tpl.accelerations(q, qd, [0, 0, 0, 0])[:3], [0, 0, -p.g],
                               atol=1e-15)
    # level, load hanging, vertical thrust: the swing is not excited, so a rigid load and a
    # swinging one give the same climb (U1 / (m + m_L) - g) and the same body accelerations
    U = [1.3 * p.hover_thrust, 0.01, -0.02, 0.003]
    np.testing.assert_allclose(tpl.accelerations(q, qd, U), ne.accelerations(q, qd, U),
                               rtol=1e-12, atol=1e-15)
    assert tpl.cable_tension(q, qd, U) == pytest.approx(ne.cable_tension(q, qd, U), rel=1e-12)


def test_template_controller_runs_unregistered_from_python_and_reaches_the_point():
    p = sl.Params.sadr2014()
    ctrl = TemplateController(p)
    assert controllers.compiled_form(ctrl) is None  # not registered: called from Python
    ref = sl.trajectories.Hover(position=(0.5, -0.3, 2.0))
    x0 = sl.initial_state(p, [0.0, 0.0, 2.0])
    res = sl.simulate(sl.NewtonEulerModel(p), ctrl, ref, 12.0, x0=x0, record_every=10)
    assert res.completed
    # a PD at w = 2 rad/s, critically damped: e(t) ~ (1 + w t) exp(-w t) -> 1e-8 by 12 s;
    # the swing it leaves makes the error oscillate, far below the initial 0.58 m
    assert np.linalg.norm(res.position[-1] - [0.5, -0.3, 2.0]) < 0.01


def test_environment_template_samples_its_rows():
    f = ConstantLoadForce([1.0, -2.0, 0.5], start=1.0, length=0.5)
    rows = f.sample(np.array([0.0, 1.0, 1.2, 1.5, 2.0]))
    assert rows.shape == (5, sl.environment.N_D)
    np.testing.assert_array_equal(rows[:, 6:9], [[0, 0, 0], [1, -2, 0.5], [1, -2, 0.5],
                                                 [0, 0, 0], [0, 0, 0]])
    assert not rows[:, :6].any()


@pytest.mark.skipif(os.environ.get("SLUNGLOAD_SKIP_SLOW") == "1", reason="compiles a copy")
def test_a_compiled_controller_is_one_module_and_one_registry_line(tmp_path):
    """Copy the package, add the template as a registered controller, regenerate, fly it."""
    work = tmp_path / "src"
    shutil.copytree(PKG, work / "slungload",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    reg = work / "slungload" / "control" / "registry.py"
    text = reg.read_text(encoding="utf-8")
    entry = '    "pid": "slungload.control.pid:PIDController",\n'
    assert entry in text
    text = text.replace(entry, entry + '    "template": "slungload.control.template:'
                        'TemplateController",\n')
    reg.write_text(text, encoding="utf-8")
    env = dict(os.environ, PYTHONPATH=str(work), NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    run = [sys.executable, "-m", "slungload.sim.dispatch"]
    subprocess.run(run, cwd=work, env=env, check=True, capture_output=True)
    gen = (work / "slungload" / "sim" / "_dispatch.py").read_text(encoding="utf-8")
    assert "template_update as _controller_3" in gen
    code = ("import slungload as sl, numpy as np\n"
            "res = sl.run_scenario('hover', controller='template', duration=1.0)\n"
            "from slungload.control.registry import compiled_form, make_controller\n"
            "c = make_controller('template', sl.Params.sadr2014())\n"
            "print(compiled_form(c)[0], res.completed, float(np.abs(res.position_error).max()))")
    out = subprocess.run([sys.executable, "-c", code], cwd=work, env=env, check=True,
                         capture_output=True, text=True).stdout.split()
    assert out[0] == "3" and out[1] == "True" and float(out[2]) < 1e-9


def test_a_stale_dispatch_is_refused(monkeypatch):
    from slungload.control import open_loop

    dispatch.require_current.cache_clear()
    monkeypatch.setattr(controllers, "COMPILED",
                        (*controllers.COMPILED, open_loop.ConstantCommand))
    with pytest.raises(RuntimeError, match="run python -m slungload.sim.dispatch"):
        dispatch.require_current()
    monkeypatch.undo()
    dispatch.require_current.cache_clear()
    dispatch.require_current()  # the shipped one is current


def test_registry_entries_are_checked():
    from slungload.validation import load_classes

    with pytest.raises(ValueError, match="the class's name is 'template'"):
        load_classes({"mine": "slungload.control.template:TemplateController"})
    with pytest.raises(ValueError, match="has no 'Nope'"):
        load_classes({"template": "slungload.control.template:Nope"})
    with pytest.raises(ValueError, match="expected 'package.module:Class'"):
        load_classes({"x": "slungload.control.template"})
    assert load_classes({"template": "slungload.control.template:TemplateController"}) == {
        "template": TemplateController}


def test_the_external_row_has_its_width():
    from slungload.environment.base import D_NAMES, N_D, ZERO_ROW, row_at, zero_rows

    rows = np.arange(3 * N_D, dtype=float).reshape(3, N_D)
    assert row_at(rows, 2) == tuple(rows[2]) and len(D_NAMES) == N_D
    assert row_at(zero_rows(1), 7) == ZERO_ROW == (0.0,) * N_D  # one row: held
