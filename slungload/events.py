"""Why a run stops early: the events the simulator detects, by code and by name.

The compiled loop returns an integer code; :func:`event_from_code` turns it into the
:class:`Event` a result carries. Codes are module-level integers so that numba treats them
as constants.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Event", "event_from_code", "EVENT_NONE", "EV_SLACK", "EV_NONFINITE", "EV_PITCH",
           "EV_CABLE", "EV_LENGTH", "EVENTS"]

EVENT_NONE = 0
EV_SLACK = 1
EV_NONFINITE = 2
EV_PITCH = 3
EV_CABLE = 4
EV_LENGTH = 5

#: Code -> (name, what happened).
EVENTS = {
    EV_SLACK: ("slack_cable", "the cable tension would go negative (the cable would go slack)"),
    EV_NONFINITE: ("non_finite_state",
                   "the state or the command became NaN or infinite (divergence)"),
    EV_PITCH: ("pitch_singularity",
               "the pitch came near +-90 deg, where the Euler angles are singular"),
    EV_CABLE: ("cable_angle_singularity",
               "the cable angle alpha came near +-90 deg (cable horizontal), where the swing "
               "coordinates are singular"),
    EV_LENGTH: ("cable_length_limit",
                "the winch's cable came shorter than 5 cm (the load hauled up to the "
                "quadrotor), where the swing coordinates are singular"),
}


@dataclass(frozen=True)
class Event:
    """Why a run stopped early.

    Parameters
    ----------
    name : str
        ``slack_cable``, ``non_finite_state``, ``pitch_singularity``,
        ``cable_angle_singularity`` or ``cable_length_limit``.
    time : float
        Time (s) of the control instant at which it was detected.
    message : str
        A sentence saying what happened.
    """

    name: str
    time: float
    message: str

    def to_dict(self) -> dict:
        """The event as a JSON-friendly dict.

        Returns
        -------
        dict
            ``name``, ``time_s`` (s) and ``message``.
        """
        return {"name": self.name, "time_s": self.time, "message": self.message}


def event_from_code(code: int, time: float) -> Event:
    """The :class:`Event` for a code of the compiled loop.

    Parameters
    ----------
    code : int
        A key of :data:`EVENTS`.
    time : float
        When it was detected (s).

    Returns
    -------
    Event
        Its name and a message with the time.
    """
    name, msg = EVENTS[code]
    return Event(name=name, time=time, message=f"stopped at t = {time:.4g} s: {msg}")
