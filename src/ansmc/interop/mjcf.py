"""MJCF (MuJoCo XML) of the closed-chain 3-RRR robot, for any geometry.

The kinematic tree is three legs of two hinges each (the active link turns
about A_i, the passive link about B_i) and the platform on a slide x, a slide y
and a hinge z. The three loops are closed by ``connect`` equalities between the
leg tip site ``tip<i>`` and the platform vertex site ``vertex<i>`` (both at
C_i). Gravity and contacts are off (the robot moves in a horizontal plane);
bodies carry explicit inertials, so the capsule geoms are for display only.
Motors ``m<i>`` (gear 1, unlimited) drive the active hinges ``a<i>``.

Body frames start aligned with the world frame, so the qpos of hinge ``a<i>`` is
the absolute angle theta_a_i and that of ``p<i>`` the relative angle theta_p_i
(conventions §2); ``px``, ``py``, ``pphi`` are the platform pose X. The keyframe
``home`` is the assembled robot at the geometry's home pose, at rest.

MuJoCo has no rigid equality constraint: a ``connect`` is a stiff, damped
spring-like constraint whose time constant and impedance are set by ``solref``
and ``solimp`` (:class:`MujocoSettings`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np

from ansmc.geometry import Geometry
from ansmc.kinematics import ik

if TYPE_CHECKING:
    import mujoco

__all__ = ["JOINT_NAMES", "INTEGRATORS", "MujocoSettings", "mjcf_xml", "build_model", "mujoco_rollout",
           "spec_indices"]

#: MuJoCo joint names in the order of the full coordinates (conventions §2)
#: q = (theta_a1..3, theta_p1..3, x, y, phi).
JOINT_NAMES: tuple[str, ...] = ("a1", "a2", "a3", "p1", "p2", "p3", "px", "py", "pphi")
#: MuJoCo's integrators, by their MJCF names.
INTEGRATORS: tuple[str, ...] = ("Euler", "RK4", "implicit", "implicitfast")

# Display only: capsule radius of the links and the platform edges, m.
_LINK_RADIUS = 0.006


@dataclass(frozen=True)
class MujocoSettings:
    """MuJoCo's simulation options for the robot.

    Attributes
    ----------
    timestep : float
        MuJoCo's integration step, s.
    integrator : str
        One of :data:`INTEGRATORS`.
    solref : (float, float)
        (time constant in s, damping ratio) of the loop-closure constraints. MuJoCo
        raises a time constant below 2 timestep to 2 timestep, so one below that is
        refused here.
    solimp : (float, float, float, float, float)
        (d_min, d_max, width in m, midpoint, power): the constraint impedance d in
        (0, 1); 1 - d is the fraction of the constraint force MuJoCo leaves to its
        regulariser (its maximum is 0.9999).

    Notes
    -----
    The defaults are the plant-in-the-loop choice (:mod:`ansmc.interop.mujoco_plant`):
    RK4 at 0.25 ms (four MuJoCo steps per 1 ms controller sample), the stiffest
    critically damped constraint MuJoCo accepts at that step (time constant 2 timestep)
    and its maximum impedance 0.9999. On the paper's scenario they reproduce the model
    plant's Table III to 0.1 % with a loop-closure error below 2e-9 m; the first-order
    Euler integrator at the same step lowers the RMS errors by about 20 %.

    The solver is left at MuJoCo's default (Newton, tolerance 1e-8): with equality
    constraints only its problem is quadratic and it converges in one iteration.

    Examples
    --------
    >>> from ansmc.interop import MujocoSettings
    >>> settings = MujocoSettings()
    >>> settings.timestep, settings.integrator
    (0.00025, 'RK4')
    >>> MujocoSettings(timestep=1e-3, solref=(1e-3, 1.0))
    Traceback (most recent call last):
    ...
    ValueError: MujocoSettings.solref time constant 0.001 s is below 2 timestep = 0.002 s: MuJoCo would silently raise it
    """

    timestep: float = 2.5e-4
    integrator: str = "RK4"
    solref: tuple[float, float] = (5e-4, 1.0)
    solimp: tuple[float, float, float, float, float] = (0.9999, 0.9999, 0.001, 0.5, 2.0)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.timestep) and self.timestep > 0):
            raise ValueError(f"MujocoSettings.timestep must be positive and finite, got {self.timestep}")
        if self.integrator not in INTEGRATORS:
            raise ValueError(f"MujocoSettings.integrator: unknown {self.integrator!r}; "
                             f"available: {', '.join(INTEGRATORS)}")
        if len(self.solref) != 2 or not all(math.isfinite(v) and v > 0 for v in self.solref):
            raise ValueError(f"MujocoSettings.solref must be (time constant, damping ratio) > 0, got {self.solref}")
        if self.solref[0] < 2.0 * self.timestep * (1.0 - 1e-12):
            raise ValueError(f"MujocoSettings.solref time constant {self.solref[0]} s is below 2 timestep = "
                             f"{2.0 * self.timestep} s: MuJoCo would silently raise it")
        valid = len(self.solimp) == 5
        if valid:
            d_min, d_max, width, midpoint, power = (float(v) for v in self.solimp)
            valid = 0.0 < d_min <= d_max <= 0.9999 and width > 0 and 0 < midpoint < 1 and power >= 1
        if not valid:
            raise ValueError("MujocoSettings.solimp must be (d_min, d_max, width, midpoint, power) with "
                             f"0 < d_min <= d_max <= 0.9999, width > 0, 0 < midpoint < 1, power >= 1; "
                             f"got {self.solimp}")


def _f(x: float) -> str:
    """A float for the XML at full precision (repr round-trips a double)."""
    return repr(float(x))


def _vec(values: object) -> str:
    return " ".join(_f(v) for v in np.ravel(values))


def _home_qpos(geom: Geometry) -> np.ndarray:
    """qpos of the keyframe ``home`` in MuJoCo's order (a1, p1, a2, p2, a3, p3, px, py, pphi)."""
    theta_a, theta_p = ik(geom, geom.home)
    return np.concatenate([np.column_stack([theta_a, theta_p]).ravel(), geom.home])


def mjcf_xml(geom: Geometry, settings: MujocoSettings = MujocoSettings()) -> str:
    """The MJCF document of the robot.

    Parameters
    ----------
    geom : Geometry
        Any valid geometry (base, lengths, masses, vertex angles, branch).
    settings : MujocoSettings
        Timestep, integrator, constraint softness and solver options written into
        the ``<option>`` element and the ``connect`` equalities.

    Returns
    -------
    str
        A self-contained MJCF text: bodies ``active<i>``, ``passive<i>``,
        ``platform``; joints as :data:`JOINT_NAMES`; sites ``tip<i>`` and
        ``vertex<i>``; equalities ``loop<i>``; motors ``m<i>``; keyframe ``home``.
        Inertias about x and y equal the one about z (a valid inertia that does not
        enter planar motion).

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.interop import mjcf_xml
    >>> mjcf_xml(ansmc.Geometry.table_i()).splitlines()[0]
    '<mujoco model="table_i">'
    """
    act, pas, plat = geom.active_link, geom.passive_link, geom.platform
    offsets = geom.vertex_offsets()
    capsule = f'type="capsule" size="{_f(_LINK_RADIUS)}" contype="0" conaffinity="0"'
    legs = "".join(f"""
    <body name="active{i + 1}" pos="{_f(ax)} {_f(ay)} 0">
      <joint name="a{i + 1}" type="hinge" axis="0 0 1"/>
      <inertial pos="{_f(a.com)} 0 0" mass="{_f(a.mass)}" diaginertia="{_vec([a.inertia] * 3)}"/>
      <geom {capsule} fromto="0 0 0 {_f(act.length)} 0 0" rgba="0.12 0.47 0.71 1"/>
      <body name="passive{i + 1}" pos="{_f(act.length)} 0 0">
        <joint name="p{i + 1}" type="hinge" axis="0 0 1"/>
        <inertial pos="{_f(p.com)} 0 0" mass="{_f(p.mass)}" diaginertia="{_vec([p.inertia] * 3)}"/>
        <geom {capsule} fromto="0 0 0 {_f(pas.length)} 0 0" rgba="1 0.5 0.05 1"/>
        <site name="tip{i + 1}" pos="{_f(pas.length)} 0 0"/>
      </body>
    </body>""" for i, ((ax, ay), a, p) in enumerate(zip(geom.base, geom.active_links, geom.passive_links)))
    vertices = "".join(f"""
      <site name="vertex{i + 1}" pos="{_f(cx)} {_f(cy)} 0"/>""" for i, (cx, cy) in enumerate(offsets))
    edges = "".join(f"""
      <geom {capsule} fromto="{_vec([*offsets[i], 0.0, *offsets[i - 1], 0.0])}" rgba="0.17 0.63 0.17 1"/>"""
                    for i in range(3))
    solref, solimp = _vec(settings.solref), _vec(settings.solimp)
    connects = "".join(f"""
    <connect name="loop{i + 1}" site1="tip{i + 1}" site2="vertex{i + 1}" solref="{solref}" solimp="{solimp}"/>"""
                       for i in range(3))
    motors = "".join(f"""
    <motor name="m{i + 1}" joint="a{i + 1}" gear="1" ctrllimited="false"/>""" for i in range(3))
    return f"""<mujoco model="{geom.name}">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option gravity="0 0 0" timestep="{_f(settings.timestep)}" integrator="{settings.integrator}" jacobian="dense">
    <flag contact="disable"/>
  </option>
  <worldbody>{legs}
    <body name="platform" pos="0 0 0">
      <joint name="px" type="slide" axis="1 0 0"/>
      <joint name="py" type="slide" axis="0 1 0"/>
      <joint name="pphi" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="{_f(plat.mass)}" diaginertia="{_vec([plat.inertia] * 3)}"/>{edges}{vertices}
    </body>
  </worldbody>
  <equality>{connects}
  </equality>
  <actuator>{motors}
  </actuator>
  <keyframe>
    <key name="home" qpos="{_vec(_home_qpos(geom))}"/>
  </keyframe>
</mujoco>
"""


def build_model(geom: Geometry, settings: MujocoSettings = MujocoSettings()) -> mujoco.MjModel:
    """Compile :func:`mjcf_xml` into a MuJoCo model.

    Returns
    -------
    mujoco.MjModel
        nq = nv = 9, three connect equalities (9 constraint rows), three motors.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.interop import build_model
    >>> model = build_model(ansmc.Geometry.table_i())
    >>> model.nq, model.nv, model.neq, model.nu
    (9, 9, 3, 3)
    """
    import mujoco

    return mujoco.MjModel.from_xml_string(mjcf_xml(geom, settings))


def spec_indices(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """Addresses of the full coordinates (conventions §2) in MuJoCo's state vectors.

    Returns
    -------
    idx_q, idx_v : numpy.ndarray of int, shape (9,)
        ``qpos[idx_q[k]]`` and ``qvel[idx_v[k]]`` are full coordinate k (conventions §2)
        (:data:`JOINT_NAMES`).
    """
    import mujoco

    joints = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name) for name in JOINT_NAMES]
    return (np.array([model.jnt_qposadr[j] for j in joints], dtype=int),
            np.array([model.jnt_dofadr[j] for j in joints], dtype=int))


def mujoco_rollout(geom: Geometry, integrator: str, n_steps: int,
                   h: float = 1e-3) -> Callable[[], np.ndarray] | None:
    """A function that runs ``n_steps`` of MuJoCo's native rollout of the robot's MJCF, plant alone.

    From the ``home`` keyframe at rest, zero motor torque, ``integrator`` (``"RK4"`` or
    ``"Euler"``) at step ``h``; the loop-closure constraints at the stiffest time constant
    MuJoCo accepts at that step (2 h). Returns None without the mujoco package.
    """
    try:
        import mujoco
        from mujoco import rollout
    except ImportError:
        return None
    model = build_model(geom, MujocoSettings(timestep=h, integrator=integrator, solref=(2.0 * h, 1.0)))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    control = np.zeros((1, n_steps, model.nu))
    out = np.empty((1, n_steps, state.size))

    def run() -> np.ndarray:
        rollout.rollout(model, data, state[None], control, state=out)
        return out

    return run
