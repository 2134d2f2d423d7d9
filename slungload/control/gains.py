"""Controller gains: the shared base of every gains class, with validation and presets.

A controller's gains are a dataclass deriving from :class:`Gains`, in the controller's own
module, with

- its fields (a gain given as one number applies to the three axes; ``TRIPLES`` names
  those fields; a field whose default is a boolean is a switch and takes only a
  boolean; a field whose default is None may stay None, a value the controller derives),
  all numbers checked to be finite and >= 0 (a field that may be negative needs its own
  ``__post_init__`` check instead), and ``max_tilt_deg``, if it has one, in (0, 90);
- ``PRESETS``: preset name -> field values (``"tuned"``, the default, and ``"paper"``,
  Table 1 of the paper, for the paper's controllers);
- ``to_array(params)``: the flat float64 array its compiled update reads, laid out by the
  ``G_*`` indices of its module.

The gains of the built-in controllers: :class:`~slungload.control.model_based.MBAGains`,
:class:`~slungload.control.pid.PIDGains`.
"""

from __future__ import annotations

from dataclasses import asdict, fields
from typing import Any, ClassVar

import numpy as np

from slungload import validation as check
from slungload.params import Params

__all__ = ["Gains", "GainError"]


class GainError(ValueError):
    """A gain is out of range; the message names it."""


def _triple(name: str, v: object) -> tuple[float, float, float]:
    if check.is_number(v):
        return (check.real(name, v, error=GainError),) * 3
    if isinstance(v, str | bytes) or not check.is_sequence(v) or len(v) != 3:
        raise GainError(f"{name} = {check.show(v)}: must be a number or three numbers "
                        "(x, y, z)")
    return tuple(check.real(f"{name}[{i}]", x, error=GainError)  # type: ignore[return-value]
                 for i, x in enumerate(v))


class Gains:
    """Base of the gains dataclasses: presets, checks and the plain-dict form.

    Subclasses are dataclasses that set ``TRIPLES`` (fields given per axis), ``PRESETS``
    and implement :meth:`to_array`; their ``__post_init__`` is this class's.
    """

    #: Fields that hold three values (x, y, z or roll, pitch, yaw); one number means all.
    TRIPLES: ClassVar[tuple[str, ...]] = ()
    #: Preset name -> field values that differ from the defaults.
    PRESETS: ClassVar[dict[str, dict[str, Any]]] = {"tuned": {}}

    def __post_init__(self) -> None:
        for name in self.TRIPLES:
            setattr(self, name, _triple(name, getattr(self, name)))
        for f in fields(self):  # type: ignore[arg-type]
            v = getattr(self, f.name)
            if isinstance(f.default, bool):  # a switch: true or false, nothing else
                if not isinstance(v, bool):
                    raise GainError(f"{f.name} = {check.show(v)}: must be true or false")
                continue
            if f.default is None and v is None:  # derived by the controller when unset
                continue
            vals = v if isinstance(v, tuple) else (v,)
            for i, x in enumerate(vals):
                label = f.name if len(vals) == 1 else f"{f.name}[{i}]"
                xf = check.real(label, x, error=GainError)
                if xf < 0.0:
                    raise GainError(f"{label} = {x!r}: gains must be >= 0")
        if hasattr(self, "max_tilt_deg"):
            check.in_range("max_tilt_deg", self.max_tilt_deg, 0.0, 90.0, "deg",
                           low_open=True, high_open=True, error=GainError)

    @classmethod
    def preset(cls, name: str) -> Gains:
        """The gains of a named preset.

        Parameters
        ----------
        name : str
            A key of ``PRESETS``: ``"tuned"`` (default) or ``"paper"`` (Table 1).

        Returns
        -------
        Gains
            A new instance of the class.

        Raises
        ------
        GainError
            For an unknown preset, listing the known ones.
        """
        key = check.lookup("gains preset", name, cls.PRESETS, error=GainError)
        return cls(**cls.PRESETS[key])

    def to_array(self, params: Params) -> np.ndarray:
        """The flat array the compiled update reads.

        Parameters
        ----------
        params : Params
            The controller's model of the plant (for limits derived from it).

        Returns
        -------
        ndarray
            float64, laid out by the ``G_*`` indices of the controller's module.
        """
        raise NotImplementedError

    def as_dict(self) -> dict:
        """The fields as a plain dict (triples as lists), for JSON and TOML.

        Returns
        -------
        dict
            Field name -> value.
        """
        return {k: list(v) if isinstance(v, tuple) else v
                for k, v in asdict(self).items()}  # type: ignore[call-overload]
