"""Every public callable has a numpydoc docstring whose Parameters section is right.

As python-control's ``docstrings_test.py`` does: numpydoc's own validator runs over every
name in the ``__all__`` of every module of the package (functions, classes and the public
methods they define), and the test fails on a missing docstring, an undocumented or
unknown parameter, parameters out of order, or a function that returns something without
a Returns section.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import pytest

import slungload

numpydoc_validate = pytest.importorskip("numpydoc.validate")

#: The numpydoc checks that must pass.
CHECKS = {
    "GL08": "no docstring",
    "PR01": "parameters not documented",
    "PR02": "unknown parameters documented",
    "PR03": "parameters in the wrong order",
    "RT01": "no Returns section",
}
#: Generated or command-line plumbing modules, whose callables are not a public API.
SKIP_MODULES = ("slungload.models._lagrange_generated",
                "slungload.models._lagrange_winch_generated", "slungload.sim._dispatch")


def _public_objects() -> list[str]:
    names: list[str] = []
    for info in pkgutil.walk_packages(slungload.__path__, "slungload."):
        if info.name in SKIP_MODULES or info.name.endswith("__main__"):
            continue
        mod = importlib.import_module(info.name)
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name, None)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)
                    or hasattr(obj, "py_func")):  # numba dispatchers
                continue
            if getattr(obj, "__module__", None) != info.name:
                continue  # re-exported: checked where it is defined
            names.append(f"{info.name}.{name}")
            if inspect.isclass(obj):
                for meth, member in vars(obj).items():
                    if meth.startswith("_") and meth != "__call__":
                        continue
                    if isinstance(member, staticmethod | classmethod):
                        member = member.__func__
                    if inspect.isfunction(member):
                        names.append(f"{info.name}.{name}.{meth}")
    return sorted(set(names))


PUBLIC = _public_objects()


def _problems(name: str) -> list[str]:
    res = numpydoc_validate.validate(name)
    return [f"{code} {msg}" for code, msg in res["errors"] if code in CHECKS]


def test_the_walk_finds_the_public_api():
    assert "slungload.sim.simulate.simulate" in PUBLIC
    assert "slungload.models.base.Model.accelerations" in PUBLIC
    assert len(PUBLIC) > 150


@pytest.mark.parametrize("name", PUBLIC)
def test_numpydoc(name):
    problems = _problems(name)
    assert not problems, f"{name}: " + "; ".join(problems)
