"""Open-loop commands: a constant U, or a precomputed command per control period.

Both run inside the compiled loop as a compiled controller whose "gains" are the command
rows and whose memory counts the control periods, so the simulator treats them like any
other compiled controller.
"""

from __future__ import annotations

import numpy as np

from slungload._jit import njit
from slungload.control.base import CompiledKind, ReferenceSample
from slungload.validation import as_vector

__all__ = ["ConstantCommand", "OpenLoopSchedule", "schedule_update"]


@njit(cache=True, error_model="numpy", inline="always")
def schedule_update(t: float, y: np.ndarray, ref: np.ndarray, gains: np.ndarray,
                    cstate: np.ndarray, pm: np.ndarray, dt: float, U: np.ndarray) -> None:
    """The command of the current control period from a schedule (compiled).

    Parameters
    ----------
    t : float
        Time (s); unused, the period is counted in ``cstate``.
    y : ndarray, shape (16,)
        Measured state; unused (open loop).
    ref : ndarray, shape (12,)
        Packed reference sample; unused.
    gains : ndarray, shape (4 N,)
        The schedule's N rows ``[U1 (N), U2, U3, U4 (N m)]``, flattened; the last row is
        held after the end.
    cstate : ndarray, shape (1,)
        The number of periods already commanded; incremented.
    pm : ndarray
        Unused.
    dt : float
        Control period (s); unused.
    U : ndarray, shape (4,)
        Output command.
    """
    n_rows = gains.shape[0] // 4
    k = min(int(cstate[0]), n_rows - 1)
    for i in range(4):
        U[i] = gains[4 * k + i]
    cstate[0] += 1.0


class OpenLoopSchedule(CompiledKind):
    """A precomputed command per control period (open loop), e.g. from inverse dynamics.

    Parameters
    ----------
    U : array_like, shape (N, 4)
        Command for control periods 0..N-1 (N, N m); the last row is held after the end.
    """

    name = "open_loop"
    state_size = 1  # periods commanded so far
    step = staticmethod(schedule_update)

    def __init__(self, U: np.ndarray) -> None:
        U = np.asarray(U, dtype=float)
        if U.ndim != 2 or U.shape[1] != 4 or U.shape[0] < 1:
            raise ValueError(f"U: expected shape (N, 4) with N >= 1, got {U.shape}")
        if not np.all(np.isfinite(U)):
            raise ValueError("U: contains NaN or inf")
        self.U = U
        self._gains = np.ascontiguousarray(U.ravel())
        self._state = np.zeros(1)
        self._pm = np.zeros(1)

    def schedule(self, n_steps: int) -> np.ndarray:
        """The command for each of ``n_steps`` control periods.

        Parameters
        ----------
        n_steps : int
            Number of control periods.

        Returns
        -------
        ndarray, shape (n_steps, 4)
            Thrust (N) and torques (N m) per period.
        """
        rows = self._gains.reshape(-1, 4)
        idx = np.minimum(np.arange(n_steps), rows.shape[0] - 1)
        return rows[idx]


class ConstantCommand(OpenLoopSchedule):
    """A constant command U (open loop).

    Parameters
    ----------
    U : array_like, shape (4,)
        Thrust (N) and body torques (N m).
    """

    name = "constant"

    def __init__(self, U: np.ndarray) -> None:
        U = as_vector("U", U, 4)
        super().__init__(U[None, :])
        self.U = U  # the command, shape (4,)

    def update(self, t: float, state: np.ndarray, ref: ReferenceSample) -> np.ndarray:
        """The constant command.

        Parameters
        ----------
        t : float
            Time (s).
        state : ndarray, shape (16,)
            Measured state; unused.
        ref : ReferenceSample
            The reference; unused.

        Returns
        -------
        ndarray, shape (4,)
            ``U`` (N, N m).
        """
        return self.U.copy()
