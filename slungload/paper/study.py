"""What a reproduction writes: each run's files, the summary table's rows, the paragraphs.

Shared by the sections of :mod:`slungload.paper.reproduce` and
:mod:`slungload.paper.antiswing`.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from slungload.report.interactive import ReportRun, report_run
from slungload.results import SimResult
from slungload.run_files import write_run

__all__ = ["Report", "CSV_EVERY", "REPORT_RATE", "CONTROLLERS", "PRESETS", "fmt"]

CSV_EVERY = 10  # trajectory.csv at 100 Hz (the control rate is 1 kHz)
#: Samples per second of flight in report.html (37 runs: about 6 MB of data).
REPORT_RATE = 25.0
#: The paper's two controllers (registry names) and the two gain sets of each.
CONTROLLERS = ("mba", "pid")
PRESETS = ("tuned", "paper")


@dataclass
class Report:
    """What a reproduction has written so far: files, table rows, paragraphs.

    Parameters
    ----------
    out : Path
        The output folder; runs go under ``out/runs``.
    rows : list of dict
        The summary table's rows, one per saved run (see :meth:`save_run`).
    paragraphs : list of (str, str)
        The summary's paragraphs as ``(title, Markdown text)``.
    files : list of Path
        Every file written (or to be written) so far.
    flights : list of ReportRun
        Every saved run, resampled for report.html (:data:`REPORT_RATE`).
    log : callable
        ``log(message)`` for progress lines; default :func:`print`.
    """

    out: Path
    rows: list[dict] = field(default_factory=list)
    paragraphs: list[tuple[str, str]] = field(default_factory=list)
    files: list[Path] = field(default_factory=list)
    flights: list[ReportRun] = field(default_factory=list)
    log: Callable[[str], None] = print

    def save_run(self, key: str, res: SimResult, extra: dict | None = None) -> dict:
        """Write one run's files under ``runs/KEY`` (trajectory.csv at 100 Hz, columns.json,
        metrics.json: :func:`slungload.run_files.write_run`) and add its row to the table.

        Parameters
        ----------
        key : str
            The run's name (its folder and its row's label).
        res : SimResult
            The flight.
        extra : dict, optional
            More metrics for its row and its ``metrics.json``.

        Returns
        -------
        dict
            The row: ``run`` and every metric.
        """
        folder = self.out / "runs" / key
        m = res.metrics()
        m.update(extra or {})
        m["info"] = {k: v for k, v in res.info.items() if k != "params"}
        self.files += write_run(res, folder, json.dumps(m, indent=2) + "\n", every=CSV_EVERY)
        self.flights.append(report_run(res, name=key, group=str(res.info.get("scenario") or key),
                                       rate=REPORT_RATE, metrics=m))
        row = {"run": key, **m}
        self.rows.append(row)
        return row

    def figure(self, name: str) -> Path:
        """The path of a figure file, recorded as written.

        Parameters
        ----------
        name : str
            File name inside the output folder.

        Returns
        -------
        Path
            Where to write it.
        """
        path = self.out / name
        self.files.append(path)
        return path

    def say(self, title: str, text: str) -> None:
        """Add a paragraph to the summary.

        Parameters
        ----------
        title : str
            Its heading.
        text : str
            Its text (Markdown).
        """
        self.paragraphs.append((title, text))


def _fmt(x: float | None, spec: str = ".3g") -> str:
    return "n/a" if x is None else format(x, spec)


def fmt(x: float | None, spec: str = ".3g") -> str:
    """A number for the summary, or ``n/a``.

    Parameters
    ----------
    x : float or None
        The number.
    spec : str
        Its format specification.

    Returns
    -------
    str
        The formatted number, ``"n/a"`` for None.
    """
    return "n/a" if x is None else format(x, spec)
