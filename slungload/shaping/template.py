"""Template for a new shaper kind: copy this module, change what the comments say.

This working example re-derives the two-impulse zero-vibration (ZV) shaper from its
defining conditions. It is deliberately NOT registered (``slungload shaper`` and
:func:`~slungload.shaping.registry.design` do not know it); ``tests/test_shapers.py`` checks
that it meets the contract of :mod:`slungload.shaping.base`.

To add a kind:

1. Copy this file to ``slungload/shaping/<family>.py`` (named for what it holds).
2. Rewrite :func:`two_impulse_zv` as your design function (same signature shape:
   damping ratio first, then one keyword float per option) and its docstring.
3. Declare your options as :class:`~slungload.shaping.base.OptionSpec` (default, range,
   unit in the description) and your damping range in the :class:`ShaperKind` at the end.
4. Add one line ``<family>.<NAME>_KIND,`` to the tuple of
   :data:`slungload.shaping.registry.REGISTRY`, where listings should show it.
5. Add tests: zero (or the designed) residual vibration at the design frequency for
   undamped and damped designs, as the template's test does.

Units: the design function works for a natural frequency of 1 rad/s, so its times are in
units of ``1 / omega_n`` (s rad/s); ``design()`` divides them by the design frequency
(rad/s) to give seconds. Damping ratios and amplitudes are unitless.
"""

from __future__ import annotations

import math

import numpy as np

from slungload.shaping.base import ShaperKind

__all__ = ["two_impulse_zv", "TEMPLATE_KIND"]


# CHANGE: the name, the docstring and the body. Keep the signature shape
# ``(zeta: float, <option>: float = <default>, ...) -> (times, amplitudes)``.
def two_impulse_zv(zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """Two impulses that cancel the design mode exactly (the ZV shaper, re-derived).

    Parameters
    ----------
    zeta : float
        Design damping ratio (unitless), in [0, 1).

    Returns
    -------
    times : ndarray, shape (2,)
        Impulse times in units of ``1 / omega_n`` (s rad/s), for omega_n = 1 rad/s:
        ``[0, pi / sqrt(1 - zeta^2)]``, i.e. 0 and half a damped period.
    amplitudes : ndarray, shape (2,)
        Impulse amplitudes (unitless) ``[1, K] / (1 + K)``, positive, summing to 1.

    Notes
    -----
    After the last impulse the mode's motion is the sum of the two impulses' responses,
    ``A_i exp(zeta w (t_i - t_2))`` times a sinusoid of phase ``omega_d t_i``
    (``omega_d = sqrt(1 - zeta^2)`` rad/s here). They cancel when the phases are opposite,
    ``omega_d t_2 = pi``, and the damped magnitudes equal,
    ``A_1 = A_2 exp(zeta t_2)``: ``A_2 / A_1 = K = exp(-zeta pi / sqrt(1 - zeta^2))``.
    """
    # Work at omega_n = 1 rad/s; design() scales the times to the real frequency.
    omega_d = math.sqrt(1.0 - zeta * zeta)
    t2 = math.pi / omega_d                   # opposite phase: omega_d t_2 = pi
    k = math.exp(-zeta * t2)                 # equal magnitudes after damping
    amplitudes = np.array([1.0, k]) / (1.0 + k)  # positive, summing to 1
    times = np.array([0.0, t2])              # the first impulse at exactly 0, increasing
    return times, amplitudes


# CHANGE: one ShaperKind per kind. Arguments: canonical name (lower case, unique), the
# design function, the exclusive damping limit (1.0 for exact closed forms; a numerical
# design gives the largest damping it was verified for), then optionally:
#   options={"v_tol": OptionSpec(0.05, 0.0, 0.25, description="tolerated vibration (fraction)")}
#   aliases=("other-name",), description="one line for listings",
#   zeta_limit=lambda options: ...   (a damping limit depending on the options)
# Not registered: add ``template.TEMPLATE_KIND,`` to REGISTRY only to try it out locally.
TEMPLATE_KIND = ShaperKind("template_zv", two_impulse_zv, 1.0,
                           description="template: ZV re-derived, 2 impulses (not registered)")
