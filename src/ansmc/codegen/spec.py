"""What a generated group consists of: its functions, their sizes and its C text."""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from ansmc.geometry import Geometry

from .opcount import OpCount

__all__ = ["PRECISIONS", "REAL_SIZE", "GeneratedFunction", "GroupCode", "WorkSizes", "file_stem", "symbol_prefix"]

#: The precisions of ``casadi_real``; ``float`` is true single precision.
PRECISIONS: tuple[str, str] = ("double", "float")
#: Bytes of one real.
REAL_SIZE: dict[str, int] = {"double": 8, "float": 4}
#: ``casadi_int`` of the generated code (NOTES: ``int`` suits an MCU).
INT_TYPE = "int"
INT_SIZE_MCU = 4
POINTER_SIZE_MCU = 4


def symbol_prefix(geom: Geometry) -> str:
    """Prefix of every generated C symbol: ``"ansmc_<geometry name>_"``.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.codegen import symbol_prefix
    >>> symbol_prefix(ansmc.Geometry.table_i())
    'ansmc_table_i_'
    """
    return f"ansmc_{geom.name}_"


def file_stem(group: str) -> str:
    """File name of a group's C and header, without extension: ``ansmc_<group>``."""
    return f"ansmc_{group}"


@dataclass(frozen=True)
class WorkSizes:
    """Memory of one call.

    Attributes
    ----------
    sz_arg, sz_res : int
        Lengths of the caller's ``arg`` and ``res`` pointer arrays.
    sz_iw, sz_w : int
        Lengths of the caller's ``int`` and real work arrays (0 for SX code).
    n_locals : int
        Intermediate values the SX algorithm needs (CasADi's ``sz_w()`` of the
        function); the generated code keeps them in local variables, so they
        are stack, at most ``n_locals`` reals before register allocation.
    n_in, n_out : int
        Reals read from the inputs and written to the outputs.

    Examples
    --------
    >>> import casadi as ca
    >>> import ansmc
    >>> from ansmc.codegen import Group
    >>> s, M_hat = ca.SX.sym("s", 3), ca.SX.sym("M_hat", 3, 3)
    >>> V_s = 0.5 * ca.dot(s, ca.mtimes(M_hat, s))
    >>> energy = Group({"sliding_energy": ca.Function("sliding_energy", [s, M_hat], [V_s], ["s", "M_hat"], ["V_s"])})
    >>> from ansmc.codegen import render_group
    >>> work = render_group(ansmc.Geometry.table_i(), "energy", "double", energy).functions[0].work
    >>> work.n_in, work.n_out, work.sz_w, work.sz_arg
    (12, 1, 0, 2)
    """

    sz_arg: int
    sz_res: int
    sz_iw: int
    sz_w: int
    n_locals: int
    n_in: int
    n_out: int

    def caller_bytes(self, real: str, pointer_size: int = POINTER_SIZE_MCU,
                     int_size: int = INT_SIZE_MCU) -> int:
        """Bytes of the caller-owned arrays ``arg``, ``res``, ``iw``, ``w`` (32-bit MCU default).

        Examples
        --------
        One input and one output pointer, no work arrays: 8 bytes on a 32-bit MCU, 16 on a 64-bit host:

        >>> from ansmc.codegen import WorkSizes
        >>> work = WorkSizes(sz_arg=1, sz_res=1, sz_iw=0, sz_w=0, n_locals=3, n_in=3, n_out=3)
        >>> work.caller_bytes("float"), work.caller_bytes("double", pointer_size=8)
        (8, 16)
        """
        return (self.sz_arg + self.sz_res) * pointer_size + self.sz_iw * int_size + self.sz_w * REAL_SIZE[real]


@dataclass(frozen=True)
class GeneratedFunction:
    """One function of a group.

    Attributes
    ----------
    name : str
        The CasADi name (``"mass_matrix"``).
    symbol : str
        The C name (``"ansmc_table_i_mass_matrix"``).
    function : casadi.Function
        The CasADi function the C was generated from (names, shapes).
    work : WorkSizes
    ops : OpCount
    checked : bool
        False for a kernel exported without the checks (its caller does them): it returns 0.

    Examples
    --------
    >>> import casadi as ca
    >>> import ansmc
    >>> from ansmc.codegen import Group
    >>> s, M_hat = ca.SX.sym("s", 3), ca.SX.sym("M_hat", 3, 3)
    >>> V_s = 0.5 * ca.dot(s, ca.mtimes(M_hat, s))
    >>> energy = Group({"sliding_energy": ca.Function("sliding_energy", [s, M_hat], [V_s], ["s", "M_hat"], ["V_s"])})
    >>> from ansmc.codegen import render_group
    >>> fn = render_group(ansmc.Geometry.table_i(), "energy", "double", energy).functions[0]
    >>> fn.name, fn.symbol, fn.checked, fn.function.name_in()
    ('sliding_energy', 'ansmc_table_i_sliding_energy', True, ['s', 'M_hat'])
    """

    name: str
    symbol: str
    function: ca.Function
    work: WorkSizes
    ops: OpCount
    checked: bool = True


@dataclass(frozen=True)
class GroupCode:
    """The generated C of one group in one precision.

    Attributes
    ----------
    group : str
        Group name (``"model"``).
    real : str
        ``"double"`` or ``"float"``.
    prefix : str
        Prefix of every C symbol (``"ansmc_table_i_"``).
    functions : tuple of GeneratedFunction
    notes : tuple of str
        Markdown paragraphs for the README.
    source, header : str
        Text of ``<stem>.c`` and ``<stem>.h``.
    support : tuple of GeneratedFunction
        Functions generated for the checks of the others, not part of the group
        (``pose_margins`` when the group takes a pose but does not define it;
        C name ``<prefix><group>_pose_margins``); declared in the header too.
    documentation : tuple of str
        The group's lines for the header's comment (:attr:`ansmc.codegen.Group.documentation`).

    Examples
    --------
    >>> import casadi as ca
    >>> import ansmc
    >>> from ansmc.codegen import Group
    >>> s, M_hat = ca.SX.sym("s", 3), ca.SX.sym("M_hat", 3, 3)
    >>> V_s = 0.5 * ca.dot(s, ca.mtimes(M_hat, s))
    >>> energy = Group({"sliding_energy": ca.Function("sliding_energy", [s, M_hat], [V_s], ["s", "M_hat"], ["V_s"])})
    >>> from ansmc.codegen import render_group
    >>> code = render_group(ansmc.Geometry.table_i(), "energy", "double", energy)
    >>> code.group, code.real, code.prefix, code.stem, code.info_prefix, code.support
    ('energy', 'double', 'ansmc_table_i_', 'ansmc_energy', 'ansmc_table_i_energy_', ())
    """

    group: str
    real: str
    prefix: str
    functions: tuple[GeneratedFunction, ...]
    notes: tuple[str, ...]
    source: str
    header: str
    support: tuple[GeneratedFunction, ...] = ()
    documentation: tuple[str, ...] = ()

    @property
    def stem(self) -> str:
        """File name without extension: ``ansmc_<group>``.

        Examples
        --------
        >>> import casadi as ca
        >>> import ansmc
        >>> from ansmc.codegen import Group
        >>> s, M_hat = ca.SX.sym("s", 3), ca.SX.sym("M_hat", 3, 3)
        >>> V_s = 0.5 * ca.dot(s, ca.mtimes(M_hat, s))
        >>> energy = Group({"sliding_energy": ca.Function("sliding_energy", [s, M_hat], [V_s], ["s", "M_hat"], ["V_s"])})
        >>> from ansmc.codegen import render_group
        >>> render_group(ansmc.Geometry.table_i(), "energy", "double", energy).stem
        'ansmc_energy'
        """
        return file_stem(self.group)

    @property
    def info_prefix(self) -> str:
        """Prefix of the group's CasADi information symbols (``<prefix><group>_casadi_version``).

        Examples
        --------
        >>> import casadi as ca
        >>> import ansmc
        >>> from ansmc.codegen import Group
        >>> s, M_hat = ca.SX.sym("s", 3), ca.SX.sym("M_hat", 3, 3)
        >>> V_s = 0.5 * ca.dot(s, ca.mtimes(M_hat, s))
        >>> energy = Group({"sliding_energy": ca.Function("sliding_energy", [s, M_hat], [V_s], ["s", "M_hat"], ["V_s"])})
        >>> from ansmc.codegen import render_group
        >>> code = render_group(ansmc.Geometry.table_i(), "energy", "double", energy)
        >>> code.info_prefix, code.info_prefix + "casadi_version" in code.source
        ('ansmc_table_i_energy_', True)
        """
        return f"{self.prefix}{self.group}_"
