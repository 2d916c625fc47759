"""Constrained Lagrangian dynamics of the 3-RRR robot, derived with SymPy.

Read this module as the physics, top to bottom:

1. **Coordinates.** Full (dependent) coordinates of the 7 moving bodies,
   ``q = (theta_a1..3, theta_p1..3, x, y, phi)`` (9), of which 3 are free.
2. **Bodies.** Three active links (hinged at A_i), three passive links
   (hinged at B_i), the platform (centre of mass at P). Each body's centre of
   mass position and absolute angle are written as functions of q.
3. **Energy.** Kinetic energy ``T = sum 1/2 m |v|^2 + 1/2 I w^2``; the robot is
   horizontal, so there is no potential energy: ``L = T``.
4. **Constraints.** Six loop closures ``Phi(q) = 0``: the tip of leg i is
   the platform vertex C_i (x and y for each leg).
5. **Equations of motion.** Lagrange's equations with multipliers,
   ``M_q qdd + C_q qd = Q + Phi_q^T lambda``, ``M_q = d2T/dqd2``, ``C_q`` the
   Christoffel form of ``M_q``, ``Q = (tau_a, 0, ...)``.
6. **Reduction.** ``qd = S(q) dtheta_a`` with ``Phi_q S = 0``; premultiplying by
   ``S^T`` removes the multipliers:
   ``M = S^T M_q S``, ``C = S^T (M_q dS + C_q S)``, ``M ddtheta_a + C dtheta_a = tau_a``.

The parameters (lengths, masses, inertias, base and vertex positions) stay
symbols, so one derivation serves every geometry; :func:`parameter_values`
maps a :class:`~ansmc.geometry.Geometry` onto them. Numeric evaluation lives
in :mod:`ansmc.derive.numeric`; proofs of skew-symmetry in :mod:`ansmc.derive.skew`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from ansmc.derive.memo import Memo, shipped
from ansmc.geometry import Geometry

__all__ = ["Body", "SymbolicModel", "derive", "derive_with", "parameter_values"]

t = sp.Symbol("t", real=True)


@dataclass(frozen=True)
class Body:
    """A planar rigid body: its centre of mass position and absolute angle as functions of q(t).

    Examples
    --------
    A point mass on a rod of length l at angle q(t), plus its rotary inertia:

    >>> import sympy as sp
    >>> from ansmc.derive import Body
    >>> from ansmc.derive.symbolic import t
    >>> q, m, I, l = sp.Function("q")(t), *sp.symbols("m I l", positive=True)
    >>> body = Body("rod", m, I, sp.Matrix([l * sp.cos(q), l * sp.sin(q)]), q)
    >>> body.name, sp.simplify(body.kinetic_energy() - (m * l**2 + I) * q.diff(t)**2 / 2)
    ('rod', 0)
    """

    name: str
    mass: sp.Symbol
    inertia: sp.Symbol
    com: sp.Matrix        # (2, 1) position of the centre of mass, m
    angle: sp.Expr        # absolute angle, rad

    def kinetic_energy(self) -> sp.Expr:
        """``1/2 m |d com/dt|^2 + 1/2 I (d angle/dt)^2``, J.

        Examples
        --------
        A body translating at unit speed along x and spinning at 2 rad/s:

        >>> import sympy as sp
        >>> from ansmc.derive import Body
        >>> from ansmc.derive.symbolic import t
        >>> Body("puck", sp.Integer(2), sp.Integer(3), sp.Matrix([t, 0]), 2 * t).kinetic_energy()
        7
        """
        v = self.com.diff(t)
        return sp.Rational(1, 2) * self.mass * (v.T * v)[0] + sp.Rational(1, 2) * self.inertia * self.angle.diff(t) ** 2


@dataclass(frozen=True)
class SymbolicModel:
    """The derived full-coordinate model.

    Attributes
    ----------
    q, dq : sympy.Matrix, (9, 1)
        Coordinates as functions of t and their time derivatives.
    params : dict[str, sympy.Symbol]
        Geometry parameters (see :func:`parameter_values`).
    bodies : tuple of Body
        The 7 bodies.
    T : sympy.Expr
        Kinetic energy.
    Phi : sympy.Matrix, (6, 1)
        Loop-closure constraints, m.
    M_q : sympy.Matrix, (9, 9)
        Mass matrix in full coordinates.
    C_q : sympy.Matrix, (9, 9)
        Christoffel Coriolis matrix in full coordinates.
    Phi_q, dPhi_q : sympy.Matrix, (6, 9)
        Constraint Jacobian and its time derivative.

    Examples
    --------
    The model :func:`derive` returns (derived once per process, about 2.5 s):

    >>> from ansmc.derive import derive
    >>> model = derive()
    >>> model.q.shape, model.M_q.shape, model.Phi.shape, len(model.bodies)
    ((9, 1), (9, 9), (6, 1), 7)
    >>> model.M_q.T == model.M_q
    True
    """

    q: sp.Matrix
    dq: sp.Matrix
    params: dict[str, sp.Symbol]
    bodies: tuple[Body, ...]
    T: sp.Expr
    Phi: sp.Matrix
    M_q: sp.Matrix
    C_q: sp.Matrix
    Phi_q: sp.Matrix
    dPhi_q: sp.Matrix


def _unit(angle: sp.Expr) -> sp.Matrix:
    return sp.Matrix([sp.cos(angle), sp.sin(angle)])


def _rotation(angle: sp.Expr) -> sp.Matrix:
    return sp.Matrix([[sp.cos(angle), -sp.sin(angle)], [sp.sin(angle), sp.cos(angle)]])


def christoffel(M: sp.Matrix, q: sp.Matrix, dq: sp.Matrix) -> sp.Matrix:
    """Coriolis matrix from Christoffel symbols of the first kind.

    ``C_kj = sum_i 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) dq_i``; with it
    ``dM/dt - 2C`` is skew-symmetric (see :mod:`ansmc.derive.skew`).
    """
    n = M.shape[0]
    dM = [M.diff(q[i]) for i in range(n)]
    C = sp.zeros(n, n)
    for k in range(n):
        for j in range(n):
            C[k, j] = sum(sp.Rational(1, 2) * (dM[i][k, j] + dM[j][k, i] - dM[k][i, j]) * dq[i]
                          for i in range(n))
    return C


@lru_cache(maxsize=2)
def derive(stored: bool = True) -> SymbolicModel:
    """Derive the model (symbolic in every geometry parameter; cached for the process).

    Parameters
    ----------
    stored : bool
        Take SymPy's simplifications of ``M_q`` and ``C_q`` from the results shipped with
        ansmc (:mod:`ansmc.derive.memo`, looked up by their input: about 0.6 s in all); False:
        run ``sp.simplify`` on every entry (about 3 s), which is how those results were made.

    Examples
    --------
    The platform's kinetic energy is one term of ``T``; ``M_q`` is its Hessian in the rates:

    >>> import sympy as sp
    >>> from ansmc.derive import derive
    >>> model = derive()
    >>> [body.name for body in model.bodies][-1], sorted(model.params)[:4]
    ('platform', ['I_P', 'I_a1', 'I_a2', 'I_a3'])
    >>> model.M_q[6, 6], model.M_q[8, 8], model.M_q[6, 8]     # x, phi rows of the platform
    (m_P, I_P, 0)
    """
    return derive_with(shipped() if stored else Memo({}))


def derive_with(memo: Memo) -> SymbolicModel:
    """:func:`derive` with the simplifications of ``memo`` (:class:`~ansmc.derive.memo.Memo`).

    Examples
    --------
    An empty memo runs every ``sp.simplify`` (about 2 s) and records what it gave, which is
    what ``memo.json`` holds (``ansmc derive --write-memo`` writes it):

    >>> from ansmc.derive.memo import Memo, shipped
    >>> from ansmc.derive.symbolic import derive_with
    >>> recording = Memo({})
    >>> model = derive_with(recording)
    >>> recording.made == shipped().results
    True
    """
    # 1. Coordinates
    theta_a = [sp.Function(f"theta_a{i + 1}", real=True)(t) for i in range(3)]
    theta_p = [sp.Function(f"theta_p{i + 1}", real=True)(t) for i in range(3)]
    x, y, phi = (sp.Function(n, real=True)(t) for n in ("x", "y", "phi"))
    q = sp.Matrix([*theta_a, *theta_p, x, y, phi])

    # Parameters
    l1, l2 = sp.symbols("l_1 l_2", positive=True)
    # Mass data per leg (a built robot's legs differ): com distances, masses, inertias about the com
    r_a, r_p = ([sp.Symbol(f"r_{k}{i + 1}", nonnegative=True) for i in range(3)] for k in ("a", "p"))
    m_a, m_p = ([sp.Symbol(f"m_{k}{i + 1}", positive=True) for i in range(3)] for k in ("a", "p"))
    I_a, I_p = ([sp.Symbol(f"I_{k}{i + 1}", positive=True) for i in range(3)] for k in ("a", "p"))
    m_P, I_P = sp.symbols("m_P I_P", positive=True)
    A = [sp.Matrix(sp.symbols(f"a_{i + 1}x a_{i + 1}y", real=True)) for i in range(3)]
    c = [sp.Matrix(sp.symbols(f"c_{i + 1}x c_{i + 1}y", real=True)) for i in range(3)]
    params = {str(s): s for s in (l1, l2, *r_a, *r_p, *m_a, *m_p, m_P, *I_a, *I_p, I_P)}
    params |= {str(s): s for v in (*A, *c) for s in v}

    # 2. Bodies
    P = sp.Matrix([x, y])
    bodies: list[Body] = []
    tips: list[sp.Matrix] = []
    for i in range(3):
        psi = theta_a[i] + theta_p[i]                     # absolute angle of the passive link
        B = A[i] + l1 * _unit(theta_a[i])
        bodies.append(Body(f"active link {i + 1}", m_a[i], I_a[i], A[i] + r_a[i] * _unit(theta_a[i]), theta_a[i]))
        bodies.append(Body(f"passive link {i + 1}", m_p[i], I_p[i], B + r_p[i] * _unit(psi), psi))
        tips.append(B + l2 * _unit(psi))
    bodies.append(Body("platform", m_P, I_P, P, phi))

    # 3. Energy (no gravity in the horizontal plane)
    T = sp.expand(sum(b.kinetic_energy() for b in bodies))

    # 4. Constraints: tip of leg i = platform vertex C_i
    Phi = sp.Matrix.vstack(*[tips[i] - (P + _rotation(phi) * c[i]) for i in range(3)])

    # 5. Lagrange: M_q = Hessian of T in the velocities; C_q from Christoffel symbols
    dq = q.diff(t)
    v = sp.Matrix(sp.symbols("v0:9"))                     # placeholders for the Hessian
    T_v = T.xreplace(dict(zip(dq, v)))                    # the rates as they stand in T: structural
    T_dv = [T_v.diff(v[r]) for r in range(9)]             # the gradient first: 9 + 81 small diffs
    M_q = sp.Matrix(9, 9, lambda r, s: memo.simplify(T_dv[r].diff(v[s])))
    C_q = christoffel(M_q, q, dq).applyfunc(memo.simplify)
    Phi_q = Phi.jacobian(q)
    dPhi_q = Phi_q.diff(t)
    return SymbolicModel(q, dq, params, tuple(bodies), T, Phi, M_q, C_q, Phi_q, dPhi_q)


def parameter_values(geom: Geometry) -> dict[str, float]:
    """Values of the symbolic parameters of :func:`derive` for a geometry (SI).

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.derive import parameter_values
    >>> values = parameter_values(ansmc.Geometry.table_i())
    >>> len(values), values["l_1"], values["m_P"]       # m, kg
    (34, 0.2, 1.1985)
    """
    values = {"l_1": geom.active_link.length, "l_2": geom.passive_link.length}
    for k, links in (("a", geom.active_links), ("p", geom.passive_links)):
        values |= {f"r_{k}{i + 1}": link.com for i, link in enumerate(links)}
        values |= {f"m_{k}{i + 1}": link.mass for i, link in enumerate(links)}
        values |= {f"I_{k}{i + 1}": link.inertia for i, link in enumerate(links)}
    values |= {"m_P": geom.platform.mass, "I_P": geom.platform.inertia}
    for i, ((ax, ay), (cx, cy)) in enumerate(zip(geom.base, geom.vertex_offsets())):
        values |= {f"a_{i + 1}x": ax, f"a_{i + 1}y": ay, f"c_{i + 1}x": cx, f"c_{i + 1}y": cy}
    return values
