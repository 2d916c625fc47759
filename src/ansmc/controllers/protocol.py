"""What a controller is: one declarative object, :class:`ControllerType`.

A controller type states once everything the rest of ansmc needs of a control law:

* its identity: ``name`` (a C identifier: the generated files are ``ansmc_<name>.c``), a
  ``label`` for tables and legends, the ``reference`` in the paper (``None``: not in the
  paper, and every output marks it so) and a plot ``color``;
* its ``gains``: a frozen dataclass whose defaults are the controller's gains, whose fields
  are the controller's TOML table (:func:`ansmc.controllers.gains_from_toml`; a field whose
  type is another dataclass is a nested table) and whose ``__post_init__`` validates,
  raising :class:`ValueError` naming the field;
* its state: ``layout(gains)``, the named slices of the controller state xc (contiguous
  from 0; empty without a state), and ``initial_state(gains)``, xc(0);
* its ``law`` in CasADi SX with the model entering as products::

      law(gains, layout, xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a,
          M_hat_times, C_hat_times) -> (tau, dxc, s, f_hat)

  with ``M_hat_times(a) = M_hat a`` and ``C_hat_times(b) = C_hat b`` (:data:`Product`),
  each called exactly once, and tau = M_hat_times(a) + C_hat_times(b) + terms free of the
  model (the closed loop merges the products with the plant's; it checks this). The
  closed loop hands the law (e, 0) for (theta_d, theta_a) (e computed without the wrap at
  ±π), so a law may use the angles only through e = theta_d − theta_a. Joint
  vectors are (3, 1): rad, rad/s, rad/s²; tau and f_hat N m; s is the law's sliding (or
  filtered error) variable, rad/s; f_hat its estimate of the lumped uncertainty (zeros
  without one); dxc the state rate (n_state, 1). Only SX operations, so that the law
  generates to C;
* optionally its ``lyapunov`` terms (:class:`LyapunovTerms`), for the monitor of
  :mod:`ansmc.analysis.lyapunov`;
* optionally its run-time ``tunable`` gains: the dotted paths of the per-joint triples of its
  gains dataclass (``"kp"``, ``"rbf.Phi"``) that the firmware controller component takes as
  data, each with its meaning and units (``{"kp": "Kp, proportional gain, 1/s^2"}``), in the
  order of the component's ``gains`` vector (:mod:`ansmc.controllers.tunable`). Everything
  else is compiled in; the default is none (all compiled in). The law then also runs on
  gains whose declared triples hold SX symbols: it must not test their values (``ca.DM``,
  ``if``), only compute with them (``ca.vertcat(*gains.kp)``).

Register a type with :func:`ansmc.controllers.register`; everything above the controllers
(simulation, Table III, figures, C export, firmware, sweeps) iterates the registry.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from numbers import Real
from types import MappingProxyType
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray

__all__ = ["ControllerType", "Law", "LyapunovTerms", "Product", "field_at", "no_state", "zero_state"]

#: How a law sees the controller's model: ``a -> M_hat a`` or ``b -> C_hat b``, (3,) -> (3,).
Product = Callable[[ca.SX], ca.SX]
#: ``law(gains, layout, xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat_times,
#: C_hat_times) -> (tau, dxc, s, f_hat)``, see the module docstring.
Law = Callable[..., tuple[ca.SX, ca.SX, ca.SX, ca.SX]]

_NAME = re.compile(r"[a-z][a-z0-9_]*")
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def no_state(gains: Any) -> dict[str, slice]:
    """The layout of a controller without a state: no slices (xc is empty).

    Examples
    --------
    >>> from ansmc.controllers import default_gains, no_state, zero_state
    >>> layout = no_state(default_gains("smc"))
    >>> layout, zero_state(default_gains("smc"), layout).shape
    ({}, (0,))
    """
    del gains
    return {}


def zero_state(gains: Any, layout: Mapping[str, slice]) -> NDArray[np.float64]:
    """xc(0) = 0 for every slice of ``layout``.

    Examples
    --------
    >>> from ansmc.controllers import zero_state
    >>> zero_state(None, {"integral": slice(0, 3), "K": slice(3, 6)})
    array([0., 0., 0., 0., 0., 0.])
    """
    del gains
    return np.zeros(max((sl.stop for sl in layout.values()), default=0))


@dataclass(frozen=True)
class LyapunovTerms:
    """What the Lyapunov monitor needs of a sliding-mode law (paper eqs. 23-27).

    The monitor takes V = ½ sᵀM̂s, plus ½ tr(W̃Φ⁻¹W̃ᵀ) + ½ K̃ᵀγ⁻¹K̃ for an ``adaptive`` law,
    and splits V̇ into the terms of eq. (27) for a law of the form
    τ = M̂(θ̈d + ρ̇) + Ĉ(θ̇d + ρ) + f̂ + diag(k) sgn(s) + H s.

    Attributes
    ----------
    switching_gain : callable
        ``(gains, layout, xc) -> k``, the per-joint gain of the switching term, (3, 1) SX
        or DM, N m (κ for ``smc``, K̂ = xc["K"] for the neural laws).
    damping : callable
        ``gains -> H``, the per-joint linear reaching gain (3 floats), N m s/rad.
    adaptive : bool
        The state holds Ŵ (``"W"``, vec of the L×3 weights) and K̂ (``"K"``) adapted by
        eqs. (19)-(20) with ``gains.rbf`` and ``gains.adapt``: V gets their terms.

    Examples
    --------
    The terms `smc` declares: its switching gain is κ, its damping H, it adapts nothing:

    >>> from ansmc.controllers import default_gains, get
    >>> terms = get("smc").lyapunov
    >>> gains = default_gains("smc")
    >>> terms.switching_gain(gains, {}, None), terms.damping(gains), terms.adaptive
    (DM([0.9, 0.9, 0.9]), (5.0, 5.0, 5.0), False)
    >>> get("ansmc_itsm").lyapunov.adaptive
    True
    """

    switching_gain: Callable[[Any, Mapping[str, slice], ca.SX], ca.SX]
    damping: Callable[[Any], tuple[float, ...]]
    adaptive: bool = False


def field_at(gains: Any, path: str) -> Any:
    """The value of ``gains`` (a gains dataclass) at the dotted field ``path``, e.g. ``"rbf.Phi"``.

    Raises
    ------
    ValueError
        Naming the first part of ``path`` that is not a field, and the fields there.

    Examples
    --------
    >>> from ansmc.controllers import default_gains
    >>> from ansmc.controllers.protocol import field_at
    >>> field_at(default_gains("ansmc_itsm"), "rbf.Phi")
    (500.0, 500.0, 500.0)
    >>> field_at(default_gains("smc"), "rbf.Phi")
    Traceback (most recent call last):
    ...
    ValueError: 'rbf.Phi' is not a field of SMCGains (fields: c, kappa, H)
    """
    obj, walked = gains, type(gains).__name__
    for part in path.split("."):
        if not (dataclasses.is_dataclass(obj) and part in {f.name for f in dataclasses.fields(obj)}):
            known = ", ".join(f.name for f in dataclasses.fields(obj)) if dataclasses.is_dataclass(obj) else "none"
            raise ValueError(f"{path!r} is not a field of {walked} (fields: {known})")
        obj, walked = getattr(obj, part), f"{walked}.{part}"
    return obj


def _triple_at(name: str, gains: Any, path: str) -> None:
    """Raise unless ``path`` (dotted) names a triple of numbers of ``gains``."""
    try:
        obj = field_at(gains, path)
    except ValueError as err:
        raise ValueError(f"controller {name!r}: tunable gain {err}") from None
    if not (isinstance(obj, tuple) and len(obj) == 3
            and all(isinstance(v, Real) and not isinstance(v, bool) for v in obj)):
        raise ValueError(f"controller {name!r}: tunable gain {path!r} must be a per-joint triple of numbers "
                         f"(one value per joint), its default is {obj!r}")


def _checked_tunable(name: str, gains: type, tunable: Mapping[str, str]) -> dict[str, str]:
    """``tunable`` as a dict after the checks of :class:`ControllerType` (see ``tunable`` there)."""
    if not isinstance(tunable, Mapping):
        raise ValueError(f"controller {name!r}: tunable must be a mapping of gain path -> meaning and units, "
                         f"got {type(tunable).__name__}")
    defaults, seen = (gains() if tunable else None), {}
    for path, doc in tunable.items():
        if not isinstance(path, str) or not all(_IDENTIFIER.fullmatch(p) for p in path.split(".")):
            raise ValueError(f"controller {name!r}: tunable gain {path!r} must be a dotted path of field names")
        if not isinstance(doc, str) or not doc.strip() or "\n" in doc or "*/" in doc:
            raise ValueError(f"controller {name!r}: tunable gain {path!r} needs its meaning and units, one line "
                             f"of text (it documents a C struct field), got {doc!r}")
        _triple_at(name, defaults, path)
        leaf = path.rsplit(".", 1)[-1]
        if leaf in seen:
            raise ValueError(f"controller {name!r}: tunable gains {seen[leaf]!r} and {path!r} would both be the "
                             f"component's parameter {leaf!r}; declare one of them")
        seen[leaf] = path
    return dict(tunable)


@dataclass(frozen=True)
class ControllerType:
    """A control law and everything stated once about it (see the module docstring).

    Attributes
    ----------
    name : str
        Registry key and C name: lower case letters, digits and ``_``, starting with a letter.
    label : str
        Human name in tables and legends, e.g. ``"SMC"``.
    reference : str or None
        Where the paper defines it (``"eq. 7"``); None for a controller not in the paper.
    color : str
        Matplotlib colour of its curves.
    gains : type
        Frozen dataclass; ``gains()`` are the defaults.
    law : Law
    layout : callable
        ``gains -> {part: slice}``; default :func:`no_state`.
    initial_state : callable
        ``(gains, layout) -> xc(0)``, (n_state,); default :func:`zero_state`.
    lyapunov : LyapunovTerms or None
        For the monitor; None: the monitor does not apply to this law.
    description : str
        What the law is, in a few words starting lower case: the generated C documents
        ``<name>_rate`` as "<description>, continuous time: ..." (default: the label).
    listed : bool
        True: one of the controllers the commands run side by side (``reproduce``, ``codegen``,
        ``mcu``, ``sweep``, ``report``). False: registered for use by name only
        (``simulate --controller``, Python), e.g. a variant studied on a page of its own.
    tunable : Mapping[str, str]
        The gains the firmware controller component takes at run time: dotted path of a
        per-joint triple of ``gains()`` -> its meaning and units (one line, it documents the
        field of the component's parameters struct, named by the path's last part), in the
        order of the component's ``gains`` vector. Default empty: every gain compiled in.
        Stored read-only; a path that is not a triple of ``gains()``, or two paths ending in
        the same name, raise :class:`ValueError`.

    Examples
    --------
    A PD law with feed-forward of the reference, declared in a few lines (a plugin file
    defines a tuple ``CONTROLLERS`` of these; :func:`ansmc.controllers.register` adds one):

    >>> from dataclasses import dataclass
    >>> from ansmc.controllers import ControllerType, make_controller, positive_per_joint
    >>> @dataclass(frozen=True)
    ... class PDGains:
    ...     kp: tuple = (40.0, 40.0, 40.0)
    ...     kd: tuple = (8.0, 8.0, 8.0)
    ...     def __post_init__(self):
    ...         positive_per_joint(self, "kp", "kd")
    >>> def pd_law(gains, layout, xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_times, C_times):
    ...     import casadi as ca
    ...     e, de = theta_d - theta_a, dtheta_d - dtheta_a
    ...     kp, kd = ca.DM(gains.kp), ca.DM(gains.kd)
    ...     tau = M_times(ddtheta_d) + C_times(dtheta_d) + kp * e + kd * de
    ...     return tau, ca.SX.zeros(0, 1), de + e, ca.SX.zeros(3, 1)
    >>> pd = ControllerType(name="pd", label="PD", reference=None, color="#7f7f7f", gains=PDGains, law=pd_law)
    >>> pd.title, pd.description, pd.in_paper, dict(pd.tunable)
    ('PD (not in the paper)', 'PD', False, {})

    Its gains taken at run time by the firmware component instead of compiled in: the law
    must then compute with them (``ca.vertcat``), as it would with numbers:

    >>> def pd_law(gains, layout, xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_times, C_times):
    ...     import casadi as ca
    ...     e, de = theta_d - theta_a, dtheta_d - dtheta_a
    ...     kp, kd = ca.vertcat(*gains.kp), ca.vertcat(*gains.kd)
    ...     tau = M_times(ddtheta_d) + C_times(dtheta_d) + kp * e + kd * de
    ...     return tau, ca.SX.zeros(0, 1), de + e, ca.SX.zeros(3, 1)
    >>> pd = ControllerType(name="pd", label="PD", reference=None, color="#7f7f7f", gains=PDGains, law=pd_law,
    ...                     tunable={"kp": "proportional gain Kp, 1/s^2", "kd": "derivative gain Kd, 1/s"})
    >>> list(pd.tunable)
    ['kp', 'kd']
    >>> ControllerType(name="pd", label="PD", reference=None, color="k", gains=PDGains, law=pd_law,
    ...                tunable={"ki": "integral gain Ki, 1/s^3"})
    Traceback (most recent call last):
    ...
    ValueError: controller 'pd': tunable gain 'ki' is not a field of PDGains (fields: kp, kd)
    >>> ControllerType(name="PD-1", label="PD", reference=None, color="k", gains=PDGains, law=pd_law)
    Traceback (most recent call last):
    ...
    ValueError: controller name 'PD-1': use lower case letters, digits and _ (it names C files and symbols), starting with a letter
    """

    name: str
    label: str
    reference: str | None
    color: str
    gains: type
    law: Law
    layout: Callable[[Any], Mapping[str, slice]] = no_state
    initial_state: Callable[[Any, Mapping[str, slice]], NDArray[np.float64]] = zero_state
    lyapunov: LyapunovTerms | None = None
    description: str = ""
    listed: bool = True
    tunable: Mapping[str, str] = field(default_factory=dict, hash=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not _NAME.fullmatch(self.name):
            raise ValueError(f"controller name {self.name!r}: use lower case letters, digits and _ "
                             "(it names C files and symbols), starting with a letter")
        if not (isinstance(self.gains, type) and dataclasses.is_dataclass(self.gains)):
            raise ValueError(f"controller {self.name!r}: gains must be a dataclass type, got {self.gains!r}")
        for key in ("label", "color"):
            if not isinstance(getattr(self, key), str) or not getattr(self, key):
                raise ValueError(f"controller {self.name!r}: {key} must be a non-empty string")
        if self.reference is not None and not isinstance(self.reference, str):
            raise ValueError(f"controller {self.name!r}: reference must be a string or None")
        if not self.description:
            object.__setattr__(self, "description", self.label)
        object.__setattr__(self, "tunable", MappingProxyType(_checked_tunable(self.name, self.gains, self.tunable)))

    @property
    def in_paper(self) -> bool:
        """Whether the paper defines this controller (it has a ``reference``).

        Examples
        --------
        >>> from ansmc.controllers import get
        >>> get("ansmc_itsm").in_paper, get("computed_torque").in_paper
        (True, False)
        """
        return self.reference is not None

    @property
    def title(self) -> str:
        """The label with its source: ``"SMC (eq. 7)"`` or ``"CTC (not in the paper)"``.

        Examples
        --------
        >>> from ansmc.controllers import get
        >>> get("smc").title
        'SMC (eq. 7)'
        """
        return f"{self.label} ({self.reference if self.in_paper else 'not in the paper'})"
