"""Analysis of the closed loop: linearisation at hover, modes, the swing mode, loop poles.

- :mod:`slungload.analysis.closed_loop`: the sampled closed loop as a one-period map;
- :mod:`slungload.analysis.modes`: its modes at a hover and the load's swing mode;
- :mod:`slungload.analysis.poles`: the loops' designed poles in closed form;
- :mod:`slungload.analysis.modes_report`: the Markdown report of ``slungload modes``.
"""

from slungload.analysis.closed_loop import STATE_NAMES, closed_loop_step
from slungload.analysis.modes import (
    PLANES,
    ClosedLoopModes,
    Mode,
    SwingMode,
    closed_loop_modes,
    swing_mode,
)
from slungload.analysis.modes_report import report
from slungload.analysis.poles import loop_poles

__all__ = ["PLANES", "STATE_NAMES", "ClosedLoopModes", "Mode", "SwingMode",
           "closed_loop_modes", "closed_loop_step", "loop_poles", "report", "swing_mode"]
