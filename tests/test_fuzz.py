"""Property-based fuzzing of the input contract: scenario files, command lines, Python API.

The contract (docs and ``slungload.cli.main``): bad input gets one line on stderr naming
the field and what is allowed, exit status 2, and nothing written. Every generated case
here must end in exactly one of

(a) a refusal: exit status 2 with one line on stderr (``slungload: error: ...`` or
    ``slungload CMD: error: ...``, at most 400 characters), or a ``ValueError`` (any
    subclass) from the Python API, and no file written;
(b) a completed run: exit status 0 with its output complete (``run``: one trajectory
    file, trajectory.csv, .parquet or .npz, columns.json naming its columns, and
    metrics.json, valid JSON, ``event`` null);
(c) a run stopped by a named flight event: exit status 1 with both files written and
    metrics.json's ``event`` not null (for ``verify``, exit 1 is a failed check).

A traceback, another exception, a hang, a crash, a partial output, a refusal of valid
input, or bad input accepted (a boolean or a string where a number belongs, NaN, an
integer too large for a float, an unknown key) fails the test. Each generated input is
tagged with what the contract demands of it (see ``tests/fuzz_strategies.py``).

The command line runs in-process, ``slungload.cli.main.main(argv)``, but in a forked
child (current directory a fresh temporary folder, address space capped) so that a hang
is killed after a time limit and a runaway allocation cannot take the machine down; a few
cases run the real ``python -m slungload`` in a subprocess. The compiled code is loaded
(and, the first time on a machine, compiled, about 30 s) by a warm-up fixture before
any case runs, outside the budget.

Running
-------
``pytest tests/test_fuzz.py`` (or ``-m fuzz``; ``-m "not fuzz"`` skips them). The cases
are derandomized (same inputs every run, no example database). Environment variables:

``SLUNGLOAD_FUZZ_EXAMPLES``
    Examples per property test, scaled per test (integer, default 20: about 550 cases
    in all, some 25 s on two cores once compiled). A nightly run can use 300 or more
    (about 6500 cases, 4 to 6 minutes).
``SLUNGLOAD_FUZZ_TIMEOUT``
    Seconds a single case may take before it counts as a hang (default 10).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import traceback
import warnings
from decimal import Decimal
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fuzz_strategies import (  # tests/ is on sys.path under pytest
    ACCEPT,
    ANY,
    BUILTIN_NAMES,
    BUILTIN_TEXT,
    CLI_TRAPS,
    REFUSE,
    TRAP_BASE,
    TRAPS,
    Case,
    combine,
    corrupted_scenario,
    mutated_scenario,
    run_forked,
)
from hypothesis import HealthCheck, currently_in_test_context, given, note, settings
from hypothesis import strategies as st

import slungload as sl
from slungload.cli.main import main

pytestmark = [
    pytest.mark.fuzz,
    pytest.mark.skipif(not hasattr(os, "fork"), reason="the fuzz runner forks (POSIX only)"),
]

EXAMPLES = int(os.environ.get("SLUNGLOAD_FUZZ_EXAMPLES", "20"))
TIMEOUT = float(os.environ.get("SLUNGLOAD_FUZZ_TIMEOUT", "10"))
MAX_ERROR_LINE = 400
#: A run's trajectory file, one of them by --format.
TRAJECTORY_FILES = ("trajectory.csv", "trajectory.parquet", "trajectory.npz")
ERROR_LINE = re.compile(r"^slungload(?: [a-z]+)?: error: \S")


def fuzz_settings(scale: float = 1.0):
    return settings(
        max_examples=max(1, int(EXAMPLES * scale)),
        derandomize=True,
        database=None,
        deadline=None,  # a hang is caught by the fork runner's time limit instead
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                               HealthCheck.filter_too_much],
        print_blob=False,
    )


# ----------------------------------------------------------------------------- failures
class ContractViolation(AssertionError):
    """A case broke the input contract; ``kind`` says how."""

    def __init__(self, kind: str, detail: str, case: str) -> None:
        self.kind, self.detail, self.case = kind, detail, case
        super().__init__(f"[{kind}] {detail}\n--- input ---\n{case}")


def fail(kind: str, detail: str, case: str) -> None:
    raise ContractViolation(kind, detail, case)


def safe_note(text: str) -> None:
    """note() inside a Hypothesis test, nothing outside one."""
    if currently_in_test_context():
        note(text)


def short(s: str, limit: int = 120) -> str:
    return s if len(s) <= limit else f"{s[:60]}...<{len(s)} chars>"


def show_argv(argv: list[str]) -> str:
    return "slungload " + " ".join(repr(short(a)) if (not a or " " in a or len(a) > 120)
                                   else a for a in argv)


# ----------------------------------------------------------------------------- sandbox
@pytest.fixture(scope="module")
def sandbox_root(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


def snapshot(root: Path) -> dict[str, tuple]:
    """Every file (size, mtime) and folder under root, by relative path."""
    out: dict[str, tuple] = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for d in dirnames:
            out[os.path.relpath(os.path.join(dirpath, d), root) + "/"] = ("dir",)
        for f in filenames:
            p = os.path.join(dirpath, f)
            s = os.lstat(p)
            out[os.path.relpath(p, root)] = (s.st_size, s.st_mtime_ns)
    return out


class Sandbox:
    """A fresh folder for one case, with a few fixtures a command line may point at."""

    def __init__(self, root: Path) -> None:
        self.path = Path(tempfile.mkdtemp(dir=root))
        (self.path / "afile").write_text("not a folder\n")
        (self.path / "adir").mkdir()
        (self.path / "adir.toml").mkdir()
        (self.path / "hover.toml").write_text(BUILTIN_TEXT["hover"])
        self.before: dict[str, tuple] = {}

    def freeze(self) -> None:
        self.before = snapshot(self.path)

    def changes(self) -> tuple[list[str], list[str], list[str]]:
        """New files, new folders, and pre-existing files changed or removed."""
        after = snapshot(self.path)
        new_files = sorted(k for k in after if k not in self.before and not k.endswith("/"))
        new_dirs = sorted(k for k in after if k not in self.before and k.endswith("/"))
        changed = sorted(k for k, v in self.before.items() if after.get(k) != v)
        return new_files, new_dirs, changed

    def __enter__(self) -> Sandbox:
        return self

    def __exit__(self, *exc: object) -> None:
        shutil.rmtree(self.path, ignore_errors=True)


# ----------------------------------------------------------------------------- the CLI
def _cli_child(argv: list[str]) -> dict:
    """In the forked child: main(argv) as the real command would see it."""
    out, err = io.StringIO(), io.StringIO()
    res: dict[str, Any] = {"rc": None, "exc": None, "tb": ""}
    with warnings.catch_warnings():
        # what a plain `python` process shows: RuntimeWarning and friends on stderr
        warnings.resetwarnings()
        warnings.simplefilter("default")
        for cat in (DeprecationWarning, PendingDeprecationWarning, ImportWarning,
                    ResourceWarning):
            warnings.simplefilter("ignore", cat)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                res["rc"] = main(list(argv))
            except SystemExit as exc:  # argparse: --help, --version, its own errors
                code = exc.code
                if code is None:
                    res["rc"] = 0
                elif isinstance(code, int):
                    res["rc"] = code
                else:
                    print(code, file=sys.stderr)
                    res["rc"] = 1
            except BaseException as exc:  # noqa: BLE001 - a traceback: reported
                res["exc"] = f"{type(exc).__name__}: {str(exc)[:500]}"
                res["tb"] = traceback.format_exc()[-3000:]
    res["stdout"], res["stderr"] = out.getvalue(), err.getvalue()
    return res


class CliResult:
    def __init__(self, argv: list[str], box: Sandbox, case: str) -> None:
        self.argv, self.box, self.case = argv, box, case
        outcome = run_forked(lambda: _cli_child(argv), TIMEOUT, cwd=str(box.path))
        if outcome.hang:
            fail("hang", f"no exit after {TIMEOUT:g} s", case)
        if outcome.crash or outcome.exc_type:
            fail("crash", outcome.describe() + "\n" + outcome.tb, case)
        r = outcome.value
        self.rc, self.stdout, self.stderr = r["rc"], r["stdout"], r["stderr"]
        if r["exc"]:
            fail("traceback", f"{r['exc']}\n{r['tb']}", case)
        self.new_files, self.new_dirs, self.changed = box.changes()
        self.seconds = outcome.seconds


def run_cli(argv: list[str], box: Sandbox, case: str | None = None) -> CliResult:
    box.freeze()
    case = case or show_argv(argv)
    safe_note(case)
    return CliResult(argv, box, case)


def check_common(res: CliResult, expect: str) -> None:
    case = res.case
    if "Traceback (most recent call last)" in res.stderr:
        fail("traceback", f"exit {res.rc}, a traceback on stderr:\n{res.stderr[-2000:]}", case)
    if res.rc not in (0, 1, 2):
        fail("bad-exit", f"exit status {res.rc!r}; stderr {short(res.stderr, 400)!r}", case)
    if res.changed:
        fail("clobbered", f"exit {res.rc}: changed or removed files that were there before: "
                          f"{res.changed}", case)
    if res.rc == 2:
        check_refusal(res)
        if expect == ACCEPT:
            fail("refused-valid", f"valid input refused: {res.stderr.strip()[:400]!r}", case)
    elif expect == REFUSE:
        fail("accepted-nonsense",
             f"bad input not refused: exit {res.rc}, files {res.new_files[:6]}, "
             f"stderr {short(res.stderr, 300)!r}, stdout {short(res.stdout, 200)!r}", case)


def check_refusal(res: CliResult) -> None:
    case, err = res.case, res.stderr
    lines = err.splitlines()
    if len(lines) != 1 or not err.endswith("\n"):
        fail("refusal-not-one-line", f"exit 2 with {len(lines)} stderr lines: "
                                     f"{short(err, 600)!r}", case)
    line = lines[0]
    if len(line) > MAX_ERROR_LINE:
        fail("long-error-line", f"error line of {len(line)} characters (at most "
                                f"{MAX_ERROR_LINE}): {line[:200]!r}...", case)
    if not ERROR_LINE.match(line) or "usage:" in line:
        fail("refusal-format", f"error line does not read 'slungload[ CMD]: error: ...': "
                               f"{line[:300]!r}", case)
    if res.new_files:
        fail("refusal-wrote", f"exit 2 but wrote {res.new_files[:8]}: {line[:200]!r}", case)
    for d in res.new_dirs:  # an empty folder is tolerated, a folder with files is not
        if any((res.box.path / d).iterdir()):
            fail("refusal-wrote", f"exit 2 but left a non-empty folder {d}", case)


def strict_json(text: str, what: str, case: str) -> Any:
    def no_constant(name: str) -> None:
        raise ValueError(f"{name} is not JSON")

    try:
        return json.loads(text, parse_constant=no_constant)
    except ValueError as exc:
        fail("invalid-json", f"{what} is not valid JSON ({exc}): {short(text, 300)!r}", case)


def check_run_outputs(res: CliResult, out: str | None) -> None:
    """(b)/(c) of ``slungload run``: both files, complete, consistent with the exit status."""
    case = res.case
    tmp = [f for f in res.new_files if f.endswith(".tmp")]
    if tmp:
        fail("partial-output", f"temporary files left behind: {tmp}", case)
    if out is None:  # the default folder out/NAME (scenario, controller, ...)
        dirs = {os.path.dirname(f) for f in res.new_files}
        if len(dirs) != 1:
            fail("partial-output", f"exit {res.rc}: expected one output folder, new files "
                                   f"{res.new_files[:8]}", case)
        out_dir = res.box.path / dirs.pop()
    else:
        out_dir = res.box.path / out
    trajectories = [f for f in TRAJECTORY_FILES if (out_dir / f).is_file()]
    names = {f: (out_dir / f).is_file() for f in ("columns.json", "metrics.json")}
    if not all(names.values()) or len(trajectories) != 1:
        fail("partial-output", f"exit {res.rc}: in {out_dir.name}/ present {names}, "
                               f"trajectories {trajectories}; all new files "
                               f"{res.new_files[:8]}", case)
    stray = [f for f in res.new_files
             if (res.box.path / f).parent != out_dir
             or Path(f).name not in (*TRAJECTORY_FILES, "columns.json", "metrics.json")]
    if stray:
        fail("partial-output", f"unexpected files written: {stray[:8]}", case)
    listed = strict_json((out_dir / "columns.json").read_text(encoding="utf-8"),
                         "columns.json", case)
    columns = [c.get("name") for c in listed] if isinstance(listed, list) else None
    metrics = strict_json((out_dir / "metrics.json").read_text(encoding="utf-8"),
                          "metrics.json", case)
    if not isinstance(metrics, dict) or "event" not in metrics:
        fail("partial-output", "metrics.json has no 'event' key", case)
    if res.rc == 0 and metrics["event"] is not None:
        fail("bad-exit", f"exit 0 but metrics.json event = {metrics['event']!r}", case)
    if res.rc == 1 and metrics["event"] is None:
        fail("bad-exit", f"exit 1 but metrics.json event is null; stderr "
                         f"{short(res.stderr, 300)!r}", case)
    rows_needed = 1 if res.rc == 0 else 0  # an event at t = 0 leaves no sample
    if trajectories[0] != "trajectory.csv":
        path = out_dir / trajectories[0]
        if path.suffix == ".npz":
            with np.load(path, allow_pickle=False) as z:
                found = {k: z[k].shape for k in z.files}
        else:
            import pyarrow.parquet as pq

            table = pq.read_table(path)
            found = {k: (table.num_rows,) for k in table.column_names}
        if list(found) != columns or len(set(found.values())) != 1 or \
                next(iter(found.values()))[0] < rows_needed:
            fail("partial-output", f"{path.name}: columns {list(found)[:5]}..., shapes "
                                   f"{set(found.values())}; columns.json {columns}", case)
        return
    csv = (out_dir / "trajectory.csv").read_text(encoding="utf-8").splitlines()
    if len(csv) < rows_needed + 1 or not csv[0].startswith("t,"):
        fail("partial-output", f"trajectory.csv has {len(csv)} lines, header "
                               f"{csv[:1]!r}", case)
    if csv[0].split(",") != columns:
        fail("partial-output", f"trajectory.csv's header is not columns.json's names: "
                               f"{csv[0][:200]!r}", case)
    width = csv[0].count(",")
    bad = [i for i, row in enumerate(csv[1:], 1) if row.count(",") != width]
    if bad:
        fail("partial-output", f"trajectory.csv rows {bad[:5]} have the wrong column count",
             case)


def check_run(res: CliResult, expect: str, out: str | None) -> None:
    check_common(res, expect)
    if res.rc in (0, 1):
        check_run_outputs(res, out)


# ----------------------------------------------------------------------------- warm-up
@pytest.fixture(scope="module", autouse=True)
def warm(tmp_path_factory):
    """Load (or compile, the first time) every compiled path the cases use, in this process,
    so the forked children start warm. Not part of the budget."""
    import matplotlib

    matplotlib.use("Agg")
    d = tmp_path_factory.mktemp("warm")
    old = os.getcwd()
    os.chdir(d)
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            for argv in (
                ["run", "hover", "--duration", "0.01", "--out", "a"],
                ["run", "hover", "--duration", "0.01", "--out", "b", "--controller", "pid",
                 "--model", "lagrange", "--shaper", "zvd"],
                ["run", "hover", "--duration", "0.01", "--out", "c", "--shaper", "ei",
                 "--shaper-tuning", "closed-loop"],
                ["run", "hover", "--duration", "0.01", "--out", "d", "--controller", "pid",
                 "--shaper", "ei3", "--shaper-tuning", "closed-loop"],
                ["modes", "--json"],
                ["modes", "--model", "lagrange", "--list"],
                ["verify", "--duration", "0.01", "--out", "v"],
                ["shaper", "zvd", "ei2", "--frequency", "3", "--damping", "0.1", "--plot",
                 "s.png"],
            ):
                main(argv)
        p = sl.Params.sadr2014()
        for model in (sl.NewtonEulerModel(p), sl.LagrangeModel(p)):
            sl.simulate(model, np.array(U_HOVER), duration=0.01)
            sl.simulate(model, lambda t, y, ref: np.array(U_HOVER), duration=0.01)
            sl.simulate(model, sl.PIDController(p), sl.trajectories.Circle(), 0.01,
                        substeps=2, record_every=2)
    finally:
        os.chdir(old)
    yield


# ============================================================================ 1. TOML files
DURATIONS = ["0.05", "0.05", "0.1", "0.1", "0.1", "0.2", "0.2", "0.5", None]


def _scenario_case(case: Case, duration: str | None, box: Sandbox) -> None:
    (box.path / "scenario.toml").write_bytes(case.bytes())
    argv = ["run", "scenario.toml", "--out", "out"]
    if duration is not None:
        argv += ["--duration", duration]
    desc = (f"{show_argv(argv)}   # {case.why}; expected: {case.expect}\n"
            f"--- scenario.toml ---\n{case.show()}")
    res = run_cli(argv, box, desc)
    check_run(res, case.expect, "out")


@fuzz_settings(4.0)
@given(case=mutated_scenario(), duration=st.sampled_from(DURATIONS))
def test_scenario_mutations(sandbox_root, case, duration):
    """Built-in scenarios with one field changed: wrong types, NaN, magnitudes, names."""
    with Sandbox(sandbox_root) as box:
        _scenario_case(case, duration, box)


@pytest.mark.parametrize(("why", "extra", "expect", "warning"), TRAPS,
                         ids=[t[0] for t in TRAPS])
def test_scenario_traps(sandbox_root, why, extra, expect, warning):
    """Known traps: refused in one line, or flown with the one-line warning they need."""
    with Sandbox(sandbox_root) as box:
        (box.path / "scenario.toml").write_text(TRAP_BASE + extra)
        argv = ["run", "scenario.toml", "--out", "out", "--duration", "0.05"]
        res = run_cli(argv, box, f"{show_argv(argv)}   # {why}\n{extra}")
        check_run(res, expect, "out")
        warned = [x for x in res.stderr.splitlines() if x.startswith("slungload: warning: ")]
        if warning is not None and not any(warning in x for x in warned):
            fail("no-warning", f"expected a warning with {warning!r}; stderr "
                               f"{short(res.stderr, 400)!r}", res.case)


@pytest.mark.parametrize(("why", "argv", "expect"), CLI_TRAPS, ids=[t[0] for t in CLI_TRAPS])
def test_cli_traps(sandbox_root, why, argv, expect):
    with Sandbox(sandbox_root) as box:
        check_common(run_cli(argv, box, f"{show_argv(argv)}   # {why}"), expect)


def test_run_into_a_run_folder_needs_force(sandbox_root):
    """--out names a folder that holds a run: refused, the run left untouched."""
    with Sandbox(sandbox_root) as box:
        argv = ["run", "hover", "--duration", "0.05", "--out", "out"]
        check_run(run_cli(argv, box), ACCEPT, "out")
        check_common(run_cli(argv, box), REFUSE)


@fuzz_settings(1.5)
@given(case=corrupted_scenario(), duration=st.sampled_from(DURATIONS[:-1]))
def test_scenario_syntax(sandbox_root, case, duration):
    """Built-in scenarios with their text broken: refused if it no longer parses."""
    with Sandbox(sandbox_root) as box:
        _scenario_case(case, duration, box)


def _explicit(box: Sandbox, data: bytes, expect: str, why: str,
              name: str = "scenario.toml") -> None:
    (box.path / name).write_bytes(data)
    argv = ["run", name, "--out", "out", "--duration", "0.05"]
    text = data[:300].decode("utf-8", "replace")
    res = run_cli(argv, box, f"{show_argv(argv)}   # {why}\n--- {name} ---\n{text}...")
    check_run(res, expect, "out")


@pytest.mark.parametrize("name", ["hover", "circle", "square"])
def test_scenario_bom_accepted(sandbox_root, name):
    """A UTF-8 byte order mark before a valid file is accepted (editors on Windows write it)."""
    with Sandbox(sandbox_root) as box:
        _explicit(box, b"\xef\xbb\xbf" + BUILTIN_TEXT[name].encode(), ACCEPT, "BOM + " + name)


MB10 = 10 * 1024 * 1024


@pytest.mark.parametrize("what", ["key", "number-field", "section", "kind"])
def test_scenario_huge_refused(sandbox_root, what):
    """A 10 MB key or value is refused with a short line, not echoed whole."""
    big = "k" * MB10
    base = BUILTIN_TEXT["hover"]
    text = {
        "key": base.replace("[scenario]\n", f'[scenario]\n"{big}" = 1\n', 1),
        "number-field": base.replace("duration = 10.0", f'duration = "{big}"', 1),
        "section": base + f'\n["{big}"]\nx = 1\n',
        "kind": base.replace('kind = "hover"', f'kind = "{big}"', 1),
    }[what]
    with Sandbox(sandbox_root) as box:
        _explicit(box, text.encode(), REFUSE, f"10 MB {what}")


def test_scenario_huge_valid_accepted(sandbox_root):
    """A valid file of 10 MB (a long description and a long comment) runs; one beyond
    the 16 MiB a scenario file may have is refused in one line."""
    base = BUILTIN_TEXT["hover"].replace('description = "', 'description = "' + "d" * MB10, 1)
    with Sandbox(sandbox_root) as box:
        _explicit(box, (base + "#" + "c" * (MB10 // 2) + "\n").encode(), ACCEPT,
                  "15 MB valid file")
    with Sandbox(sandbox_root) as box:
        _explicit(box, (base + "#" + "c" * MB10 + "\n").encode(), REFUSE, "20 MB valid file")


@pytest.mark.parametrize("depth", [50, 1000, 100_000])
def test_scenario_deeply_nested(sandbox_root, depth):
    """A deeply nested array where three numbers belong is refused (not a RecursionError)."""
    nestedv = "[" * depth + "1.0" + "]" * depth
    text = BUILTIN_TEXT["hover"].replace("position = [0.0, 0.0, 2.0]  # m, at rest",
                                         f"position = {nestedv}  #", 1)
    assert text != BUILTIN_TEXT["hover"]
    with Sandbox(sandbox_root) as box:
        _explicit(box, text.encode(), REFUSE, f"array nested {depth} deep")


@pytest.mark.parametrize("target", ["adir", "adir.toml", "missing.toml", "missing",
                                    "afile", "", "adir/"])
def test_scenario_path_not_a_file(sandbox_root, target):
    """A folder, a missing path or a file that is not TOML as the scenario: refused."""
    with Sandbox(sandbox_root) as box:
        argv = ["run", target, "--out", "out", "--duration", "0.05"]
        check_run(run_cli(argv, box), REFUSE, "out")


# ============================================================================ 2. command lines
R, A = REFUSE, ACCEPT


@st.composite
def options(draw, specs, max_fuzzed: int = 2):
    """Options of a command line, each absent or given, most with valid values.

    ``specs`` lists ``(name, tagged values, absent weight)``. Up to ``max_fuzzed`` of them
    (chosen at random) draw from their invalid or odd values, the others from their valid
    ones only, so that a bad value is rarely hidden behind another one.
    """
    names = [name for name, _, _ in specs]
    fuzzed = set(draw(st.lists(st.sampled_from(names), max_size=max_fuzzed, unique=True)))
    chosen: list[tuple[str, str | None, str]] = []
    for name, values, absent in specs:
        if name in fuzzed:  # the valid values come often enough otherwise
            pool = [v for v in values if v[1] != ACCEPT] or list(values)
        else:
            pool = [None] * absent + [v for v in values if v[1] == ACCEPT]
        v = draw(st.sampled_from(pool))
        if v is not None:
            chosen.append((name, v[0], v[1]))
    return chosen


def assemble(items: list[tuple], draw) -> tuple[list[str], str, dict]:
    """The options in a random order, with the combined expectation."""
    items = draw(st.permutations(items))
    argv: list[str] = []
    given_: dict[str, str | None] = {}
    for name, value, _ in items:
        argv.append(name)
        if value is not None:  # None: a flag
            argv.append(value)
        given_[name] = value
    return argv, combine(*(e for _, _, e in items)), given_


FLAG = [(None, ACCEPT)]
NUM_BAD = [("0", R), ("-1", R), ("nan", R), ("NaN", R), ("inf", R), ("-inf", R), ("abc", R),
           ("", R)]
RUN_DURATION = ([("0.05", A), ("0.1", A), ("0.1", A), ("0.2", A), ("0.5", A)] * 2 +
                [("1e9", ANY), ("1e300", ANY), ("1e-300", ANY), ("1_0", ANY)] + NUM_BAD)
CABLE = [("0.5", A), ("1", A), ("2.5", A), ("1e300", ANY), ("1e-300", ANY)] + NUM_BAD
RUN_SCENARIOS = ([(n, A) for n in BUILTIN_NAMES] + [("hover.toml", A)] * 2 +
                 [("nope", R), ("missing.toml", R), ("adir", R), ("adir.toml", R),
                  ("afile", R), ("", R), ("x" * 2000, R), ("hover.toml\x00", R)])
SHAPERS = [("none", A), ("zv", A), ("zvd", A), ("ZVD", A), ("mzv", A), ("ei", A), ("ei3", A),
           ("3hump_ei", A), ("ei(v_tol=0.02)", A), ("bogus", R), ("zv(v_tol=0.1)", R),
           ("ei(v_tol=nan)", R), ("ei(v_tol=0)", R), ("ei(v_tol=1)", R), ("ei(", R), ("", R),
           ("q" * 1000, R), ("ei(v_tol=" + "9" * 1000 + ")", R)]
OUTS = [("o", A), ("o/sub/dir", A), ("adir", A), ("afile", R), ("afile/sub", R)]
# the built-in scenarios' control rate is 1 kHz: a sample rate must divide it
SAMPLE_RATES = ([("100", A), ("1000", A), ("50", A), ("250", A), ("1", A), ("300", R),
                 ("2000", R), ("3", R), ("1e300", R), ("1e-300", ANY)] + NUM_BAD)
FILE_FORMATS = [("csv", A), ("npz", A), ("parquet", A), ("CSV", A), ("Npz", A), ("xyz", R),
                ("json", R), ("", R)]
EXTRAS = [("--bogus", R), ("-x", R), ("--duration", R), ("--shaper=zv", A)]
RUN_SPECS = [
    ("--duration", RUN_DURATION, 0),
    ("--controller", [("mba", A), ("pid", A), ("MBA", A), ("Pid", A), ("hal9000", R), ("", R)], 1),
    ("--gains", [("tuned", A), ("paper", A), ("Tuned", A), ("bogus", R), ("", R)], 2),
    ("--shaper", SHAPERS, 3),
    ("--shaper-tuning", [("pendulum", A), ("closed-loop", A), ("closed_loop", A), ("", R)], 2),
    ("--model", [("newton_euler", A), ("lagrange", A), ("euler", R)], 2),
    ("--cable-length", CABLE, 4),
    ("--out", OUTS, 0),
    ("--sample-rate", SAMPLE_RATES, 4),
    ("--format", FILE_FORMATS, 4),
    ("--force", FLAG, 4),
]


@st.composite
def run_argv(draw):
    fuzz_scenario = draw(st.integers(0, 5)) == 0
    scen, s_exp = draw(st.sampled_from(
        RUN_SCENARIOS if fuzz_scenario else [x for x in RUN_SCENARIOS if x[1] == A]))
    specs = list(RUN_SPECS)
    if draw(st.integers(0, 9)) == 0:  # the default output folder
        specs = [s for s in specs if s[0] != "--out"]
    if draw(st.integers(0, 9)) == 0:  # the scenario's own (full) duration
        specs = [s for s in specs if s[0] != "--duration"]
    items = draw(options(specs))
    argv, expect, given_ = assemble(items, draw)
    extra: list[str] = []
    if draw(st.integers(0, 7)) == 0:
        token, e = draw(st.sampled_from(EXTRAS))
        if token.startswith("--shaper=") and "--shaper" in given_:  # the last one counts
            expect = combine(*(x for n, _, x in items if n != "--shaper"))
        extra, expect = [token], combine(expect, e)
    return ["run", scen] + argv + extra, combine(s_exp, expect), given_.get("--out")


@fuzz_settings(3.0)
@given(args=run_argv())
def test_cli_run(sandbox_root, args):
    argv, expect, out = args
    with Sandbox(sandbox_root) as box:
        res = run_cli(argv, box, f"{show_argv(argv)}   # expected: {expect}")
        check_run(res, expect, out if out else None)


FREQ = [("3.13", A), ("1", A), ("10", A), ("1e300", ANY), ("1e-300", ANY)] + NUM_BAD
KINDS = [("zv", A), ("mzv", A), ("zvd", A), ("zvdd", A), ("zvddd", A), ("ei", A), ("ei2", A),
         ("ei3", A), ("ZVD", A), ("3hump_ei", A), ("ei(v_tol=0.02)", A),
         ("ei( v_tol = 0.1 )", A), ("ei(v_tol=0.02,v_tol=0.03)", ANY), ("bogus", R),
         ("zv(v_tol=0.1)", R), ("ei(v_tol=0)", R), ("ei(v_tol=-1)", R), ("ei(v_tol=nan)", R),
         ("ei(v_tol=inf)", R), ("ei(v_tol=0.3)", R), ("ei(v_tol=abc)", R), ("ei(foo=1)", R),
         ("ei(", R), ("()", R), ("", R), ("x" * 600, R), ("--", R)]
SHAPER_SPECS = [
    ("--damping", [("0", A), ("0.05", A), ("0.2", A), ("0.5", ANY), ("0.99", ANY), ("1", R),
                   ("-0.1", R), ("nan", R), ("inf", R), ("abc", R)], 2),
    ("--gravity", [("9.81", A), ("1.62", A), ("0", R), ("-9.81", R), ("nan", R), ("inf", R),
                   ("1e300", ANY), ("abc", R)], 3),
    ("--json", FLAG, 1),
    ("--plot", [("s.png", A), ("s.svg", A), ("sub/s.png", R), ("adir", R), ("s.xyz", R)], 4),
]


@st.composite
def shaper_argv(draw):
    fuzz_kinds = draw(st.integers(0, 3)) == 0
    kinds = draw(st.lists(st.sampled_from(KINDS if fuzz_kinds else
                                          [k for k in KINDS if k[1] == A]),
                          min_size=1, max_size=3))
    mode = draw(st.sampled_from(["frequency", "cable"] * 4 + ["both", "neither"]))
    specs = list(SHAPER_SPECS)
    if mode in ("frequency", "both"):
        specs.append(("--frequency", FREQ, 0))
    if mode in ("cable", "both"):
        specs.append(("--cable-length", CABLE, 0))
    argv, expect, given_ = assemble(draw(options(specs)), draw)
    if mode in ("both", "neither") or kinds[0][0].startswith("-"):
        expect = R
    return (["shaper"] + [k for k, _ in kinds] + argv,
            combine(expect, *(e for _, e in kinds)), given_)


def check_printed(res: Any, expect: str, given_: dict, command: str) -> bool:
    """The checks of a command that prints its result (exit 0 or 2, never 1); True if it
    succeeded, for the caller's checks of its files."""
    check_common(res, expect)
    if res.rc == 1:
        fail("bad-exit", f"{command} exited 1", res.case)
    if res.rc != 0:
        return False
    if not res.stdout.strip():
        fail("partial-output", "exit 0 with nothing printed", res.case)
    if "--json" in given_:
        strict_json(res.stdout, f"{command} --json output", res.case)
    return True


@fuzz_settings(2.0)
@given(args=shaper_argv())
def test_cli_shaper(sandbox_root, args):
    argv, expect, given_ = args
    with Sandbox(sandbox_root) as box:
        res = run_cli(argv, box, f"{show_argv(argv)}   # expected: {expect}")
        if check_printed(res, expect, given_, "shaper"):
            plot = given_.get("--plot")
            want = [plot] if plot else []
            if sorted(res.new_files) != want:
                fail("partial-output", f"files written {res.new_files}, expected {want}",
                     res.case)
            if plot and (box.path / plot).stat().st_size == 0:
                fail("partial-output", f"{plot} is empty", res.case)


DT = [("0.001", A), ("0.002", A), ("0.0005", A), ("0.01", A), ("1e300", ANY), ("1e-300", ANY),
      ("1e9", ANY)] + NUM_BAD
MODES_SPECS = [
    ("--controller", [("mba", A), ("pid", A), ("hal9000", R)], 1),
    ("--gains", [("tuned", A), ("paper", A), ("bogus", R)], 1),
    ("--model", [("newton_euler", A), ("lagrange", A), ("euler", R)], 1),
    ("--dt", DT, 2),
    ("--cable-length", CABLE, 2),
    ("--list", FLAG, 1),
    ("--json", FLAG, 1),
]


@st.composite
def modes_argv(draw):
    argv, expect, given_ = assemble(draw(options(MODES_SPECS)), draw)
    return ["modes"] + argv, expect, given_


@fuzz_settings(1.5)
@given(args=modes_argv())
def test_cli_modes(sandbox_root, args):
    argv, expect, given_ = args
    with Sandbox(sandbox_root) as box:
        res = run_cli(argv, box, f"{show_argv(argv)}   # expected: {expect}")
        if check_printed(res, expect, given_, "modes"):
            if res.new_files:
                fail("partial-output", f"modes wrote files {res.new_files}", res.case)


TOL = [("1e-6", A), ("0", A), ("1", A), ("1e300", ANY), ("-1", R), ("nan", R), ("inf", R),
       ("x", R)]
CASES = [("hover", A), ("takeoff", A), ("replay", A), ("HOVER", A), ("bogus", R)]
VERIFY_SPECS = [
    ("--duration", [("0.05", A), ("0.2", A), ("0.001", A), ("1e-4", R), ("0", R), ("-1", R),
                    ("nan", R), ("inf", R), ("601", R), ("1e9", R), ("abc", R)], 0),
    ("--tolerance", TOL, 2),
    ("--angle-tolerance", TOL, 2),
    ("--out", [("vo", A), ("adir", A), ("vo/deep/er", A), ("afile", R), ("afile/x", R)], 1),
]


@st.composite
def verify_argv(draw):
    items = draw(options(VERIFY_SPECS))
    fuzz_cases = draw(st.integers(0, 3)) == 0
    for _ in range(draw(st.integers(0, 2))):
        vals = draw(st.lists(st.sampled_from(CASES if fuzz_cases else CASES[:3]),
                             min_size=1, max_size=2))
        items.append(("--case", " ".join(v for v, _ in vals), combine(*(e for _, e in vals))))
    items = draw(st.permutations(items))
    argv: list[str] = []
    cases: list[str] = []
    for name, value, _ in items:
        argv.append(name)
        argv += value.split() if name == "--case" else [value]
        if name == "--case":
            cases += value.split()
    expect = combine(*(e for _, _, e in items))
    out = next((v for n, v, _ in items if n == "--out"), None)
    return ["verify"] + argv, expect, cases, out


@fuzz_settings(1.5)
@given(args=verify_argv())
def test_cli_verify(sandbox_root, args):
    argv, expect, cases, out = args
    with Sandbox(sandbox_root) as box:
        res = run_cli(argv, box, f"{show_argv(argv)}   # expected: {expect}")
        check_common(res, expect)
        if res.rc in (0, 1):  # 1: a case exceeded its tolerance (files still written)
            ran = set(cases) or {"hover", "takeoff", "replay"}
            if len(res.stdout.strip().splitlines()) < len(ran):
                fail("partial-output", f"expected a line per case {sorted(ran)}: "
                                       f"{short(res.stdout, 300)!r}", res.case)
            if out is None:
                if res.new_files:
                    fail("partial-output", f"files written without --out: {res.new_files}",
                         res.case)
                return
            want = {"verify.json"} | ({"fig03_hover_position.png"} if "hover" in ran else set()) \
                | ({"fig04_takeoff_error.png"} if "takeoff" in ran else set())
            got = {os.path.relpath(f, out) for f in res.new_files}
            if got != want:
                fail("partial-output", f"in {out}/ wrote {sorted(got)}, expected {sorted(want)}",
                     res.case)
            strict_json((box.path / out / "verify.json").read_text(), "verify.json", res.case)


TOP_TOKENS = ["--version", "--help", "-h", "--bogus", "", "-", "--", "RUN", "Run", "help",
              "reproduce --bogus", "run --help", "shaper --help", "modes --help",
              "verify --help", "shaper", "modes --dt", "verify --case", "run"]


@fuzz_settings(0.75)
@given(argv=st.one_of(
    st.lists(st.sampled_from(TOP_TOKENS), min_size=0, max_size=3).map(
        lambda xs: [t for x in xs for t in (x.split() if " " in x else [x])]),
    st.lists(st.text(st.characters(exclude_categories=("Cs",)), max_size=30), max_size=3)
    .filter(lambda xs: not xs or xs[0] not in ("run", "shaper", "modes", "verify",
                                               "reproduce")),
))
def test_cli_top_level(sandbox_root, argv):
    """No command, an unknown one, --help and --version: help or a one-line refusal."""
    with Sandbox(sandbox_root) as box:
        res = run_cli(argv, box)
        check_common(res, ANY)
        if res.rc == 1:
            fail("bad-exit", "exit 1 without a flight", res.case)
        if res.rc == 0 and (res.new_files or res.new_dirs):
            fail("partial-output", f"help/version wrote {res.new_files + res.new_dirs}",
                 res.case)


# ============================================================================ 3. Python API
P = sl.Params.sadr2014()
U_HOVER = [P.hover_thrust, 0.0, 0.0, 0.0]
NONSENSE = [("True", True), ("False", False), ("np.True_", np.True_), ("'1.0'", "1.0"),
            ("'x'", "x"), ("None", None), ("[1.0]", [1.0]), ("{'v': 1.0}", {"v": 1.0}),
            ("1+0j", 1 + 0j), ("nan", math.nan), ("inf", math.inf), ("-inf", -math.inf),
            ("10**400", 10**400), ("'x'*5000", "x" * 5000), ("b'1'", b"1")]
PARAM_SCALARS = ("m", "m_load", "arm_length", "cable_length", "g", "k_l", "k_r", "C_T", "C_Q",
                 "rho", "prop_radius", "rotor_speed_min", "rotor_speed_max")
PLAUSIBLE = [("0.5", 0.5), ("1", 1), ("2.0", 2.0), ("np.float64(0.8)", np.float64(0.8)),
             ("Fraction(3, 4)", Fraction(3, 4)), ("np.int64(1)", np.int64(1))]
EXTREME = [("0", 0), ("-1.0", -1.0), ("1e300", 1e300), ("1e-300", 1e-300), ("-0.0", -0.0),
           ("5e-324", 5e-324), ("2**64", 2**64), ("Decimal('0.5')", Decimal("0.5"))]
INERTIA = [("(7.5e-3, 7.5e-3, 1.3e-2)", (7.5e-3, 7.5e-3, 1.3e-2), A),
           ("np.array([0.01, 0.01, 0.015])", np.array([0.01, 0.01, 0.015]), A),
           ("[True, True, True]", [True, True, True], R),
           ("['0.0075', '0.0075', '0.013']", ["0.0075", "0.0075", "0.013"], R),
           ("'0.01'", "0.01", R), ("0.01", 0.01, R), ("[0.01, 0.01]", [0.01, 0.01], R),
           ("[0.01, 0.01, nan]", [0.01, 0.01, math.nan], R),
           ("[[0.01, 0.01, 0.015]]", [[0.01, 0.01, 0.015]], R),
           ("[0.01, 0.01, 10**400]", [0.01, 0.01, 10**400], R),
           ("{'x': 1}", {"x": 1}, R), ("None", None, R),
           ("np.array([1, 1, 1], dtype=bool)", np.array([1, 1, 1], dtype=bool), R),
           ("[0.01, True, 0.015]", [0.01, True, 0.015], R)]


@st.composite
def param_overrides(draw):
    n = draw(st.integers(1, 3))
    out: dict[str, tuple[str, Any, str]] = {}
    for _ in range(n):
        key = draw(st.sampled_from(PARAM_SCALARS + ("inertia", "inertia", "mass", "Jx",
                                                    "cable_len", "k_T", "__class__")))
        if key == "inertia":
            out[key] = draw(st.sampled_from(INERTIA))
        elif key not in PARAM_SCALARS:
            out[key] = ("1.0", 1.0, R)
        else:
            kind = draw(st.sampled_from(["nonsense", "nonsense", "plausible", "extreme"]))
            if kind == "nonsense":
                label, v = draw(st.sampled_from(NONSENSE))
                out[key] = (label, v, R)
            elif kind == "plausible":
                label, v = draw(st.sampled_from(PLAUSIBLE))
                out[key] = (label, v, ANY)  # a valid number may still break a constraint
            else:
                label, v = draw(st.sampled_from(EXTREME))
                out[key] = (label, v, ANY)
    return out


def check_api_error(exc_type: str, mro: tuple, msg: str, expect: str, case: str) -> None:
    if "ValueError" not in mro:
        fail("api-exception", f"{exc_type}: {msg[:400]}", case)
    first = msg.splitlines()[0] if msg else ""
    if len(first) > MAX_ERROR_LINE:
        fail("long-error-line", f"{exc_type} message line of {len(first)} characters: "
                                f"{first[:200]!r}...", case)
    if expect == ACCEPT:
        fail("refused-valid", f"{exc_type}: {msg[:400]}", case)


@fuzz_settings(4.0)
@given(over=param_overrides())
def test_api_params(over):
    """Params.sadr2014(**overrides): a Params of finite floats, or a ValueError."""
    kwargs = {k: v for k, (_, v, _) in over.items()}
    case = "sl.Params.sadr2014(" + ", ".join(f"{k}={lab}" for k, (lab, _, _) in over.items()) + ")"
    safe_note(case)
    expect = combine(*(e for _, _, e in over.values()))
    try:
        p = sl.Params.sadr2014(**kwargs)
    except BaseException as exc:  # noqa: BLE001
        check_api_error(type(exc).__name__, tuple(c.__name__ for c in type(exc).__mro__),
                        str(exc), expect, case)
        return
    if expect == REFUSE:
        fail("accepted-nonsense", f"accepted: {p!r}"[:400], case)
    for name in PARAM_SCALARS:
        v = getattr(p, name)
        if type(v) is not float or not math.isfinite(v):
            fail("accepted-nonsense", f"{name} = {v!r} ({type(v).__name__})", case)
    if not (len(p.inertia) == 3 and all(type(v) is float and math.isfinite(v)
                                        for v in p.inertia)):
        fail("accepted-nonsense", f"inertia = {p.inertia!r}", case)


def _summary(res: Any) -> dict:
    ok = isinstance(res, sl.SimResult)
    return {"type": type(res).__name__, "simresult": ok,
            "n": int(res.t.size) if ok else None,
            "finite_t": bool(ok and np.all(np.isfinite(res.t))),
            "event": None if not ok or res.event is None else str(res.event)[:200]}


def run_api(call, case: str, expect: str, cwd: str | None = None) -> None:
    safe_note(case)
    out = run_forked(lambda: _summary(call()), TIMEOUT, cwd=cwd)
    if out.hang:
        fail("hang", f"no return after {TIMEOUT:g} s", case)
    if out.crash:
        fail("crash", out.describe(), case)
    if out.exc_type:
        if "ValueError" not in out.exc_mro:
            fail("api-exception", f"{out.exc_type}: {out.exc_msg[:400]}\n{out.tb[-1500:]}", case)
        check_api_error(out.exc_type, out.exc_mro, out.exc_msg, expect, case)
        return
    s = out.value
    if expect == REFUSE:
        fail("accepted-nonsense", f"returned {s}", case)
    if not s["simresult"] or not s["n"] or not s["finite_t"]:
        fail("api-result", f"not a usable SimResult: {s}", case)


def _raise_value(*a):
    return [1.0, 2.0]  # wrong shape: the simulator must refuse it


SIM_TABLE: dict[str, list[tuple[str, Any, str]]] = {
    "model": [("None", lambda: None, A), ("NewtonEulerModel(p)", lambda: sl.NewtonEulerModel(P), A),
              ("LagrangeModel(p)", lambda: sl.LagrangeModel(P), A), ("p", lambda: P, A),
              ("'newton_euler'", lambda: "newton_euler", R), ("1", lambda: 1, R),
              ("True", lambda: True, R)],
    "controller": [
        ("ModelBasedController(p)", lambda: sl.ModelBasedController(P), A),
        ("PIDController(p)", lambda: sl.PIDController(P), A),
        ("np.array(U_hover)", lambda: np.array(U_HOVER), A), ("U_hover list", lambda: U_HOVER, A),
        ("lambda t, y, r: U_hover", lambda: (lambda t, y, r: np.array(U_HOVER)), A),
        ("[True] * 4", lambda: [True] * 4, R),
        ("['1', '0', '0', '0']", lambda: ["1", "0", "0", "0"], R),
        ("U_hover[:3]", lambda: U_HOVER[:3], R),
        ("[nan, 0, 0, 0]", lambda: [math.nan, 0, 0, 0], R),
        ("None", lambda: None, R), ("'mba'", lambda: "mba", A), ("5.0", lambda: 5.0, R),
        ("lambda t, y, r: [1.0, 2.0]", lambda: _raise_value, R),
        ("[10**400, 0, 0, 0]", lambda: [10**400, 0, 0, 0], R)],
    "reference": [("None", lambda: None, A), ("Hover()", lambda: sl.trajectories.Hover(), A),
                  ("Circle()", lambda: sl.trajectories.Circle(), A),
                  ("TakeOff()", lambda: sl.trajectories.TakeOff(), A),
                  ("'circle'", lambda: "circle", R), ("5", lambda: 5, R)],
    "duration": [("0.05", lambda: 0.05, A), ("0.1", lambda: 0.1, A), ("1", lambda: 1, A),
                 ("np.float64(0.1)", lambda: np.float64(0.1), A),
                 ("Fraction(1, 10)", lambda: Fraction(1, 10), A),
                 ("0", lambda: 0, R), ("-1", lambda: -1, R), ("nan", lambda: math.nan, R),
                 ("inf", lambda: math.inf, R), ("1e-300", lambda: 1e-300, R),
                 ("True", lambda: True, R), ("'0.1'", lambda: "0.1", R), ("None", lambda: None, R),
                 ("[0.1]", lambda: [0.1], R), ("10**400", lambda: 10**400, R),
                 ("np.True_", lambda: np.True_, R), ("1e9", lambda: 1e9, ANY),
                 ("1e300", lambda: 1e300, ANY), ("Decimal('0.1')", lambda: Decimal("0.1"), ANY)],
    "dt": [("1e-3", lambda: 1e-3, A), ("2e-3", lambda: 2e-3, A), ("5e-4", lambda: 5e-4, A),
           ("0", lambda: 0, R), ("-1e-3", lambda: -1e-3, R), ("nan", lambda: math.nan, R),
           ("True", lambda: True, R), ("'0.001'", lambda: "0.001", R), ("None", lambda: None, R),
           ("10**400", lambda: 10**400, R), ("1e-300", lambda: 1e-300, ANY),
           ("1e300", lambda: 1e300, ANY)],
    "substeps": [("1", lambda: 1, A), ("2", lambda: 2, A), ("np.int64(2)", lambda: np.int64(2), A),
                 ("0", lambda: 0, R), ("-1", lambda: -1, R), ("1.5", lambda: 1.5, R),
                 ("2.0", lambda: 2.0, R), ("True", lambda: True, R), ("'1'", lambda: "1", R),
                 ("None", lambda: None, R), ("10**400", lambda: 10**400, R),
                 ("2**63", lambda: 2**63, ANY), ("2**62", lambda: 2**62, ANY)],
    "singularity_margin_deg": [
        ("5.0", lambda: 5.0, A), ("1", lambda: 1, A), ("45.5", lambda: 45.5, A),
        ("0", lambda: 0, R), ("90", lambda: 90, R), ("-1", lambda: -1, R),
        ("nan", lambda: math.nan, R), ("True", lambda: True, R), ("'5'", lambda: "5", R),
        ("1e300", lambda: 1e300, R)],
    # a record_every past the run keeps the first and last samples
    "record_every": [("1", lambda: 1, A), ("2", lambda: 2, A), ("10", lambda: 10, A),
                     ("0", lambda: 0, R), ("-1", lambda: -1, R), ("1.5", lambda: 1.5, R),
                     ("True", lambda: True, R), ("'1'", lambda: "1", R),
                     ("10**400", lambda: 10**400, A), ("2**63", lambda: 2**63, A)],
    "x0": [("None", lambda: None, A),
           ("hover state", lambda: sl.initial_state(P, [0.0, 0.0, 2.0]), A),
           ("zeros(15)", lambda: np.zeros(15), R),
           ("ones(16, bool)", lambda: np.ones(16, dtype=bool), R),
           ("['0'] * 16", lambda: ["0"] * 16, R),
           ("hover state with nan", lambda: np.r_[np.nan, np.zeros(15)], R),
           ("'x'", lambda: "x", R), ("5.0", lambda: 5.0, R),
           ("[[0.0] * 16]", lambda: [[0.0] * 16], R),
           ("[10**400] + [0] * 15", lambda: [10**400] + [0] * 15, R)],
}
SIM_DEFAULTS = {"controller": ("ModelBasedController(p)", lambda: sl.ModelBasedController(P), A),
                "duration": ("0.1", lambda: 0.1, A)}
SIM_POSITIONAL = ("model", "controller", "reference", "duration")


@st.composite
def api_call(draw, table, defaults):
    names = draw(st.lists(st.sampled_from(sorted(table)), min_size=0, max_size=2, unique=True))
    chosen = dict(defaults)
    for n in names:
        chosen[n] = draw(st.sampled_from(table[n]))
    return chosen


@fuzz_settings(3.0)
@given(chosen=api_call(SIM_TABLE, SIM_DEFAULTS))
def test_api_simulate(sandbox_root, chosen):
    """sl.simulate(...): a SimResult, or a ValueError for bad arguments."""
    case = "sl.simulate(" + ", ".join(f"{k}={lab}" for k, (lab, _, _) in chosen.items()) + ")"
    expect = combine(*(e for _, _, e in chosen.values()))

    def call():
        kwargs = {k: f() for k, (_, f, _) in chosen.items()}
        return sl.simulate(**kwargs)

    with Sandbox(sandbox_root) as box:
        box.freeze()
        run_api(call, f"{case}   # expected: {expect}", expect, cwd=str(box.path))
        new = box.changes()[0]
        if new:
            fail("api-wrote", f"simulate wrote files {new}", case)


RS_TABLE: dict[str, list[tuple[str, Any, str]]] = {
    "scenario": [(f"{n!r}", (lambda n=n: n), A) for n in BUILTIN_NAMES] + [
        ("Path('hover.toml')", lambda: Path("hover.toml"), A),
        ("load_scenario('hover')", lambda: sl.load_scenario("hover"), A),
        ("'nope'", lambda: "nope", R), ("'missing.toml'", lambda: "missing.toml", R),
        ("Path('adir')", lambda: Path("adir"), R), ("5", lambda: 5, R), ("None", lambda: None, R),
        ("True", lambda: True, R), ("b'hover'", lambda: b"hover", R)],
    "controller": [("None", lambda: None, A), ("'mba'", lambda: "mba", A),
                   ("'pid'", lambda: "pid", A),
                   ("ModelBasedController(p)", lambda: sl.ModelBasedController(P), A),
                   ("'MBA'", lambda: "MBA", A), ("1", lambda: 1, R), ("True", lambda: True, R)],
    "shaper": [("None", lambda: None, A), ("'none'", lambda: "none", A),
               ("'zvd'", lambda: "zvd", A), ("'ei(v_tol=0.02)'", lambda: "ei(v_tol=0.02)", A),
               ("design('zv', cable_length=1.0)",
                lambda: sl.shaping.design("zv", cable_length=1.0), A),
               ("{'kind': 'zv'}", lambda: {"kind": "zv"}, ANY),
               ("{'damping': 0.1}", lambda: {"damping": 0.1}, R),
               ("'bogus'", lambda: "bogus", R), ("5", lambda: 5, R), ("True", lambda: True, R),
               ("''", lambda: "", R)],
    "params": [("None", lambda: None, A),
               ("Params.sadr2014(cable_length=0.8)",
                lambda: sl.Params.sadr2014(cable_length=0.8), A),
               ("'p'", lambda: "p", R), ("{}", lambda: {}, R), ("5", lambda: 5, R)],
    "gains": [("None", lambda: None, A), ("'tuned'", lambda: "tuned", A),
              ("'paper'", lambda: "paper", A), ("{'kp_pos': 4.0}", lambda: {"kp_pos": 4.0}, A),
              ("{'kp_pos': [4.0, 4.0, 5.0]}", lambda: {"kp_pos": [4.0, 4.0, 5.0]}, A),
              ("{'kp_pos': True}", lambda: {"kp_pos": True}, R),
              ("{'kp_pos': '4'}", lambda: {"kp_pos": "4"}, R),
              ("{'max_tilt_deg': 200}", lambda: {"max_tilt_deg": 200}, R),
              ("{'max_tilt_deg': True}", lambda: {"max_tilt_deg": True}, R),
              ("{'setpoint_rate_limit': True}", lambda: {"setpoint_rate_limit": True}, R),
              ("{'i_limit_pos': True}", lambda: {"i_limit_pos": True}, R),
              ("{'kp_pos': nan}", lambda: {"kp_pos": math.nan}, R),
              ("{'kp_pos': 10**400}", lambda: {"kp_pos": 10**400}, R),
              ("{'bogus': 1}", lambda: {"bogus": 1}, R), ("'bogus'", lambda: "bogus", R),
              ("5", lambda: 5, R), ("True", lambda: True, R)],
    "duration": [("None", lambda: None, A), ("0.05", lambda: 0.05, A), ("0.2", lambda: 0.2, A),
                 ("0", lambda: 0, R), ("-1", lambda: -1, R), ("nan", lambda: math.nan, R),
                 ("inf", lambda: math.inf, R), ("True", lambda: True, R),
                 ("'0.1'", lambda: "0.1", R), ("10**400", lambda: 10**400, R),
                 ("1e-300", lambda: 1e-300, R), ("1e9", lambda: 1e9, ANY),
                 ("1e300", lambda: 1e300, ANY)],
    "model": [("None", lambda: None, A), ("'newton_euler'", lambda: "newton_euler", A),
              ("'lagrange'", lambda: "lagrange", A), ("'bogus'", lambda: "bogus", R),
              ("5", lambda: 5, R), ("True", lambda: True, R), ("0", lambda: 0, R),
              ("''", lambda: "", R)],
    "shaper_tuning": [("'pendulum'", lambda: "pendulum", A),
                      ("'closed-loop'", lambda: "closed-loop", A),
                      ("'bogus'", lambda: "bogus", R), ("None", lambda: None, R),
                      ("5", lambda: 5, R)],
}
RS_DEFAULTS = {"scenario": ("'hover'", lambda: "hover", A), "duration": ("0.1", lambda: 0.1, A)}


@fuzz_settings(3.0)
@given(chosen=api_call(RS_TABLE, RS_DEFAULTS))
def test_api_run_scenario(sandbox_root, chosen):
    """sl.run_scenario(...): a SimResult, or a ValueError for bad arguments."""
    case = ("sl.run_scenario(" + ", ".join(f"{k}={lab}" for k, (lab, _, _) in chosen.items())
            + ")")
    expect = combine(*(e for _, _, e in chosen.values()))
    ctrl = chosen.get("controller", ("None",))[0]
    if chosen.get("gains", ("None",))[0] != "None" and ctrl != "None" and not ctrl.startswith("'"):
        expect = REFUSE  # gains belong to a controller given by name, not to an instance

    def call():
        kwargs = {k: f() for k, (_, f, _) in chosen.items()}
        return sl.run_scenario(kwargs.pop("scenario"), **kwargs)

    with Sandbox(sandbox_root) as box:
        box.freeze()
        run_api(call, f"{case}   # expected: {expect}", expect, cwd=str(box.path))
        new = box.changes()[0]
        if new:
            fail("api-wrote", f"run_scenario wrote files {new}", case)


# ============================================================================ 4. real processes
SUBPROCESS_CASES = [
    (["run", "nope.toml", "--out", "o"], 2, "missing scenario file"),
    (["run", "hover", "--duration", "nan", "--out", "o"], 2, "--duration nan"),
    (["run", "big.toml", "--duration", "0.05", "--out", "o"], 2, "10**400 in [params]"),
    (["run", "bom.toml", "--duration", "0.05", "--out", "o"], 0, "UTF-8 BOM accepted"),
]


@pytest.mark.parametrize(("argv", "status", "why"), SUBPROCESS_CASES,
                         ids=[c[2] for c in SUBPROCESS_CASES])
def test_real_process(sandbox_root, argv, status, why):
    """`python -m slungload ...` as a user runs it: one stderr line and exit 2, or a run."""
    with Sandbox(sandbox_root) as box:
        (box.path / "big.toml").write_text(
            BUILTIN_TEXT["hover"] + f"\n[params]\nm_load = {10**400}\n")
        (box.path / "bom.toml").write_bytes(b"\xef\xbb\xbf" + BUILTIN_TEXT["hover"].encode())
        box.freeze()
        env = dict(os.environ)
        src = str(Path(sl.__file__).resolve().parent.parent)
        env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
        cmd = [sys.executable, "-m", "slungload", *argv]
        case = " ".join(["python", "-m", "slungload", *argv]) + f"   # {why}"
        try:
            p = subprocess.run(cmd, cwd=box.path, env=env, capture_output=True, text=True,
                               timeout=max(120.0, TIMEOUT))
        except subprocess.TimeoutExpired:
            fail("hang", "the process did not exit", case)
        res = CliResult.__new__(CliResult)
        res.argv, res.box, res.case = argv, box, case
        res.rc, res.stdout, res.stderr = p.returncode, p.stdout, p.stderr
        res.new_files, res.new_dirs, res.changed = box.changes()
        if "Traceback" in p.stderr:
            fail("traceback", p.stderr[-2000:], case)
        if p.returncode != status:
            fail("bad-exit", f"exit {p.returncode}, expected {status}; stderr "
                             f"{short(p.stderr, 400)!r}", case)
        check_run(res, REFUSE if status == 2 else ACCEPT, "o")
