"""Symbolic proof that ``dM/dt - 2C`` is skew-symmetric, in full coordinates
and after the reduction to the active joints.

The paper's Lyapunov argument (eqs. 27-28) needs ``s^T (dM/dt - 2C) s = 0``.
Two identities establish it for this robot, and SymPy checks each by
expanding to the zero matrix (no trigonometric simplification is needed:
both sides are built by the chain rule from the same partial derivatives):

1. ``K_q + K_q^T = 0`` with ``K_q = dM_q/dt - 2 C_q`` and ``C_q`` the
   Christoffel matrix of :mod:`ansmc.derive.symbolic`.
2. For an *arbitrary* time-varying ``S(t)`` of shape (9, 3), with
   ``M = S^T M_q S`` and ``C = S^T (M_q dS + C_q S)``:
   ``dM/dt - 2C = S^T K_q S + (dS^T M_q S - S^T M_q dS)``.
   Both terms on the right are skew (the first by identity 1, the second as
   ``N - N^T``), so the reduced ``dM/dt - 2C`` is skew for the robot's own
   ``S`` (which satisfies ``Phi_q S = 0``) in particular.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.polys.domains import QQ
from sympy.polys.rings import ring

from ansmc.derive.symbolic import SymbolicModel, derive, t

__all__ = ["SkewCertificate", "prove_skew_symmetry"]


@dataclass(frozen=True)
class SkewCertificate:
    """What SymPy proved, with the expressions to show.

    Attributes
    ----------
    K_q : sympy.Matrix, (9, 9)
        ``dM_q/dt - 2 C_q``.
    full_symmetric_part_is_zero : bool
        Identity 1: ``K_q + K_q^T`` expands to the zero matrix.
    reduction_identity_holds : bool
        Identity 2 expands to the zero matrix for a generic ``S(t)``.
    reduced_symmetric_part_is_zero : bool
        ``(dM/dt - 2C) + (dM/dt - 2C)^T`` expands to zero for a generic ``S(t)``.

    Examples
    --------
    >>> import sympy as sp
    >>> from ansmc.derive import SkewCertificate
    >>> SkewCertificate(sp.zeros(9, 9), True, True, True).holds
    True
    """

    K_q: sp.Matrix
    full_symmetric_part_is_zero: bool
    reduction_identity_holds: bool
    reduced_symmetric_part_is_zero: bool

    @property
    def holds(self) -> bool:
        """Whether all three identities hold: the proof is complete.

        Examples
        --------
        >>> import sympy as sp
        >>> from ansmc.derive import SkewCertificate
        >>> SkewCertificate(sp.zeros(9, 9), True, False, True).holds     # identity 2 not shown
        False
        """
        return (self.full_symmetric_part_is_zero and self.reduction_identity_holds
                and self.reduced_symmetric_part_is_zero)


def _is_zero(matrix: sp.Matrix) -> bool:
    """Whether every entry expands to zero as a polynomial with rational coefficients in the
    symbols, functions of t, their derivatives, sines and cosines that occur in it, each taken
    as an independent variable (as ``sp.expand`` takes them: no trigonometric identity is used).

    The expansion is done in SymPy's sparse polynomial ring (``sympy.polys.rings``): the same
    monomials as ``sp.expand(entry) == 0`` collects, in a quarter of its time.
    """
    variables = set().union(*(entry.atoms(sp.Symbol, AppliedUndef, sp.Derivative, sp.sin, sp.cos)
                              for entry in matrix))
    polynomials, *_ = ring(sorted(variables, key=sp.default_sort_key), QQ)
    return all(polynomials.from_expr(entry).is_zero for entry in matrix)


def prove_skew_symmetry(model: SymbolicModel | None = None) -> SkewCertificate:
    """Run both symbolic identities on ``model`` (default: the derived one, proved once per process).

    About 1 s after :func:`~ansmc.derive.derive` (cached per process).

    Examples
    --------
    >>> from ansmc.derive import prove_skew_symmetry
    >>> certificate = prove_skew_symmetry()
    >>> certificate.holds, certificate.K_q.shape
    (True, (9, 9))
    """
    return _prove_derived() if model is None else _prove(model)


@lru_cache(maxsize=1)
def _prove_derived() -> SkewCertificate:
    return _prove(derive())


def _prove(model: SymbolicModel) -> SkewCertificate:
    M_q, C_q = model.M_q, model.C_q
    K_q = (M_q.diff(t) - 2 * C_q).applyfunc(sp.expand)
    full_ok = _is_zero(K_q + K_q.T)

    # A generic S(t): every entry an undefined function of time.
    S = sp.Matrix(9, 3, lambda r, s: sp.Function(f"S_{r}{s}", real=True)(t))
    dS = S.diff(t)
    M = S.T * M_q * S
    C = S.T * (M_q * dS + C_q * S)
    K = M.diff(t) - 2 * C
    identity_ok = _is_zero(K - (S.T * K_q * S + (dS.T * M_q * S - S.T * M_q * dS)))
    reduced_ok = _is_zero(K + K.T)
    return SkewCertificate(K_q, full_ok, identity_ok, reduced_ok)
