"""Physical parameters of the quadrotor with a swing load, presets and validation.

The paper's Table 2 gives masses, arm length, cable length, inertia, the rotor coefficients
C_T and C_Q and the friction factors. It is silent on the air density and the propeller
radius, which eq. 1 needs; the values chosen here (and why) are documented on
:meth:`Params.sadr2014` and in ``docs/paper.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np

from slungload import validation as check

__all__ = ["Params", "ParamError", "P_INDEX", "N_PARAM_ARRAY", "require_params", "RANGES"]

#: Standard gravity (m/s^2), the default of ``Params.g``.
G_STANDARD = 9.80665

# Layout of the flat float64 array that compiled code reads (``Params.to_array``).
# Module-level integers, so that numba treats them as compile-time constants.
(I_M, I_ML, I_ARM, I_R, I_JX, I_JY, I_JZ, I_G, I_KL, I_KR, I_KT, I_KQ, I_WMIN, I_WMAX,
 I_CDL, I_KL2) = range(16)
P_INDEX = {
    "m": I_M, "m_load": I_ML, "arm_length": I_ARM, "cable_length": I_R,
    "Jx": I_JX, "Jy": I_JY, "Jz": I_JZ, "g": I_G, "k_l": I_KL, "k_r": I_KR,
    "k_T": I_KT, "k_Q": I_KQ, "w_min": I_WMIN, "w_max": I_WMAX, "load_drag": I_CDL,
    "k_l2": I_KL2,
}
N_PARAM_ARRAY = len(P_INDEX)


class ParamError(ValueError):
    """A parameter is out of its allowed range; the message names it and what is allowed."""


#: Unit of each scalar field, for messages and documentation.
UNITS = {
    "m": "kg", "m_load": "kg", "arm_length": "m", "cable_length": "m", "g": "m/s^2",
    "k_l": "N s/m", "k_l2": "N s^2/m^2", "k_r": "N m s/rad", "C_T": "", "C_Q": "", "rho": "kg/m^3",
    "prop_radius": "m", "rotor_speed_min": "rad/s", "rotor_speed_max": "rad/s",
    "load_drag_coefficient": "", "load_diameter": "m",
}

#: Scalar fields that must be > 0, and those that must be >= 0 (the scenario schema reads
#: these too).
POSITIVE = ("m", "m_load", "arm_length", "cable_length", "g", "C_T", "C_Q", "rho",
            "prop_radius", "rotor_speed_max")
NONNEGATIVE = ("k_l", "k_l2", "k_r", "rotor_speed_min", "load_drag_coefficient")
POSITIVE = (*POSITIVE, "load_diameter")
#: The range of each scalar field and of the principal moments of inertia (closed
#: intervals, the field's unit): far beyond any multirotor, from a 1 mg insect-scale
#: vehicle to a 10 t lifter, but no wider, so that every derived number (rotor constants,
#: frequencies, the linearisation) stays a meaningful float.
RANGES = {
    "m": (1e-6, 1e4), "m_load": (1e-6, 1e4), "arm_length": (1e-4, 100.0),
    "cable_length": (1e-4, 1e4), "g": (1e-3, 1e3), "k_l": (0.0, 1e6), "k_l2": (0.0, 1e6),
    "k_r": (0.0, 1e6),
    "C_T": (1e-9, 100.0), "C_Q": (1e-9, 100.0), "rho": (1e-6, 1e4),
    "prop_radius": (1e-4, 100.0), "rotor_speed_min": (0.0, 1e6),
    "rotor_speed_max": (1e-3, 1e6), "inertia": (1e-12, 1e6),
    "load_drag_coefficient": (0.0, 10.0), "load_diameter": (1e-4, 100.0),
}


@dataclass(frozen=True)
class Params:
    """Parameters of the quadrotor-and-load system, SI units throughout.

    Parameters
    ----------
    m : float
        Quadrotor mass (kg).
    m_load : float
        Load mass (kg); the load is a point mass.
    arm_length : float
        Distance from the quadrotor's centre of mass to each rotor axis (m); the moment arm
        of eq. 7.
    cable_length : float
        Cable length r (m); massless and inextensible, attached at the centre of mass.
    inertia : array_like, shape (3,)
        Principal moments of inertia Jx, Jy, Jz of the quadrotor in its body frame (kg m^2).
    g : float
        Gravitational acceleration (m/s^2).
    k_l : float
        Linear aerodynamic friction factor (N s/m): force ``-k_l v`` on the quadrotor
        (``v`` its velocity relative to the wind).
    k_l2 : float
        Quadratic aerodynamic drag factor of the quadrotor (N s^2/m^2): force
        ``-k_l2 |v| v`` beside the linear one (``v`` relative to the wind). Default 0,
        the paper's linear friction alone; 1/2 rho C_d A of the airframe when it is wanted.
    k_r : float
        Rotational aerodynamic friction factor (N m s/rad): torque ``-k_r omega``.
    C_T, C_Q : float
        Rotor thrust and moment factors of eq. 1 (dimensionless).
    rho : float
        Air density (kg/m^3).
    prop_radius : float
        Propeller radius R (m).
    rotor_speed_min, rotor_speed_max : float
        Rotor speed limits (rad/s) applied at the actuator, ``0 <= min < max``.
    load_drag_coefficient : float
        Drag coefficient C_d of the load, a sphere (dimensionless): the air pushes it
        with ``-1/2 rho C_d A |v_rel| v_rel``, ``A = pi (d / 2)^2``, ``v_rel`` its velocity
        relative to the wind. Default 0: the paper's assumption (viii), no drag on the
        load (a smooth sphere has C_d of about 0.47).
    load_diameter : float
        The load's diameter d (m), for its frontal area; default 0.1.
    """

    m: float
    m_load: float
    arm_length: float
    cable_length: float
    inertia: tuple[float, float, float]
    g: float = G_STANDARD
    k_l: float = 1e-14
    k_l2: float = 0.0
    k_r: float = 1e-14
    C_T: float = 0.07428
    C_Q: float = 0.10724
    rho: float = 1.225
    prop_radius: float = 0.1
    rotor_speed_min: float = 0.0
    rotor_speed_max: float = 1200.0
    load_drag_coefficient: float = 0.0
    load_diameter: float = 0.1

    def __post_init__(self) -> None:
        for name in (*POSITIVE, *NONNEGATIVE):
            low, high = RANGES[name]
            object.__setattr__(self, name, check.in_range(
                name, getattr(self, name), low, high, UNITS[name], error=ParamError))
        if self.rotor_speed_min >= self.rotor_speed_max:
            raise ParamError(
                f"rotor_speed_min = {self.rotor_speed_min!r}: must be < rotor_speed_max "
                f"= {self.rotor_speed_max!r}"
            )
        inertia = check.array("inertia", self.inertia, (3,),
                              "three numbers [Jx, Jy, Jz] (kg m^2)", error=ParamError)
        for i, axis in enumerate("xyz"):
            check.in_range(f"inertia[{i}] (J{axis})", inertia[i], *RANGES["inertia"], "kg m^2",
                           error=ParamError)
        jx, jy, jz = (float(v) for v in inertia)
        # A rigid body's principal moments obey the triangle inequality.
        if jx + jy < jz or jy + jz < jx or jz + jx < jy:
            raise ParamError(
                f"inertia = {[jx, jy, jz]!r}: principal moments must satisfy the triangle "
                "inequality (each at most the sum of the other two)"
            )
        object.__setattr__(self, "inertia", (jx, jy, jz))
        self._check_derived()

    def _check_derived(self) -> None:
        """The rotors can lift the weight (the ranges keep every product finite)."""
        k_T, w = self.k_T, self.rotor_speed_max
        hover = (self.m + self.m_load) * self.g
        if 4.0 * k_T * w * w <= hover:
            raise ParamError(
                f"rotor_speed_max = {self.rotor_speed_max!r}: the four rotors lift at most "
                f"4 k_T w_max^2 = {4.0 * k_T * w * w:.4g} N, not the weight (m + m_load) g = "
                f"{hover:.4g} N; lighten m ({self.m!r} kg) or m_load ({self.m_load!r} kg), "
                f"or raise rotor_speed_max above {math.sqrt(hover / (4.0 * k_T)):.4g} rad/s"
            )

    # ------------------------------------------------------------------ presets
    @classmethod
    def sadr2014(cls, **overrides: float) -> Params:
        """The paper's Table 2 plus the documented assumptions it omits.

        From Table 2: m = 0.65 kg, m_load = 0.3 kg, l = 0.232 m (taken as the arm length,
        centre to rotor, because eq. 7's U2 = l (T4 - T2) uses it as a moment arm),
        r = 1 m, J = (7.5e-3, 7.5e-3, 1.3e-2) kg m^2, C_T = 0.07428, C_Q = 0.10724,
        K_r = K_t = 1e-14.

        Assumed (the paper is silent): rho = 1.225 kg/m^3 (ISA sea level), R = 0.1 m
        (an 8-inch propeller, which fits the 0.328 m spacing of adjacent rotors and gives a
        hover rotor speed of about 795 rad/s, 7600 rpm), rotor speed limits 0 to 1200 rad/s
        (thrust-to-weight ratio about 2.3), g = 9.80665 m/s^2.

        Parameters
        ----------
        **overrides
            Any field of :class:`Params` to replace, e.g. ``cable_length=1.2``.

        Returns
        -------
        Params
            The validated parameter set.
        """
        base = dict(
            m=0.65,
            m_load=0.3,
            arm_length=0.232,
            cable_length=1.0,
            inertia=(7.5e-3, 7.5e-3, 1.3e-2),
            g=G_STANDARD,
            k_l=1e-14,
            k_l2=0.0,
            k_r=1e-14,
            C_T=0.07428,
            C_Q=0.10724,
            rho=1.225,
            prop_radius=0.1,
            rotor_speed_min=0.0,
            rotor_speed_max=1200.0,
            load_drag_coefficient=0.0,
            load_diameter=0.1,
        )
        allowed = {f.name for f in fields(cls) if not f.name.startswith("_")}
        for key in overrides:
            if key not in allowed:
                raise ParamError(
                    f"unknown parameter {check.show(key)}: allowed are "
                    f"{', '.join(sorted(allowed))}"
                )
        base.update(overrides)
        return cls(**base)

    def replace(self, **changes: float) -> Params:
        """Return a copy with some fields changed (validated again).

        Parameters
        ----------
        **changes
            Fields of :class:`Params` and their new values, in the units of the field,
            e.g. ``m_load=0.5``.

        Returns
        -------
        Params
            The new, validated parameter set; ``self`` is unchanged.
        """
        allowed = {f.name for f in fields(self)}
        for key in changes:
            if key not in allowed:
                raise ParamError(f"unknown parameter {check.show(key)}: allowed are "
                                 + ", ".join(sorted(allowed)))
        return replace(self, **changes)

    # ------------------------------------------------------------------ derived
    @property
    def k_T(self) -> float:
        """Thrust constant (N s^2/rad^2): ``T = k_T w^2``, ``k_T = C_T 4 rho R^4 / pi^2``."""
        return self.C_T * 4.0 * self.rho * self.prop_radius**4 / math.pi**2

    @property
    def k_Q(self) -> float:
        """Moment constant (N m s^2/rad^2): ``Q = k_Q w^2``, ``k_Q = C_Q 4 rho R^5 / pi^3``."""
        return self.C_Q * 4.0 * self.rho * self.prop_radius**5 / math.pi**3

    @property
    def load_drag(self) -> float:
        """The load's drag factor 1/2 rho C_d A (kg/m): drag ``-load_drag |v_rel| v_rel``."""
        return 0.5 * self.rho * self.load_drag_coefficient * math.pi * (
            0.5 * self.load_diameter) ** 2

    @property
    def total_mass(self) -> float:
        """m + m_load (kg)."""
        return self.m + self.m_load

    @property
    def hover_thrust(self) -> float:
        """Thrust that holds the system still with the load hanging (N)."""
        return self.total_mass * self.g

    @property
    def hover_rotor_speed(self) -> float:
        """Rotor speed at hover, all four rotors equal (rad/s)."""
        return math.sqrt(self.hover_thrust / (4.0 * self.k_T))

    @property
    def pendulum_frequency(self) -> float:
        """sqrt(g / r) (rad/s): the swing under a suspension point held still (eq. 33)."""
        return math.sqrt(self.g / self.cable_length)

    @property
    def free_swing_frequency(self) -> float:
        """sqrt(g (m + m_load) / (m r)) (rad/s): the swing under a free quadrotor."""
        return math.sqrt(self.g * self.total_mass / (self.m * self.cable_length))

    def to_array(self) -> np.ndarray:
        """Flat float64 array read by compiled code; layout in ``P_INDEX``.

        Returns
        -------
        ndarray, shape (N_PARAM_ARRAY,)
            The fields in SI units, with the derived ``k_T`` and ``k_Q`` in place of
            C_T, C_Q, rho and the propeller radius, and the load's drag factor
            ``load_drag`` (kg/m) in place of its coefficient and diameter.
        """
        a = np.empty(N_PARAM_ARRAY)
        a[P_INDEX["m"]] = self.m
        a[P_INDEX["m_load"]] = self.m_load
        a[P_INDEX["arm_length"]] = self.arm_length
        a[P_INDEX["cable_length"]] = self.cable_length
        a[P_INDEX["Jx"]], a[P_INDEX["Jy"]], a[P_INDEX["Jz"]] = self.inertia
        a[P_INDEX["g"]] = self.g
        a[P_INDEX["k_l"]] = self.k_l
        a[P_INDEX["k_r"]] = self.k_r
        a[P_INDEX["k_T"]] = self.k_T
        a[P_INDEX["k_Q"]] = self.k_Q
        a[P_INDEX["w_min"]] = self.rotor_speed_min
        a[P_INDEX["w_max"]] = self.rotor_speed_max
        a[P_INDEX["load_drag"]] = self.load_drag
        a[P_INDEX["k_l2"]] = self.k_l2
        return a

    def as_dict(self) -> dict:
        """Plain dict of the fields (for TOML/JSON export).

        Returns
        -------
        dict
            Field name to value (SI units), ``inertia`` as a list of three floats.
        """
        out = {f.name: getattr(self, f.name) for f in fields(self) if not f.name.startswith("_")}
        out["inertia"] = list(self.inertia)
        return out


def require_params(value: object, name: str = "params") -> Params:
    """Return ``value`` if it is a :class:`Params`, else raise a one-line ParamError.

    Parameters
    ----------
    value : object
        What a caller passed as parameters.
    name : str
        The argument's name, for the message.

    Returns
    -------
    Params
    """
    if not isinstance(value, Params):
        raise ParamError(f"{name}: expected a slungload.Params, got {type(value).__name__}")
    return value
