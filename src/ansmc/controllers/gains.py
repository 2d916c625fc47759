"""Controller gains: validated, immutable, Table II defaults.

Every gain of the paper's three controllers (conventions §6, paper Table II) lives in a frozen dataclass.
Per-joint gains are tuples of 3 floats (the diagonals of the paper's diagonal matrices); a
scalar given for a per-joint gain is broadcast to all three joints. Validation happens in
``__post_init__`` and raises :class:`ValueError` naming the field and the offending value.

Gains of any registered controller (:mod:`ansmc.controllers.registry`) can be built from a
mapping (for instance a TOML table) with :func:`from_dict` or from a TOML file with
:func:`gains_from_toml`; unknown keys are rejected with a close-match suggestion. A field whose
default is itself a dataclass (``rbf``, ``adapt``) is a nested table.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from dataclasses import MISSING, asdict, dataclass, field, fields, is_dataclass
from os import PathLike
from typing import Any, Callable, TypeAlias

from ansmc.tomlfile import InputError, bounded, read_toml

from .registry import controllers, get, names

Triple: TypeAlias = tuple[float, float, float]

_N_JOINTS = 3
_POSITIVE = "positive and finite"


def _number(owner: str, name: str, value: Any) -> float:
    """Convert ``value`` to float, rejecting booleans, non-numbers and numbers beyond
    :data:`ansmc.tomlfile.LIMIT` (a 400-digit integer) with a named error."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{owner}.{name} must be a number, got {value!r}")
    return bounded(value, f"{owner}.{name}")


def _check(owner: str, name: str, value: float, ok: Callable[[float], bool], rule: str) -> float:
    """Return ``value`` if it is finite and satisfies ``ok``, else raise a named ValueError."""
    if not (math.isfinite(value) and ok(value)):
        raise ValueError(f"{owner}.{name} must be {rule}, got {value!r}")
    return value


def _set_scalar(obj: Any, name: str, ok: Callable[[float], bool], rule: str) -> None:
    """Validate and normalise the scalar field ``name`` of the frozen dataclass ``obj``."""
    owner = type(obj).__name__
    value = _check(owner, name, _number(owner, name, getattr(obj, name)), ok, rule)
    object.__setattr__(obj, name, value)


def _set_vector(
    obj: Any, name: str, ok: Callable[[float], bool], rule: str, length: int | None = _N_JOINTS
) -> None:
    """Validate and normalise the sequence field ``name`` of the frozen dataclass ``obj``.

    A scalar is broadcast to ``length`` entries; ``length=None`` accepts any non-empty length.
    """
    owner = type(obj).__name__
    raw = getattr(obj, name)
    if isinstance(raw, (int, float)) and not isinstance(raw, bool) and length is not None:
        raw = (raw,) * length
    if isinstance(raw, (str, bytes)) or not hasattr(raw, "__len__"):
        raise ValueError(f"{owner}.{name} must be a sequence of numbers, got {raw!r}")
    if (length is not None and len(raw) != length) or len(raw) == 0:
        expected = f"{length}" if length is not None else "at least 1"
        raise ValueError(f"{owner}.{name} must have {expected} entries, got {len(raw)}: {raw!r}")
    values = tuple(
        _check(owner, f"{name}[{i}]", _number(owner, f"{name}[{i}]", v), ok, rule)
        for i, v in enumerate(raw)
    )
    object.__setattr__(obj, name, values)


def _positive(v: float) -> bool:
    return v > 0.0


def positive_per_joint(obj: Any, *names: str) -> None:
    """Validate and normalise per-joint gains ``names`` of the frozen dataclass ``obj``.

    Each becomes a tuple of 3 positive finite floats (a scalar is broadcast to the three
    joints); otherwise :class:`ValueError` names the class, the field and the value. For the
    ``__post_init__`` of a controller's gains (:class:`ansmc.controllers.ControllerType`).

    Examples
    --------
    The gains of a plugin controller, one scalar broadcast to the three joints:

    >>> from dataclasses import dataclass
    >>> from ansmc.controllers import positive_per_joint
    >>> @dataclass(frozen=True)
    ... class PDGains:
    ...     kp: tuple = (1.0, 1.0, 1.0)
    ...     def __post_init__(self):
    ...         positive_per_joint(self, "kp")
    >>> PDGains(kp=2)
    PDGains(kp=(2.0, 2.0, 2.0))
    >>> PDGains(kp=(1.0, -1.0, 1.0))
    Traceback (most recent call last):
    ...
    ValueError: PDGains.kp[1] must be positive and finite, got -1.0
    """
    for name in names:
        _set_vector(obj, name, _positive, _POSITIVE)


def _non_negative(v: float) -> bool:
    return v >= 0.0


_NON_NEGATIVE = "non-negative and finite"


def non_negative_per_joint(obj: Any, *names: str) -> None:
    """Like :func:`positive_per_joint` for per-joint values that may be zero (a model coefficient
    that is absent by default, such as a friction coefficient).

    Examples
    --------
    >>> from dataclasses import dataclass
    >>> from ansmc.controllers import non_negative_per_joint
    >>> @dataclass(frozen=True)
    ... class FrictionModel:
    ...     viscous: tuple = (0.0, 0.0, 0.0)
    ...     def __post_init__(self):
    ...         non_negative_per_joint(self, "viscous")
    >>> FrictionModel(viscous=2)
    FrictionModel(viscous=(2.0, 2.0, 2.0))
    >>> FrictionModel(viscous=(2.0, -0.1, 2.0))
    Traceback (most recent call last):
    ...
    ValueError: FrictionModel.viscous[1] must be non-negative and finite, got -0.1
    """
    for name in names:
        _set_vector(obj, name, _non_negative, _NON_NEGATIVE)


def non_negative(obj: Any, *names: str) -> None:
    """Validate and normalise scalar fields ``names`` of the frozen dataclass ``obj``: each becomes
    a non-negative finite float, otherwise :class:`ValueError` names the class, the field and the value.

    Examples
    --------
    >>> from dataclasses import dataclass
    >>> from ansmc.controllers import non_negative
    >>> @dataclass(frozen=True)
    ... class Hold:
    ...     hold: float = 0.0
    ...     def __post_init__(self):
    ...         non_negative(self, "hold")
    >>> Hold(hold=1)
    Hold(hold=1.0)
    >>> Hold(hold=-1e-3)
    Traceback (most recent call last):
    ...
    ValueError: Hold.hold must be non-negative and finite, got -0.001
    """
    for name in names:
        _set_scalar(obj, name, _non_negative, _NON_NEGATIVE)


def _any(v: float) -> bool:
    return True


@dataclass(frozen=True)
class RBFParams:
    """Radial basis function network of both neural controllers (eqs. 15-17, 20).

    Parameters
    ----------
    width : float
        Gaussian width b of every hidden node, in the units of the input x = [e; ė]
        (rad and rad/s mixed, as in the paper), so σ_j = exp(−‖x − z_j‖² / b²). Default 5.
    centers : tuple of float, shape (L,)
        Centre value z_j of hidden node j, the same in all 6 input components
        (rad / rad/s). Default 0.5·[−1.5, −1, −0.5, 0, 0.5, 1, 1.5], so L = 7.
    Phi : tuple of 3 floats
        Diagonal of the learning-rate matrix Φ in Ŵ̇ = σ·sᵀ·Φ, per output joint
        (N m/rad, since σ is dimensionless and s is in rad/s). Default 500.
    W0 : float
        Initial weights Ŵ(0) = W0 · eye(L, 3) (N m). Default 0.1.

    Examples
    --------
    >>> from ansmc.controllers import RBFParams
    >>> p = RBFParams()
    >>> p.width, p.n_nodes, p.Phi, p.W0
    (5.0, 7, (500.0, 500.0, 500.0), 0.1)
    >>> RBFParams(width=0.0)
    Traceback (most recent call last):
    ...
    ValueError: RBFParams.width must be positive and finite, got 0.0
    """

    width: float = 5.0
    centers: tuple[float, ...] = tuple(0.5 * v for v in (-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5))
    Phi: Triple = (500.0, 500.0, 500.0)
    W0: float = 0.1

    def __post_init__(self) -> None:
        _set_scalar(self, "width", _positive, _POSITIVE)
        _set_vector(self, "centers", _any, "finite", length=None)
        _set_vector(self, "Phi", _positive, _POSITIVE)
        _set_scalar(self, "W0", _any, "finite")

    @property
    def n_nodes(self) -> int:
        """Number L of hidden nodes.

        Examples
        --------
        >>> from ansmc.controllers import RBFParams
        >>> RBFParams().n_nodes, RBFParams(centers=(-1.0, 0.0, 1.0)).n_nodes
        (7, 3)
        """
        return len(self.centers)


@dataclass(frozen=True)
class AdaptParams:
    """Adaptive switching gain K̂ of both neural controllers (eq. 19).

    Parameters
    ----------
    gamma : tuple of 3 floats
        Adaptation rate γ_i in K̂̇_i = γ_i|s_i| (N m/rad). Default 0.1.
    lam : tuple of 3 floats
        Dead-zone half width λ_i: K̂_i adapts only while |s_i| > λ_i (rad/s). Default 2.
    K0 : tuple of 3 floats
        Initial gain K̂(0), non-negative (N m). Default 0.

    Examples
    --------
    >>> from ansmc.controllers import AdaptParams
    >>> AdaptParams()
    AdaptParams(gamma=(0.1, 0.1, 0.1), lam=(2.0, 2.0, 2.0), K0=(0.0, 0.0, 0.0))
    >>> AdaptParams(K0=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: AdaptParams.K0[0] must be non-negative and finite, got -1.0
    """

    gamma: Triple = (0.1, 0.1, 0.1)
    lam: Triple = (2.0, 2.0, 2.0)
    K0: Triple = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        _set_vector(self, "gamma", _positive, _POSITIVE)
        _set_vector(self, "lam", _positive, _POSITIVE)
        _set_vector(self, "K0", lambda v: v >= 0.0, "non-negative and finite")


@dataclass(frozen=True)
class SMCGains:
    """Classic sliding mode controller `smc` (eq. 7, Table II).

    Parameters
    ----------
    c : tuple of 3 floats
        Surface slope in s = ė + c·e (1/s). Default 10.
    kappa : tuple of 3 floats
        Switching gain κ of κ·sgn(s) (N m). Default 0.9.
    H : tuple of 3 floats
        Linear reaching gain H of H·s (N m s/rad). Default 5.

    Examples
    --------
    Table II's values; a scalar is broadcast to the three joints:

    >>> from ansmc.controllers import SMCGains
    >>> SMCGains()
    SMCGains(c=(10.0, 10.0, 10.0), kappa=(0.9, 0.9, 0.9), H=(5.0, 5.0, 5.0))
    >>> SMCGains(kappa=1.2).kappa
    (1.2, 1.2, 1.2)
    """

    c: Triple = (10.0, 10.0, 10.0)
    kappa: Triple = (0.9, 0.9, 0.9)
    H: Triple = (5.0, 5.0, 5.0)

    def __post_init__(self) -> None:
        for name in ("c", "kappa", "H"):
            _set_vector(self, name, _positive, _POSITIVE)


@dataclass(frozen=True)
class PIDGains:
    """Adaptive neural PID sliding mode controller `ansmc_pid`, method [20] (eq. 29, Table II).

    Parameters
    ----------
    c : tuple of 3 floats
        Proportional surface gain in s = ė + c·e + β∫e dt (1/s). Default 10.
    beta : tuple of 3 floats
        Integral surface gain β (1/s²). Default 0.01.
    H : tuple of 3 floats
        Linear reaching gain H of H·s (N m s/rad). Default 5.
    rbf : RBFParams
        Neural network parameters.
    adapt : AdaptParams
        Adaptive switching gain parameters.

    Examples
    --------
    >>> from ansmc.controllers import PIDGains, RBFParams
    >>> g = PIDGains(rbf=RBFParams(Phi=800.0))
    >>> g.c, g.beta, g.rbf.Phi, g.adapt.lam
    ((10.0, 10.0, 10.0), (0.01, 0.01, 0.01), (800.0, 800.0, 800.0), (2.0, 2.0, 2.0))
    >>> PIDGains(rbf={"Phi": 800.0})
    Traceback (most recent call last):
    ...
    ValueError: PIDGains.rbf must be a RBFParams, got {'Phi': 800.0}
    """

    c: Triple = (10.0, 10.0, 10.0)
    beta: Triple = (0.01, 0.01, 0.01)
    H: Triple = (5.0, 5.0, 5.0)
    rbf: RBFParams = field(default_factory=RBFParams)
    adapt: AdaptParams = field(default_factory=AdaptParams)

    def __post_init__(self) -> None:
        for name in ("c", "beta", "H"):
            _set_vector(self, name, _positive, _POSITIVE)
        _check_nested(self)


@dataclass(frozen=True)
class ITSMGains:
    """Proposed adaptive neural integral terminal sliding mode controller `ansmc_itsm`
    (eqs. 9, 18-20, Table II).

    Parameters
    ----------
    c : tuple of 3 floats
        Gain of the terminal term c_i|e_i|^m_i sgn(e_i) (rad^(1−m_i)/s). Default 10.
    beta : tuple of 3 floats
        Gain of the integral term β_i∫|e_i|^n_i sgn(e_i) dt (rad^(1−n_i)/s²). Default 0.01.
    H : tuple of 3 floats
        Linear reaching gain H of H·s (N m s/rad). Default 5.
    p, q : float
        Exponent m_i = p if |e_i| > 1 rad else q; p > 1, 0 < q < 1 (dimensionless).
        Defaults 1.6, 0.8.
    l, r : float
        Exponent n_i = l if |e_i| > 1 rad else r; l > 1, 0 < r < 1 (dimensionless).
        Defaults 1.6, 0.8.
    eps : float
        Regularisation of the singular factor |e_i|^(m_i−1) in B_i, replaced by
        max(|e_i|, eps)^(m_i−1); 0 < eps < 1 so the p-regime (|e_i| > 1) is untouched (rad).
        Default 1e-9.
    rbf : RBFParams
        Neural network parameters.
    adapt : AdaptParams
        Adaptive switching gain parameters.

    Examples
    --------
    >>> from ansmc.controllers import ITSMGains
    >>> g = ITSMGains()
    >>> (g.p, g.q, g.l, g.r), g.eps, g.rbf.n_nodes
    ((1.6, 0.8, 1.6, 0.8), 1e-09, 7)
    >>> ITSMGains(q=1.2)
    Traceback (most recent call last):
    ...
    ValueError: ITSMGains.q must be in (0, 1), got 1.2
    """

    c: Triple = (10.0, 10.0, 10.0)
    beta: Triple = (0.01, 0.01, 0.01)
    H: Triple = (5.0, 5.0, 5.0)
    p: float = 1.6
    q: float = 0.8
    l: float = 1.6  # noqa: E741 (the paper's name)
    r: float = 0.8
    eps: float = 1e-9
    rbf: RBFParams = field(default_factory=RBFParams)
    adapt: AdaptParams = field(default_factory=AdaptParams)

    def __post_init__(self) -> None:
        for name in ("c", "beta", "H"):
            _set_vector(self, name, _positive, _POSITIVE)
        for name in ("p", "l"):
            _set_scalar(self, name, lambda v: v > 1.0, "> 1 and finite")
        for name in ("q", "r"):
            _set_scalar(self, name, lambda v: 0.0 < v < 1.0, "in (0, 1)")
        _set_scalar(self, "eps", lambda v: 0.0 < v < 1.0, "in (0, 1)")
        _check_nested(self)


#: The gains of a controller: an instance of its type's ``gains`` dataclass (these three
#: for the paper's controllers).
Gains: TypeAlias = Any

_NESTED: dict[str, type[RBFParams] | type[AdaptParams]] = {"rbf": RBFParams, "adapt": AdaptParams}


def _check_nested(obj: PIDGains | ITSMGains) -> None:
    """Reject nested parameter fields of the wrong type (e.g. a plain dict)."""
    for name, cls in _NESTED.items():
        if not isinstance(getattr(obj, name), cls):
            raise ValueError(
                f"{type(obj).__name__}.{name} must be a {cls.__name__}, "
                f"got {getattr(obj, name)!r}"
            )


def _suggest(word: str, choices: list[str]) -> str:
    """Return a ``"; did you mean 'x'?"`` suffix for the closest of ``choices``, or ``""``."""
    close = difflib.get_close_matches(word, choices, n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


def gains_class(name: str) -> type:
    """Gains dataclass of controller ``name``.

    Raises
    ------
    ValueError
        If ``name`` is not a registered controller (with a close-match suggestion).

    Examples
    --------
    >>> from ansmc.controllers import gains_class
    >>> gains_class("ansmc_itsm").__name__, gains_class("smc").__name__
    ('ITSMGains', 'SMCGains')
    >>> gains_class("smcc")
    Traceback (most recent call last):
    ...
    ValueError: unknown controller 'smcc'; registered: smc, ...; did you mean 'smc'? (a plugin is loaded with --controller-file FILE.py)
    """
    return get(name).gains


def _nested_class(f: Any) -> type | None:
    """The dataclass of a nested table field (one whose default is a dataclass), else None."""
    default = f.default_factory() if f.default_factory is not MISSING else f.default
    return type(default) if is_dataclass(default) and not isinstance(default, type) else None


def _build(cls: type, mapping: Mapping[str, Any], where: str) -> Any:
    """Instantiate dataclass ``cls`` from ``mapping``, recursing into nested parameter tables."""
    if not isinstance(mapping, Mapping):
        raise ValueError(f"{where} must be a table of gains, got {mapping!r}")
    by_name = {f.name: f for f in fields(cls)}
    known = list(by_name)
    kwargs: dict[str, Any] = {}
    for key, value in mapping.items():
        if key not in known:
            raise ValueError(
                f"unknown key {key!r} in {where}; known keys: {', '.join(known)}"
                + _suggest(key, known)
            )
        nested = _nested_class(by_name[key])
        kwargs[key] = _build(nested, value, f"{where}.{key}") if nested else value
    return cls(**kwargs)


def default_gains(name: str) -> Gains:
    """Default gains of controller ``name`` (Table II for the paper's controllers).

    Raises
    ------
    ValueError
        If ``name`` is not a registered controller.

    Examples
    --------
    >>> from ansmc.controllers import default_gains
    >>> default_gains("smc")
    SMCGains(c=(10.0, 10.0, 10.0), kappa=(0.9, 0.9, 0.9), H=(5.0, 5.0, 5.0))
    """
    return gains_class(name)()


def controller_of(gains: Gains) -> str:
    """The name of the registered controller whose gains class ``gains`` is an instance of.

    Raises
    ------
    ValueError
        No registered controller has this gains class.

    Examples
    --------
    >>> from ansmc.controllers import ITSMGains, RBFParams, controller_of
    >>> controller_of(ITSMGains())
    'ansmc_itsm'
    >>> controller_of(RBFParams())
    Traceback (most recent call last):
    ...
    ValueError: RBFParams is the gains class of no registered controller
    """
    for controller in controllers(unlisted=True):
        if type(gains) is controller.gains:
            return controller.name
    raise ValueError(f"{type(gains).__name__} is the gains class of no registered controller")


def from_dict(name: str, mapping: Mapping[str, Any]) -> Gains:
    """Build the gains of controller ``name`` from a mapping; absent keys keep the defaults.

    Parameters
    ----------
    name : str
        A registered controller.
    mapping : Mapping
        Gain fields of its gains dataclass; a nested dataclass field (``rbf``, ``adapt``)
        is a nested mapping of its fields.

    Returns
    -------
    object
        An instance of the controller's gains class.

    Raises
    ------
    ValueError
        Unknown controller or key (the message names it and suggests a close match), or an
        invalid value (the message names the field).

    Examples
    --------
    >>> from ansmc.controllers import from_dict
    >>> from_dict("ansmc_pid", {"H": 6.0, "adapt": {"gamma": 0.2}}).adapt.gamma
    (0.2, 0.2, 0.2)
    >>> from_dict("smc", {"kapa": 1.0})
    Traceback (most recent call last):
    ...
    ValueError: unknown key 'kapa' in [smc] gains; known keys: c, kappa, H; did you mean 'kappa'?
    """
    return _build(gains_class(name), mapping, f"[{name}] gains")


def gains_from_toml(path: str | PathLike[str]) -> Gains:
    """Read controller gains from a TOML file.

    The file names its controller with a top-level ``controller`` key; the other top-level
    keys are the gain fields, and ``[rbf]`` / ``[adapt]`` tables hold the nested parameters::

        controller = "ansmc_itsm"
        c = [10.0, 10.0, 10.0]
        eps = 1e-9
        [rbf]
        Phi = [500.0, 500.0, 500.0]
        [adapt]
        K0 = [0.0, 0.0, 0.0]

    Parameters
    ----------
    path : str or PathLike
        The TOML file.

    Returns
    -------
    object
        An instance of the controller's gains class.

    Raises
    ------
    ValueError
        Missing ``controller`` key, or any error of :func:`from_dict` (the message names the file).

    Examples
    --------
    >>> from pathlib import Path
    >>> from ansmc.controllers import gains_from_toml
    >>> _ = Path("gains.toml").write_text('controller = "smc"\\nkappa = 1.5\\n')
    >>> gains_from_toml("gains.toml")
    SMCGains(c=(10.0, 10.0, 10.0), kappa=(1.5, 1.5, 1.5), H=(5.0, 5.0, 5.0))
    """
    table = read_toml(path, "gains")
    name = table.pop("controller", None)
    if not isinstance(name, str):
        raise InputError(f"{path}: missing string key 'controller' (one of {', '.join(names(unlisted=True))})")
    try:
        return from_dict(name, table)
    except ValueError as err:
        raise InputError(f"{path}: {err}") from None


def gains_tables(path: str | PathLike[str]) -> dict[str, Gains]:
    """The ``[gains.<controller>]`` tables of a robot file (a geometry TOML), by controller.

    Each table holds gain fields as :func:`gains_from_toml` (without the ``controller`` key,
    which is the table's name); absent keys keep the defaults. A file without ``[gains]`` gives
    an empty mapping::

        [gains.smc]
        kappa = 1.3
        [gains.ansmc_itsm.rbf]
        Phi = 800

    Raises
    ------
    ValueError
        Naming the file and the table: an unknown controller, key or an invalid value.

    Examples
    --------
    >>> from pathlib import Path
    >>> import ansmc
    >>> from ansmc.controllers import gains_tables
    >>> toml = ansmc.Geometry.table_i().to_toml() + "\\n[gains.smc]\\nkappa = 1.3\\n"
    >>> _ = Path("robot.toml").write_text(toml)
    >>> gains_tables("robot.toml")
    {'smc': SMCGains(c=(10.0, 10.0, 10.0), kappa=(1.3, 1.3, 1.3), H=(5.0, 5.0, 5.0))}
    >>> _ = Path("bad.toml").write_text(toml + "[gains.smc_typo]\\nkappa = 1.3\\n")
    >>> gains_tables("bad.toml")
    Traceback (most recent call last):
    ...
    ansmc.errors.InputError: bad.toml: [gains.smc_typo]: unknown controller 'smc_typo'; registered: smc, ... (a plugin is loaded with --controller-file FILE.py)
    """
    tables = read_toml(path, "geometry").get("gains", {})
    if not isinstance(tables, Mapping):
        raise InputError(f"{path}: [gains] must hold one [gains.<controller>] table per controller")
    out: dict[str, Gains] = {}
    for name, table in tables.items():
        try:
            out[name] = from_dict(name, table)
        except ValueError as err:
            raise InputError(f"{path}: [gains.{name}]: {err}") from None
    return out


def gains_lines(gains: Gains) -> list[str]:
    """``field = value`` per gain, nested tables dotted (``rbf.Phi = (500.0, 500.0, 500.0)``).

    Examples
    --------
    >>> from ansmc.controllers import default_gains, gains_lines
    >>> for line in gains_lines(default_gains("ansmc_pid"))[:5]:
    ...     print(line)
    c = (10.0, 10.0, 10.0)
    beta = (0.01, 0.01, 0.01)
    H = (5.0, 5.0, 5.0)
    rbf.width = 5.0
    rbf.centers = (-0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75)
    """
    def walk(obj: Any, prefix: str) -> list[str]:
        lines = []
        for f in fields(obj):
            value = getattr(obj, f.name)
            if is_dataclass(value):
                lines += walk(value, f"{prefix}{f.name}.")
            else:
                lines.append(f"{prefix}{f.name} = {value!r}")
        return lines
    return walk(gains, "")


def with_overrides(gains: Gains, overrides: Mapping[str, str]) -> Gains:
    """A copy of ``gains`` with fields set from text, as given on a command line.

    Parameters
    ----------
    gains : object
        Gains of a registered controller.
    overrides : Mapping[str, str]
        ``field -> value``; nested fields are dotted (``"rbf.Phi"``, ``"adapt.K0"``);
        per-joint values are one number (all joints) or three separated by commas.

    Raises
    ------
    ValueError
        An unknown field or a value that is not a number (naming it), or an invalid gain.

    Examples
    --------
    >>> from ansmc.controllers import default_gains, with_overrides
    >>> g = with_overrides(default_gains("ansmc_itsm"), {"c": "8,9,10", "rbf.Phi": "800"})
    >>> g.c, g.rbf.Phi
    ((8.0, 9.0, 10.0), (800.0, 800.0, 800.0))
    >>> with_overrides(default_gains("smc"), {"kappa": "fast"})
    Traceback (most recent call last):
    ...
    ValueError: gain kappa: expected a number or three separated by commas, got 'fast'
    """
    name = controller_of(gains)
    mapping = asdict(gains)
    for key, text in overrides.items():
        try:
            values = tuple(float(v) for v in str(text).split(","))
        except ValueError:
            raise ValueError(f"gain {key}: expected a number or three separated by commas, got {text!r}") from None
        if any(math.isinf(v) and "inf" not in str(text).lower() for v in values):
            raise ValueError(f"gain {key}: {str(text)[:20]}... is too large to be a gain")
        *parents, leaf = key.split(".")
        table = mapping
        for part in parents:
            if not isinstance(table.get(part), dict):
                raise ValueError(f"unknown gain table {part!r} in {key!r} for {name}")
            table = table[part]
        table[leaf] = values[0] if len(values) == 1 else values
    return from_dict(name, mapping)
