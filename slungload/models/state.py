"""The state layout of the taut-cable models: names, units and indices, in one place.

The 8-DOF models (constant cable length, taut cable) have the generalized coordinates
``q = [x, y, z, phi, theta, psi, alpha, beta]`` (m, m, m, rad, ...) and the state
``y = [q, q_dot]`` (16 values, SI units and radians). Compiled code reads the state by the
named indices below (module-level integers, compile-time constants for numba), never by
bare numbers; Python code reads the names from a model's :class:`StateLayout`.

The 9-DOF models of the winch (:mod:`slungload.models.winch`) add the cable length ``r``
(m) as the ninth coordinate, ``q = [x, y, z, phi, theta, psi, alpha, beta, r]``, 18
states: the first eight coordinates keep their indices, the rates start at
``N_Q_WINCH``.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "StateLayout",
    "TAUT_CABLE",
    "X", "Y", "Z", "PHI", "THETA", "PSI", "ALPHA", "BETA",
    "VX", "VY", "VZ", "PHI_DOT", "THETA_DOT", "PSI_DOT", "ALPHA_DOT", "BETA_DOT",
    "N_Q", "N_STATE",
    "WINCH_CABLE", "R", "R_DOT", "N_Q_WINCH", "N_STATE_WINCH",
]

#: Positions of the coordinates in q (and in the state y).
X, Y, Z, PHI, THETA, PSI, ALPHA, BETA = range(8)
#: Number of generalized coordinates of the taut-cable models.
N_Q = 8
#: Positions of the rates in the state ``y = [q, q_dot]``.
VX, VY, VZ, PHI_DOT, THETA_DOT, PSI_DOT, ALPHA_DOT, BETA_DOT = range(N_Q, 2 * N_Q)
#: Length of the state of the taut-cable models.
N_STATE = 2 * N_Q
#: The winch layout: the cable length r after the eight coordinates, its rate last.
N_Q_WINCH = 9
R = 8
N_STATE_WINCH = 2 * N_Q_WINCH
R_DOT = N_STATE_WINCH - 1


@dataclass(frozen=True)
class StateLayout:
    """Names and units of a model's state ``[q, q_dot]``.

    Parameters
    ----------
    coordinates : tuple of str
        Names of the generalized coordinates, in order.
    units : tuple of str
        Unit of each coordinate (``"m"``, ``"rad"``); a rate's unit is that over s.
    """

    coordinates: tuple[str, ...]
    units: tuple[str, ...]

    def __post_init__(self) -> None:
        if len(self.coordinates) != len(self.units):
            raise ValueError(f"units: expected {len(self.coordinates)} units, one per "
                             f"coordinate, got {len(self.units)}")

    @property
    def n_q(self) -> int:
        """Number of generalized coordinates."""
        return len(self.coordinates)

    @property
    def size(self) -> int:
        """Length of the state vector, ``2 n_q``."""
        return 2 * self.n_q

    @property
    def rates(self) -> tuple[str, ...]:
        """Names of the rates: each coordinate's name with ``_dot``."""
        return tuple(f"{c}_dot" for c in self.coordinates)

    @property
    def names(self) -> tuple[str, ...]:
        """Names of the whole state, coordinates then rates."""
        return self.coordinates + self.rates

    @property
    def state_units(self) -> tuple[str, ...]:
        """Unit of each state entry (coordinates, then rates per second)."""
        return self.units + tuple(f"{u}/s" for u in self.units)

    def index(self, name: str) -> int:
        """Position of a state entry by name.

        Parameters
        ----------
        name : str
            A coordinate or rate name (``"alpha"``, ``"beta_dot"``).

        Returns
        -------
        int
            Its index in the state vector.

        Raises
        ------
        ValueError
            If the layout has no such entry.
        """
        try:
            return self.names.index(name)
        except ValueError:
            raise ValueError(f"state entry {name!r}: unknown; the state is "
                             + ", ".join(self.names)) from None


#: The taut-cable layout: 8 coordinates, 16 states.
TAUT_CABLE = StateLayout(
    coordinates=("x", "y", "z", "phi", "theta", "psi", "alpha", "beta"),
    units=("m", "m", "m", "rad", "rad", "rad", "rad", "rad"),
)

#: The winch layout: 9 coordinates (the cable length r last), 18 states.
WINCH_CABLE = StateLayout(
    coordinates=TAUT_CABLE.coordinates + ("r",),
    units=TAUT_CABLE.units + ("m",),
)
