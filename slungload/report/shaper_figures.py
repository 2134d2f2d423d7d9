"""Figures of input shapers: their sensitivity curves (residual vibration against frequency)."""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

from slungload.shaping.base import Shaper, insensitivity, sensitivity_curve

__all__ = ["write_sensitivity_plot", "TOL", "format_insensitivity"]

#: Vibration tolerance of the printed insensitivity and of the plotted line (fraction).
TOL = 0.05


def format_insensitivity(x: float) -> str:
    """An insensitivity (a width in units of the design frequency) for tables and legends.

    Parameters
    ----------
    x : float
        Insensitivity (unitless).

    Returns
    -------
    str
        Three decimals, or ``"unbounded"``.
    """
    return "unbounded" if math.isinf(x) else f"{x:.3f}"


def write_sensitivity_plot(path: str | os.PathLike, shapers: list[tuple[str, Shaper]]) -> Path:
    """Write the sensitivity curves of some shapers to an image, atomically.

    Parameters
    ----------
    path : str or path-like
        Output file; its suffix picks the format (``.png``, ``.pdf``, ``.svg``, ...).
    shapers : list of (str, Shaper)
        Each shaper with its legend label.

    Returns
    -------
    Path
        The file written.

    Notes
    -----
    The figure is drawn with matplotlib's Agg canvas (no display needed), written to a
    temporary file in the target directory and moved into place with :func:`os.replace`, so
    a failure leaves no half-written file behind.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    target = Path(path)
    directory = target.parent if str(target.parent) else Path(".")
    if not directory.is_dir():
        raise FileNotFoundError(
            f"--plot {str(path)!r}: directory {str(directory)!r} does not exist"
        )
    fig = Figure(figsize=(9.0, 4.5))
    canvas = FigureCanvasAgg(fig)
    fmt = target.suffix.lstrip(".").lower()
    if fmt not in canvas.get_supported_filetypes():
        raise ValueError(
            f"--plot {str(path)!r}: unsupported image type {fmt or '(none)'!r}; use one of "
            f"{', '.join(sorted(canvas.get_supported_filetypes()))}"
        )
    ax = fig.add_subplot(1, 1, 1)
    for label, sh in shapers:
        r, v = sensitivity_curve(sh)
        ax.plot(r, v, label=f"{label} (I = {format_insensitivity(insensitivity(sh, TOL))})")
    ax.axhline(TOL, color="0.4", linestyle="--", linewidth=1.0, label=f"{TOL * 100:g} % tolerance")
    ax.set_xlabel("frequency ratio omega / omega_design")
    ax.set_ylabel("residual vibration V (fraction)")
    first = shapers[0][1]
    ax.set_title(f"Shaper sensitivity: design {first.frequency:.4g} rad/s, "
                 f"damping {first.damping:g}")
    ax.set_xlim(0.0, 2.0)
    ax.set_ylim(0.0, 1.05)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small")
    fig.tight_layout()

    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format=fmt)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except OSError as exc:
        _remove_quietly(tmp)
        raise ValueError(f"--plot {str(path)!r}: cannot write the file: {exc.strerror or exc}"
                         ) from None
    except BaseException:
        _remove_quietly(tmp)
        raise
    return target


def _remove_quietly(path: str) -> None:
    try:
        os.unlink(path)
    except FileNotFoundError:
        pass
