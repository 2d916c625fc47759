"""The dynamics of the closed chain, derived twice, and the proof the controllers rely on.

* :func:`derive` (SymPy, :mod:`~ansmc.derive.symbolic`): the kinetic energy of the 7 bodies in
  the 9 full coordinates (conventions §2), the 6 loop closures, ``M_q`` as the Hessian of ``T``
  and ``C_q`` from Christoffel symbols; :func:`parameter_values` substitutes a geometry.
* :class:`SymPyModel` (:mod:`~ansmc.derive.numeric`): that derivation evaluated with NumPy,
  reduced to the active joints (``M = Sᵀ M_q S``) and the KKT solve with multipliers.
* :func:`prove_skew_symmetry` (:mod:`~ansmc.derive.skew`): ``K_q + K_qᵀ = 0`` and
  ``Ṁ − 2C`` a sum of two skew matrices, expanded symbolically (conventions §4).
* :func:`model_functions`, :func:`model_terms` (:mod:`~ansmc.derive.casadi_model`): the same
  model as CasADi functions, from closed-form Jacobians: what the simulation and the generated
  C evaluate.
* :func:`symbolic_regressor`, :func:`regressor_function` (:mod:`~ansmc.derive.regressor`): the
  model linear in its standard parameters, ``tau_a = Y pi``, for identification.

The names load their module on first use (SymPy only when a SymPy name is used).

>>> import ansmc
>>> from ansmc.derive import model_functions
>>> f = model_functions(ansmc.Geometry.table_i())
>>> f["mass_matrix"](ansmc.Geometry.table_i().home).shape
(3, 3)
"""

from ansmc.lazy import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "Body": "symbolic", "SymbolicModel": "symbolic", "derive": "symbolic", "derive_with": "symbolic",
    "parameter_values": "symbolic",
    "SymPyModel": "numeric",
    "SkewCertificate": "skew", "prove_skew_symmetry": "skew",
    "ModelTerms": "casadi_model", "model_terms": "casadi_model", "model_functions": "casadi_model",
    "fk_functions": "casadi_model",
    "PARAMETER_NAMES": "regressor", "standard_parameters": "regressor", "friction_parameters": "regressor",
    "symbolic_regressor": "regressor", "SymPyRegressor": "regressor", "regressor_function": "regressor",
})
