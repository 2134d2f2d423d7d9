"""Symbolic Lagrange derivation of the quadrotor with a cable-suspended load, 8 or 9 DOF.

This is the only module of the package that imports SymPy. It builds the Lagrangian of the
system of CONVENTIONS.md (paper section 2.2.3, with the cable angles of the conventions),
applies the Euler-Lagrange equations and extracts

``M(q) qdd + V(q, qd) + G(q) = B(q) U + D(q, qd) + E(q) d``

- ``M`` (8x8): Hessian of the kinetic energy with respect to ``qd`` (kg, kg m, kg m^2);
- ``V`` (8,): everything else of ``d/dt dT/dqd - dT/dq`` (Coriolis and centripetal terms);
- ``G`` (8,): gradient of the potential energy;
- ``B`` (8x4): the input matrix, from the virtual work of the thrust ``R e3 U1`` acting on
  the quadrotor's position and of the body torque ``[U2, U3, U4]`` acting on its rotation;
- ``D`` (8,): the generalized aerodynamic friction force, from the virtual work of
  ``-k_l p_dot`` (world frame) and ``-k_r omega`` (body frame);
- ``E`` (8x9): the generalized force of the external-input row ``d`` (wind velocity, force
  on the quadrotor, force on the load; :mod:`slungload.environment`), from the virtual
  work of ``k_l w + F_q`` at the quadrotor and ``F_L`` at the load.

With ``winch=True`` the cable length r is the ninth coordinate (the paper's eqs. 9 and 13
to 17): ``q = [x, y, z, phi, theta, psi, alpha, beta, r]``, and the winch's pull on the
cable, ``T_w`` (N, the cable's tension), is one more input, whose generalized force is
``C T_w`` (``C``, 9 x 1: the virtual work ``-T_w dr``, the cable pulling the load towards
the quadrotor and the quadrotor towards the load).

It then writes the numba source ``slungload/models/_lagrange_generated.py`` (8 DOF) and
``slungload/models/_lagrange_winch_generated.py`` (9 DOF) that ship with the package, so
that using the models never needs SymPy. Regenerate them with::

    python -m slungload.models.lagrange_derivation [--winch] [--out PATH]
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

__all__ = ["Derivation", "derive", "generate_source", "main", "DEFAULT_OUT",
           "DEFAULT_OUT_WINCH", "COMMAND"]

#: Where the generated modules live in the package (8 DOF, and 9 DOF with the winch).
DEFAULT_OUT = Path(__file__).with_name("_lagrange_generated.py")
DEFAULT_OUT_WINCH = Path(__file__).with_name("_lagrange_winch_generated.py")
#: The command that regenerates it (quoted in the generated file's header).
COMMAND = "python -m slungload.models.lagrange_derivation"

# Python names of the generalized coordinates and of their rates, in the order of q.
_Q_NAMES = ("x", "y", "z", "phi", "theta", "psi", "alpha", "beta")
_QD_NAMES = tuple(f"{n}d" for n in _Q_NAMES)
# Parameter symbols -> the index constant of slungload.params that locates them in p.
_PARAM_INDEX = {
    "m": "I_M",
    "m_load": "I_ML",
    "r": "I_R",
    "Jx": "I_JX",
    "Jy": "I_JY",
    "Jz": "I_JZ",
    "g": "I_G",
    "k_l": "I_KL",
    "k_r": "I_KR",
}


@dataclass(frozen=True)
class Derivation:
    """The symbolic model; every matrix is a ``sympy.Matrix``.

    ``M(q) qdd + V(q, qd) + G(q) = B(q) U + D(q, qd) + E(q) d``; the rows of V, G, D are
    generalized forces (N for the positions, N m for the angles).

    Parameters
    ----------
    q, qd : tuple of Symbol
        Generalized coordinates ``[x, y, z, phi, theta, psi, alpha, beta]`` (m, rad) and
        their rates (m/s, rad/s).
    U : tuple of Symbol
        Inputs: thrust (N) and body torques (N m).
    params : dict of str to Symbol
        Parameter symbols keyed by their Python names (``m, m_load, r, Jx, Jy, Jz, g, k_l,
        k_r``).
    T, Vpot : Expr
        Kinetic and potential energy (J).
    M : Matrix, shape (8, 8)
        Mass matrix (kg, kg m, kg m^2).
    V : Matrix, shape (8, 1)
        Velocity (Coriolis and centripetal) terms.
    G : Matrix, shape (8, 1)
        Gravity terms.
    B : Matrix, shape (8, 4)
        Input matrix.
    D : Matrix, shape (8, 1)
        Friction generalized force.
    E : Matrix, shape (8, 9)
        External-input matrix: the generalized force of the external-input row ``d`` (wind
        velocity, force on the quadrotor, force on the load; :mod:`slungload.environment`)
        is ``E(q) d``.
    C : Matrix, shape (9, 1) or None
        With the winch: the generalized force of the cable's tension ``T_w`` is ``C T_w``.
    winch : bool
        Whether r is a coordinate (9 DOF) or a parameter (8 DOF); the matrices above then
        have 9 rows.
    """

    q: tuple
    qd: tuple
    U: tuple
    params: dict
    T: sp.Expr
    Vpot: sp.Expr
    M: sp.Matrix
    V: sp.Matrix
    G: sp.Matrix
    B: sp.Matrix
    D: sp.Matrix
    E: sp.Matrix
    C: sp.Matrix | None = None
    winch: bool = False

    @property
    def q_names(self) -> tuple[str, ...]:
        """Python names of the coordinates, in order."""
        return _Q_NAMES + (("r",) if self.winch else ())

    @property
    def param_index(self) -> dict[str, str]:
        """Parameter symbols read from ``p``, by name -> index constant."""
        return {k: v for k, v in _PARAM_INDEX.items() if not (self.winch and k == "r")}


def _rot_x(a: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rot_y(a: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rot_z(a: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def derive(trigsimp_mass: bool = True, winch: bool = False) -> Derivation:
    """Derive the equations of motion symbolically.

    Parameters
    ----------
    trigsimp_mass : bool, optional
        Apply ``trigsimp`` to each entry of the mass matrix (cheap: the entries are short).
    winch : bool, optional
        Make the cable length r the ninth coordinate, with the winch's pull ``T_w`` as an
        input (default False: r is the parameter ``cable_length``, 8 DOF).

    Returns
    -------
    Derivation
        Symbols, energies and the matrices ``M, V, G, B, D, E`` (and ``C``).
    """
    names = _Q_NAMES + (("r",) if winch else ())
    q = sp.symbols(names, real=True)
    qd = sp.symbols(tuple(f"{n}d" for n in names), real=True)
    U = sp.symbols("U1 U2 U3 U4", real=True)
    par = {name: sp.Symbol(name, positive=True) for name in _PARAM_INDEX}
    if winch:  # the length is a coordinate, not a parameter
        par["r"] = q[8]
    m, m_load, r, g = par["m"], par["m_load"], par["r"], par["g"]
    k_l, k_r = par["k_l"], par["k_r"]
    J = sp.diag(par["Jx"], par["Jy"], par["Jz"])

    x, y, z, phi, theta, psi, alpha, beta = q[:8]
    qv = sp.Matrix(q)
    qdv = sp.Matrix(qd)
    e3 = sp.Matrix([0, 0, 1])

    # Kinematics.
    p = sp.Matrix([x, y, z])
    R = _rot_z(psi) * _rot_y(theta) * _rot_x(phi)                # body -> world
    W = sp.Matrix([
        [1, 0, -sp.sin(theta)],
        [0, sp.cos(phi), sp.sin(phi) * sp.cos(theta)],
        [0, -sp.sin(phi), sp.cos(phi) * sp.cos(theta)],
    ])
    eta_d = sp.Matrix(qd[3:6])
    omega = W * eta_d                                              # body angular velocity
    n = _rot_y(beta) * _rot_x(alpha) * e3                          # load -> quadrotor
    p_load = p - r * n

    p_d = p.jacobian(qv) * qdv
    p_load_d = p_load.jacobian(qv) * qdv

    # Energies.
    # |p_load_d|^2 holds sin^2 + cos^2 pairs of the cable angles; trigsimp of this short
    # term removes them (cheap), so that no cancelling terms reach the generated code.
    load_speed_sq = sp.trigsimp(sp.expand(p_load_d.dot(p_load_d)))
    T = sp.expand((m * p_d.dot(p_d) + m_load * load_speed_sq
                   + (omega.T * J * omega)[0, 0]) / 2)
    Vpot = m * g * z + m_load * g * p_load[2]

    # Euler-Lagrange: d/dt dT/dqd - dT/dq = M qdd + V, with
    # d/dt dT/dqd = (d dT/dqd / dq) qd + (d dT/dqd / dqd) qdd.
    dT_dqd = sp.Matrix([T.diff(v) for v in qd])
    M = dT_dqd.jacobian(qdv)
    if trigsimp_mass:
        M = M.applyfunc(sp.trigsimp)
    V = dT_dqd.jacobian(qv) * qdv - sp.Matrix([T.diff(v) for v in q])
    V = V.applyfunc(sp.expand)
    G = sp.Matrix([Vpot.diff(v) for v in q])

    # Generalized forces by virtual work: a force F at the quadrotor's centre and a body
    # torque tau give Q = (dp_dot/dqd)^T F + (domega/dqd)^T tau.
    F = R * e3 * U[0] - k_l * p_d
    tau = sp.Matrix(U[1:4]) - k_r * omega
    Q = p_d.jacobian(qdv).T * F + omega.jacobian(qdv).T * tau
    Q = Q.applyfunc(sp.expand)
    B = Q.jacobian(sp.Matrix(U))
    D = Q.subs({u: 0 for u in U}).applyfunc(sp.trigsimp)   # short entries: cheap

    # The external-input row d = [w, F_q, F_L] (world frame): the quadrotor's drag acts on
    # its airspeed, -k_l (p_dot - w), so the wind adds k_l w at the quadrotor; F_q acts at
    # the quadrotor, F_L at the load. Q_ext = (dp_dot/dqd)^T (k_l w + F_q)
    # + (dp_load_dot/dqd)^T F_L is linear in d: Q_ext = E(q) d.
    w = sp.Matrix(sp.symbols("w_x w_y w_z", real=True))
    F_q = sp.Matrix(sp.symbols("Fq_x Fq_y Fq_z", real=True))
    F_L = sp.Matrix(sp.symbols("FL_x FL_y FL_z", real=True))
    Q_ext = p_d.jacobian(qdv).T * (k_l * w + F_q) + p_load_d.jacobian(qdv).T * F_L
    E = Q_ext.jacobian(sp.Matrix([*w, *F_q, *F_L])).applyfunc(sp.trigsimp)

    C = None
    if winch:  # the tension's virtual work: -T_w n . dp_load + T_w n . dp = -T_w dr
        T_w = sp.Symbol("T_w", real=True)
        Q_w = (p_d.jacobian(qdv).T * (-T_w * n) + p_load_d.jacobian(qdv).T * (T_w * n))
        C = Q_w.diff(T_w).applyfunc(sp.trigsimp)
    return Derivation(q=tuple(q), qd=tuple(qd), U=tuple(U), params=par, T=T, Vpot=Vpot,
                      M=M, V=V, G=G, B=B, D=D, E=E, C=C, winch=winch)


# ---------------------------------------------------------------------------- code generation
class _Printer(PythonCodePrinter):
    """Python printer that writes ``math.`` calls and small integer powers as products."""

    def __init__(self) -> None:
        super().__init__({"fully_qualified_modules": True})

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.as_base_exp()
        if exp.is_Integer and 2 <= int(exp) <= 4:
            b = self.parenthesize(base, sp.printing.precedence.PRECEDENCE["Mul"], strict=False)
            return "*".join([b] * int(exp))
        return super()._print_Pow(expr, rational=rational)


def _function_source(name: str, args: str, doc: str, value, kind: str,
                     symmetric: bool = False, q_names: tuple[str, ...] = _Q_NAMES,
                     param_index: dict[str, str] | None = None) -> tuple[str, set]:
    """Source of one numba function returning ``value``.

    ``kind`` is ``"matrix"`` (a 2-D array), ``"vector"`` (a column Matrix returned as a 1-D
    array) or ``"scalar"`` (an expression returned as a float). With ``symmetric``, entries
    below the diagonal that are symbolically equal to their mirror are copied, not computed.
    ``q_names`` are the coordinates' Python names (their rates add ``d``) and
    ``param_index`` the parameters read from ``p`` (default all of :data:`_PARAM_INDEX`).
    Returns the source and the set of parameter index constants it reads.
    """
    param_index = _PARAM_INDEX if param_index is None else param_index
    printer = _Printer()
    entries = []        # (index tuple or None, expr)
    mirrors = []        # ((i, j), (j, i)) lower-triangle copies
    if kind == "scalar":
        entries.append((None, value))
    else:
        rows, cols = value.shape
        for i in range(rows):
            for j in range(cols):
                e = value[i, j]
                if e == 0:
                    continue
                if symmetric and j < i and sp.expand(e - value[j, i]) == 0:
                    mirrors.append(((i, j), (j, i)))
                    continue
                entries.append(((i,) if kind == "vector" else (i, j), e))

    temps, reduced = sp.cse([e for _, e in entries], symbols=sp.numbered_symbols("t"))

    used = set()
    for e in [*(v for _, v in temps), *reduced]:
        used |= {sym.name for sym in e.free_symbols}
    lines = [f"def {name}({args}):", f'    """{doc}"""']
    params_used = set()
    for pname, const in param_index.items():
        if pname in used:
            lines.append(f"    {pname} = p[{const}]")
            params_used.add(const)
    qd_names = tuple(f"{n}d" for n in q_names)
    for array, names in (("q", q_names), ("qd", qd_names)):
        for i, nm in enumerate(names):
            if nm in used:
                lines.append(f"    {nm} = {array}[{i}]")
    for sym, val in temps:
        lines.append(f"    {sym} = {printer.doprint(val)}")
    if kind == "scalar":
        lines.append(f"    return {printer.doprint(reduced[0])}")
        return "\n".join(lines) + "\n", params_used
    var = "out"
    shape = f"{value.shape[0]}" if kind == "vector" else f"({value.shape[0]}, {value.shape[1]})"
    lines.append(f"    {var} = np.zeros({shape})")
    for (idx, _), e in zip(entries, reduced, strict=True):
        lines.append(f"    {var}[{', '.join(map(str, idx))}] = {printer.doprint(e)}")
    for (i, j), (a, b) in mirrors:
        lines.append(f"    {var}[{i}, {j}] = {var}[{a}, {b}]")
    lines.append(f"    return {var}")
    return "\n".join(lines) + "\n", params_used


def generate_source(derivation: Derivation | None = None) -> str:
    """Python source of ``_lagrange_generated.py``.

    Parameters
    ----------
    derivation : Derivation, optional
        The result of :func:`derive` (derived afresh if omitted).

    Returns
    -------
    str
        The module's source text.
    """
    d = derive() if derivation is None else derivation
    n = len(d.q)
    units = "N for x, y, z" + (" and r" if d.winch else "") + "; N m for the angles"
    specs = [
        ("mass_matrix", "q, p", d.M, "matrix", True,
         f"Mass matrix M(q), shape ({n}, {n}) (kg, kg m, kg m^2)."),
        ("velocity_terms", "q, qd, p", d.V, "vector", False,
         f"Velocity terms V(q, qd), shape ({n},) ({units})."),
        ("gravity_terms", "q, p", d.G, "vector", False,
         f"Gravity terms G(q) = dV_pot/dq, shape ({n},) ({units})."),
        ("input_matrix", "q, p", d.B, "matrix", False,
         f"Input matrix B(q), shape ({n}, 4): generalized force of U = [U1, U2, U3, U4]."),
        ("friction_terms", "q, qd, p", d.D, "vector", False,
         f"Generalized aerodynamic friction force D(q, qd), shape ({n},) (N or N m)."),
        ("external_input_matrix", "q, p", d.E, "matrix", False,
         f"External-input matrix E(q), shape ({n}, 9): E d is the generalized force of the "
         "row d = [wind (m/s), force on the quadrotor (N), force on the load (N)]."),
        ("kinetic_energy", "q, qd, p", d.T, "scalar", False,
         "Kinetic energy T(q, qd) (J)."),
        ("potential_energy", "q, p", d.Vpot, "scalar", False,
         "Potential energy (J), zero with both bodies at z = 0."),
    ]
    if d.winch:
        specs.append(("cable_input", "q, p", d.C, "vector", False,
                      f"Cable input C(q), shape ({n},): C T_w is the generalized force of the "
                      "winch's pull T_w (N) on the cable."))
    bodies = []
    consts = set()
    for fname, args, value, kind, sym, doc in specs:
        src, used = _function_source(fname, args, doc, value, kind, symmetric=sym,
                                     q_names=d.q_names, param_index=d.param_index)
        bodies.append('@njit(cache=True, error_model="numpy")\n' + src)
        consts |= used
    imports = ", ".join(sorted(consts))
    math_import = "import math\n\n" if any("math." in b for b in bodies) else ""
    names = ", ".join(f'"{s[0]}"' for s in specs)
    command = COMMAND + (" --winch" if d.winch else "")
    what = " and a winch" if d.winch else ""
    eq = ("M(q) qdd + V(q, qd) + G(q) = B(q) U + D(q, qd) + E(q) d + C(q) T_w" if d.winch
          else "M(q) qdd + V(q, qd) + G(q) = B(q) U + D(q, qd) + E(q) d")
    title = f"Lagrange model of the quadrotor with a swing load{what}: GENERATED CODE, DO NOT EDIT."
    header = f'''"""{title}

Generated by ``{command}`` (SymPy {sp.__version__})
from the Lagrangian in ``slungload/models/lagrange_derivation.py``; edit that module and
regenerate instead of editing this file by hand.

Equations of motion: ``{eq}`` with
``q = [{", ".join(d.q_names)}]`` and the parameter array ``p`` of
``Params.to_array()``.
"""

{math_import}import numpy as np

from slungload._jit import njit
from slungload.params import {imports}

__all__ = [{names}]
'''
    return header + "\n\n" + "\n\n".join(bodies)


def main(argv: list[str] | None = None) -> int:
    """Command line entry point: derive and write the generated module.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status (0 on success; 1 with ``--check`` when the file is out of date).
    """
    parser = argparse.ArgumentParser(
        prog=COMMAND.removeprefix("python "),
        description="Derive the Lagrange equations of the quadrotor with a swing load with "
                    "SymPy and write them as numba code.",
    )
    parser.add_argument("--winch", action="store_true",
                        help="the 9-DOF system, the cable length a coordinate (default "
                             f"out: {DEFAULT_OUT_WINCH.name})")
    parser.add_argument("--out", type=Path, default=None,
                        help=f"file to write (default: {DEFAULT_OUT})")
    parser.add_argument("--check", action="store_true",
                        help="do not write; exit 1 if the file differs from a fresh derivation")
    args = parser.parse_args(argv)
    if args.out is None:
        args.out = DEFAULT_OUT_WINCH if args.winch else DEFAULT_OUT
    t0 = time.perf_counter()
    d = derive(winch=args.winch)
    t1 = time.perf_counter()
    src = generate_source(d)
    t2 = time.perf_counter()
    if args.check:
        current = args.out.read_text() if args.out.exists() else ""
        if current != src:
            print(f"{args.out} is out of date; run {COMMAND}", file=sys.stderr)
            return 1
        print(f"{args.out} is up to date")
        return 0
    args.out.write_text(src)
    print(f"derived in {t1 - t0:.1f} s, generated in {t2 - t1:.1f} s; wrote {args.out} "
          f"({len(src)} bytes, {src.count(chr(10))} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
