"""The registry of shaper kinds, and designing a shaper by kind name or spec.

:data:`REGISTRY` holds one line per kind; a new kind is a module following the contract of
:mod:`slungload.shaping.base` (start from :mod:`slungload.shaping.template`) plus its line
here. :func:`design` validates the inputs, fills in the options' defaults, calls the kind's
design function for 1 rad/s and scales the times to the design frequency.

All times are in seconds, frequencies in rad/s, lengths in m, gravity in m/s^2, damping
ratios and amplitudes unitless.
"""

from __future__ import annotations

import math
import re

import numpy as np

from slungload import validation
from slungload.shaping import ei_family, zv_family
from slungload.shaping.base import G_STANDARD, Shaper, ShaperError, ShaperKind
from slungload.shaping.ei_family import V_TOL_MIN_DAMPED
from slungload.validation import name_key, show

__all__ = [
    "REGISTRY",
    "KINDS",
    "canonical_kind",
    "design",
    "design_from_spec",
    "parse_spec",
]

#: Every shaper kind, by canonical name, in the order listings show them: one line per kind.
REGISTRY: dict[str, ShaperKind] = {
    k.name: k
    for k in (
        zv_family.ZV_KIND,
        zv_family.MZV_KIND,
        zv_family.ZVD_KIND,
        zv_family.ZVDD_KIND,
        zv_family.ZVDDD_KIND,
        ei_family.EI_KIND,
        ei_family.EI2_KIND,
        ei_family.EI3_KIND,
    )
}

#: Canonical kind names, in the order listings show them.
KINDS: tuple[str, ...] = tuple(REGISTRY)

#: Every accepted name (compared by :func:`slungload.validation.name_key`) -> canonical name.
_ALIASES: dict[str, str] = {
    **{name_key(k): k for k in REGISTRY},
    **{name_key(a): k.name for k in REGISTRY.values() for a in k.aliases},
}


def canonical_kind(kind: str) -> str:
    """The canonical name of a shaper kind (case-insensitive; aliases accepted).

    Parameters
    ----------
    kind : str
        A kind name or alias, any case, spaces, hyphens and underscores alike
        (``"2-hump ei"``, ``"2hump_ei"``).

    Returns
    -------
    str
        The canonical name, a key of :data:`REGISTRY`.

    Raises
    ------
    ShaperError
        For an unknown kind; the message lists the known ones.
    """
    key = name_key(kind) if isinstance(kind, str) else None
    if key not in _ALIASES:
        raise ShaperError(f"shaper kind {show(kind)} is unknown: known kinds are "
                          f"{', '.join(KINDS)}")
    return _ALIASES[key]


def design(kind: str, cable_length: float | None = None, frequency: float | None = None,
           damping: float = 0.0, g: float = G_STANDARD, **options: float) -> Shaper:
    """Design an input shaper for one vibration mode.

    Parameters
    ----------
    kind : str
        Shaper kind, case-insensitive: one of :data:`KINDS` (``zv``, ``mzv``, ``zvd``,
        ``zvdd``, ``zvddd``, ``ei``, ``ei2``, ``ei3``) or an alias (``2hump_ei``,
        ``2-hump-ei``, ``3hump_ei``, ...).
    cable_length : float, optional
        Pendulum length (m, > 0); gives the design frequency ``sqrt(g / cable_length)``
        (paper eq. 33). Give exactly one of ``cable_length`` and ``frequency``.
    frequency : float, optional
        Design natural frequency (rad/s, finite, > 0).
    damping : float, optional
        Design damping ratio (unitless), in ``[0, zeta_max)`` of the kind: 1 for the closed
        forms (ZV family, MZV); for the numerically solved EI family a limit that falls with
        ``v_tol`` (:meth:`ShaperKind.damping_limit`; at the default v_tol = 0.05: 0.6 for
        EI, 0.43 for 2-hump EI, 0.30 for 3-hump EI). Default 0.
    g : float, optional
        Gravitational acceleration (m/s^2) used with ``cable_length``; default 9.80665.
    **options : float
        Kind-specific options: ``v_tol`` (tolerated vibration, fraction in (0, 0.25],
        default 0.05; at least 0.005 when damped) for ``ei``, ``ei2``, ``ei3``.

    Returns
    -------
    Shaper
        Times in seconds, amplitudes summing to 1.

    Raises
    ------
    ShaperError
        Unknown kind or option, a frequency or cable length <= 0, a damping out of the
        kind's range, both or neither of ``cable_length`` / ``frequency``, or a numerical EI
        design that fails its checks. The message is one line naming the field.

    Notes
    -----
    ZV, ZVD, ZVDD, ZVDDD and MZV are exact closed forms for any damping. The undamped EI
    family has closed forms (Singhose); with damping, no closed form exists and the defining
    conditions are solved with :func:`scipy.optimize.root`: unit sum, ``V = v_tol`` with
    ``dV/domega = 0`` at the design frequency (EI, 3-hump EI) or ``V = 0`` there (2-hump EI),
    exact zeros of ``V`` on both sides (2 or 4) and humps ``V = v_tol, dV/domega = 0``
    between them (2-hump, 3-hump). The solve follows the damping from 0 in steps of 0.01,
    starting from the closed form; the result is checked (converged to 1e-11, amplitudes
    positive, times increasing, zeros and humps in the undamped order, ``V <= v_tol``
    between the outer zeros).

    Examples
    --------
    >>> sh = design("zvd", cable_length=1.0)
    >>> [round(t, 4) for t in sh.times.tolist()], sh.amplitudes.tolist()
    ([0.0, 1.0032, 2.0064], [0.25, 0.5, 0.25])
    """
    name = canonical_kind(kind)
    spec = REGISTRY[name]
    if (cable_length is None) == (frequency is None):
        which = "both" if cable_length is not None else "neither"
        raise ShaperError(
            f"cable_length / frequency: give exactly one of cable_length (m) or frequency "
            f"(rad/s), got {which}"
        )
    if cable_length is not None:
        length = validation.positive("cable_length", cable_length, "m", error=ShaperError)
        w = math.sqrt(validation.positive("g", g, "m/s^2", error=ShaperError) / length)
    else:
        w = validation.positive("frequency", frequency, "rad/s", error=ShaperError)
    opts: dict[str, float] = {}
    for key, value in options.items():
        if key not in spec.options:
            takes = (f"it takes {', '.join(spec.options)}" if spec.options
                     else "it takes no options")
            raise ShaperError(f"option {show(key)} = {show(value)} is unknown for shaper "
                              f"'{name}': {takes}")
        opts[key] = spec.options[key].check(name, key, value)
    for key, o in spec.options.items():
        opts.setdefault(key, o.default)
    zeta = validation.real("damping", damping, error=ShaperError)
    if zeta > 0.0 and "v_tol" in opts and opts["v_tol"] < V_TOL_MIN_DAMPED:
        raise ShaperError(
            f"v_tol = {opts['v_tol']!r}: must be >= {V_TOL_MIN_DAMPED:g} for a damped "
            f"'{name}' shaper (damping {zeta:g} > 0)"
        )
    zeta_max = spec.damping_limit(opts)
    try:
        validation.in_range("damping", damping, 0.0, zeta_max, high_open=True,
                            error=ShaperError)
    except ShaperError as exc:
        where = f" with v_tol = {opts['v_tol']:g}" if spec.zeta_limit is not None else ""
        raise ShaperError(f"{exc} for shaper '{name}'{where}") from None
    times, amps = spec.make(zeta, **opts)
    times = np.asarray(times, dtype=float) / w
    amps = np.asarray(amps, dtype=float)
    return Shaper(times=times, amplitudes=amps / amps.sum(), kind=name, frequency=w,
                  damping=zeta, options=opts)


_SPEC_RE = re.compile(r"^\s*([A-Za-z0-9_\- ]+?)\s*(?:\((.*)\))?\s*$")
_OPT_RE = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*=\s*([^=,\s]+)\s*$")


def parse_spec(text: str) -> tuple[str, dict[str, float]]:
    """Split a shaper name that carries options, such as ``"ei(v_tol=0.02)"``.

    Parameters
    ----------
    text : str
        ``KIND`` or ``KIND(name=value, ...)``, values numbers.

    Returns
    -------
    kind : str
        The canonical kind (validated against the registry).
    options : dict of str to float
        The options as written (checked against the kind by :func:`design`).

    Raises
    ------
    ShaperError
        Malformed text, an unknown kind, a repeated or non-numeric option.
    """
    if not isinstance(text, str):
        raise ShaperError(f"shaper spec {show(text)}: must be a string like 'zvd' or "
                          "'ei(v_tol=0.05)'")
    m = _SPEC_RE.match(text)
    if not m:
        raise ShaperError(f"shaper spec {show(text)} is malformed: write KIND or "
                          "KIND(name=value, ...)")
    kind = canonical_kind(m.group(1))
    options: dict[str, float] = {}
    body = m.group(2)
    if body is not None and body.strip():
        for part in body.split(","):
            om = _OPT_RE.match(part)
            if not om:
                raise ShaperError(
                    f"shaper spec {show(text)} is malformed: option {show(part.strip())} is "
                    "not name=value"
                )
            key, raw = om.group(1), om.group(2)
            if key in options:
                raise ShaperError(f"shaper spec {show(text)}: option {show(key)} is given twice")
            try:
                options[key] = float(raw)
            except ValueError:
                raise ShaperError(
                    f"shaper spec {show(text)}: option {show(key)} = {show(raw)} is not a number"
                ) from None
    return kind, options


def design_from_spec(text: str, cable_length: float | None = None,
                     frequency: float | None = None, damping: float = 0.0,
                     g: float = G_STANDARD) -> Shaper:
    """Design a shaper from a name that carries its options, e.g. ``"ei(v_tol=0.02)"``.

    Parameters
    ----------
    text : str
        Shaper spec, see :func:`parse_spec`.
    cable_length : float, optional
        Pendulum length (m); exactly one of this and ``frequency``.
    frequency : float, optional
        Design natural frequency (rad/s).
    damping : float, optional
        Design damping ratio (unitless); default 0.
    g : float, optional
        Gravitational acceleration (m/s^2); default 9.80665.

    Returns
    -------
    Shaper
        As :func:`design`.
    """
    kind, options = parse_spec(text)
    return design(kind, cable_length=cable_length, frequency=frequency, damping=damping, g=g,
                  **options)
