"""The API tour, ``examples/tour.ipynb``, runs from top to bottom and shows what it says.

The committed notebook is executed with nbclient in a fresh kernel of this interpreter,
its working directory pytest's ``tmp_path`` (whatever it writes goes there), the
repository first on the kernel's ``PYTHONPATH``. A cell that raises, its own checks
(``assert``) included, fails the test with the cell's message. The figure cells must show
PNGs, the last cell the interactive report in an iframe, and ``tools/make_tour_notebook.py``
must reproduce the notebook's cells.
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import os
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
NOTEBOOK = REPO / "examples" / "tour.ipynb"
GENERATOR = REPO / "tools" / "make_tour_notebook.py"

#: Seconds a cell may take: the first run on a machine compiles the simulator (numba).
CELL_TIMEOUT = 600

#: What the test needs, as the ``test`` extra lists it.
REQUIREMENTS = '"nbclient>=0.9", "nbformat>=5.9", "ipykernel>=6.25"'

#: Lines the notebook's checks print once their asserts have passed.
CHECKS = (
    "check passed: the PD controller holds the point",
    "check passed: ZVD leaves less residual swing than no shaper",
    "check passed: the MBA's swing grows as the true load gets lighter",
)


def _require(module: str) -> None:
    """Fail (not skip) when a package the test needs is missing, saying how to get it."""
    try:
        importlib.import_module(module)
    except ImportError as exc:
        pytest.fail(f"{module} cannot be imported ({exc}): the notebook test needs "
                    f'{REQUIREMENTS} (pip install ".[test]")', pytrace=False)


def _kernel_spec_dir(root: Path) -> Path:
    """A kernel spec named python3 that starts this interpreter (not whatever ``python``
    a user's installed spec finds on the PATH)."""
    spec = root / "python3"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "Python 3", "language": "python",
    }), encoding="utf-8")
    return root


def _kernel_env() -> dict[str, str]:
    """This environment, the repository first on PYTHONPATH, matplotlib left to the kernel
    (its inline backend)."""
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    env["PYTHONPATH"] = os.pathsep.join(
        [str(REPO)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    return env


def _load_generator():
    spec = importlib.util.spec_from_file_location("make_tour_notebook", GENERATOR)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _text(outputs: list) -> str:
    """The text a cell printed or showed (streams and text/plain)."""
    parts = []
    for out in outputs:
        if out.get("output_type") == "stream":
            parts.append(out.get("text", ""))
        elif "data" in out:
            parts.append(out["data"].get("text/plain", ""))
    return "".join(parts)


@pytest.fixture(scope="module")
def executed(tmp_path_factory: pytest.TempPathFactory):
    """The notebook executed, the files beside it before, and how long it took (s)."""
    _require("nbformat")
    _require("nbclient")
    _require("ipykernel")
    import nbformat
    from jupyter_client.kernelspec import KernelSpecManager
    from jupyter_client.manager import KernelManager
    from nbclient import NotebookClient

    workdir = tmp_path_factory.mktemp("tour")
    specs = KernelSpecManager(kernel_dirs=[str(_kernel_spec_dir(workdir / "kernels"))])
    nb = nbformat.read(NOTEBOOK, as_version=4)
    km = KernelManager(kernel_name="python3", kernel_spec_manager=specs)
    client = NotebookClient(nb, km=km, timeout=CELL_TIMEOUT, kernel_name="python3",
                            resources={"metadata": {"path": str(workdir)}})
    before = sorted(p.name for p in NOTEBOOK.parent.iterdir())
    start = time.perf_counter()
    client.execute(env=_kernel_env())  # raises CellExecutionError with the cell's message
    elapsed = time.perf_counter() - start
    print(f"\nexamples/tour.ipynb executed in {elapsed:.1f} s")
    return nb, before, elapsed


def test_the_notebook_is_committed_without_outputs() -> None:
    _require("nbformat")
    import nbformat

    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)
    assert nb.metadata.kernelspec.name == "python3"
    assert nb.metadata.kernelspec.language == "python"
    assert nb.metadata.language_info.name == "python"
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, cell.source[:60]


def test_the_generator_reproduces_the_notebook() -> None:
    _require("nbformat")
    import nbformat

    gen = _load_generator()
    committed = gen.cells_of(nbformat.read(NOTEBOOK, as_version=4))
    assert committed == gen.cells_of(gen.build()), (
        "examples/tour.ipynb differs from tools/make_tour_notebook.py: "
        "run python tools/make_tour_notebook.py")


def test_every_cell_ran(executed) -> None:
    nb, _, _ = executed
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code and all(c.execution_count is not None for c in code)
    assert not [o for c in code for o in c.outputs if o.output_type == "error"]


def test_the_notebooks_checks_ran(executed) -> None:
    nb, _, _ = executed
    asserting = [c for c in nb.cells if c.cell_type == "code" and "assert " in c.source]
    assert len(asserting) >= 3
    printed = "".join(_text(c.outputs) for c in asserting)
    for line in CHECKS:
        assert line in printed, line


@pytest.mark.parametrize("needle", [
    'res.plot("path3d")', 'res.plot("swing")', 'sl.plots.plot({"my PD"',
    'sl.plots.plot(flights, "swing"', "sensitivity_curve", "ax.scatter",
])
def test_the_figure_cells_show_pngs(executed, needle: str) -> None:
    nb, _, _ = executed
    cells = [c for c in nb.cells if c.cell_type == "code" and needle in c.source]
    assert len(cells) == 1, needle
    shown = [o for o in cells[0].outputs if "image/png" in o.get("data", {})]
    assert len(shown) == 1, (needle, [o.get("data", {}).keys() for o in cells[0].outputs])


def test_the_last_cell_shows_the_report_inline(executed) -> None:
    nb, _, _ = executed
    last = nb.cells[-1]
    assert last.cell_type == "code" and "report_page" in last.source
    html = [o["data"]["text/html"] for o in last.outputs if "text/html" in o.get("data", {})]
    assert len(html) == 1 and "<iframe" in html[0]
    assert "srcdoc=" in html[0] and "plotly" in html[0].lower()


def test_the_notebook_writes_nothing_beside_itself(executed) -> None:
    _, before, _ = executed
    assert sorted(p.name for p in NOTEBOOK.parent.iterdir()) == before
