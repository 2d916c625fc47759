"""MuJoCo reference engine for the 3-RRR planar robot (test tooling, not ``ansmc``).

MuJoCo's ``connect`` equalities are *soft*: its own ``qacc`` agrees with rigid dynamics
only to ~5e-5 even with stiff solref/solimp (NOTES.md). So the dynamics here is a rigid
KKT solve assembled from MuJoCo's own quantities:

* M        — ``mj_fullM`` (joint-space inertia of the open tree),
* h        — ``qfrc_bias`` (Coriolis/centrifugal; gravity is off) minus ``qfrc_passive``
  (zero here, kept so the balance is complete),
* J        — ``mj_jacSite`` of the leg tip minus that of the platform vertex (x, y rows;
  the z row is identically zero in the plane and would make the KKT matrix singular),
* J̇·v      — ``mj_jacDot`` at the same two points, times v,
* τ        — ``qfrc_actuator`` from the motors on the active joints.

    [ M  Jᵀ ] [ q̈ ]   [ τ − h  ]
    [ J  0  ] [ λ ] = [ −J̇·v  ]

The MJCF model itself is complete (connect equalities, motors), so MuJoCo's soft
``qacc`` is available for a loose sanity check of the wiring (:func:`soft_qacc`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Mapping

import mujoco
import numpy as np

from . import Geometry, parse_geometry

__all__ = [
    "MjRobot",
    "mjcf_xml",
    "build_model",
    "kkt_terms",
    "forward_dynamics_full",
    "active_joint_dynamics",
    "soft_qacc",
]

#: Joint names in SPEC q order (θa1..3, θp1..3, x, y, φ).
JOINT_NAMES = ["a1", "a2", "a3", "p1", "p2", "p3", "px", "py", "pphi"]


def _f(x: float) -> str:
    """Full-precision float for the XML (repr round-trips a double exactly)."""
    return repr(float(x))


def mjcf_xml(geom: Mapping[str, Any] | Geometry) -> str:
    """MJCF text for the robot.

    Parameters
    ----------
    geom : mapping or Geometry
        The SPEC §3 geometry dict.

    Returns
    -------
    str
        A self-contained MJCF document. Bodies carry explicit inertials (no geoms, so
        there can be no contacts); the x/y principal moments equal the z one, which is
        a valid inertia (triangle inequality) and does not affect planar motion.
    """
    g = parse_geometry(geom)
    legs = []
    for i in range(3):
        n = i + 1
        # Body frames start aligned with the world, so hinge qpos = absolute θa for the
        # active body and relative θp for the passive one (SPEC §2).
        legs.append(
            f"""
    <body name="active{n}" pos="{_f(g.A[i, 0])} {_f(g.A[i, 1])} 0">
      <joint name="a{n}" type="hinge" axis="0 0 1"/>
      <inertial pos="{_f(g.c1)} 0 0" mass="{_f(g.m1)}" diaginertia="{_f(g.I1)} {_f(g.I1)} {_f(g.I1)}"/>
      <body name="passive{n}" pos="{_f(g.l1)} 0 0">
        <joint name="p{n}" type="hinge" axis="0 0 1"/>
        <inertial pos="{_f(g.c2)} 0 0" mass="{_f(g.m2)}" diaginertia="{_f(g.I2)} {_f(g.I2)} {_f(g.I2)}"/>
        <site name="tip{n}" pos="{_f(g.l2)} 0 0"/>
      </body>
    </body>"""
        )
    vertices = "".join(
        f"""
      <site name="vertex{i + 1}" pos="{_f(g.l3 * np.cos(g.alpha[i]))} {_f(g.l3 * np.sin(g.alpha[i]))} 0"/>"""
        for i in range(3)
    )
    # Stiff but still soft connects (MuJoCo has no rigid equality). solref's time
    # constant must be ≥ 2·timestep or MuJoCo silently stiffens it less, hence dt.
    connects = "".join(
        f"""
    <connect name="loop{i + 1}" site1="tip{i + 1}" site2="vertex{i + 1}" solref="0.0005 1" solimp="0.9999 0.9999 0.001 0.5 2"/>"""
        for i in range(3)
    )
    motors = "".join(
        f"""
    <motor name="m{i + 1}" joint="a{i + 1}" gear="1" ctrllimited="false"/>""" for i in range(3)
    )
    return f"""<mujoco model="rrr3">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option gravity="0 0 0" timestep="0.00025" jacobian="dense" integrator="Euler">
    <flag contact="disable"/>
  </option>
  <worldbody>{"".join(legs)}
    <body name="platform" pos="0 0 0">
      <joint name="px" type="slide" axis="1 0 0"/>
      <joint name="py" type="slide" axis="0 1 0"/>
      <joint name="pphi" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="{_f(g.m3)}" diaginertia="{_f(g.I3)} {_f(g.I3)} {_f(g.I3)}"/>{vertices}
    </body>
  </worldbody>
  <equality>{connects}
  </equality>
  <actuator>{motors}
  </actuator>
</mujoco>
"""


@dataclass
class MjRobot:
    """A compiled MuJoCo model and the map to the SPEC coordinate order.

    Attributes
    ----------
    model : mujoco.MjModel
    data : mujoco.MjData
    idx_q : np.ndarray of int, shape (9,)
        ``idx_q[k]`` is the qpos address of SPEC coordinate ``q[k]``.
    idx_v : np.ndarray of int, shape (9,)
        ``idx_v[k]`` is the dof address of SPEC coordinate ``q[k]``.
    tip_sites, vertex_sites : list of int
        Site ids of the leg tips C_i (leg side) and platform vertices C_i.
    tip_bodies, vertex_bodies : list of int
        Bodies those sites are attached to (needed by ``mj_jacDot``).
    """

    model: mujoco.MjModel
    data: mujoco.MjData
    idx_q: np.ndarray
    idx_v: np.ndarray
    tip_sites: list[int]
    vertex_sites: list[int]
    tip_bodies: list[int]
    vertex_bodies: list[int]

    def set_state(self, q: np.ndarray, dq: np.ndarray, tau_a: np.ndarray | None = None) -> None:
        """Load a SPEC-ordered state (and active torques) and run ``mj_forward``."""
        d = self.data
        d.qpos[:] = 0.0
        d.qvel[:] = 0.0
        d.qpos[self.idx_q] = q
        d.qvel[self.idx_v] = dq
        d.ctrl[:] = 0.0 if tau_a is None else np.asarray(tau_a, float).reshape(3)
        mujoco.mj_forward(self.model, d)

    def from_mj_v(self, v_mj: np.ndarray) -> np.ndarray:
        """MuJoCo dof vector (nv,) → SPEC order (9,)."""
        return np.asarray(v_mj)[self.idx_v].copy()


def _build(g: Geometry) -> MjRobot:
    m = mujoco.MjModel.from_xml_string(mjcf_xml(g))
    d = mujoco.MjData(m)
    jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in JOINT_NAMES]
    idx_q = np.array([m.jnt_qposadr[j] for j in jid], dtype=int)
    idx_v = np.array([m.jnt_dofadr[j] for j in jid], dtype=int)
    assert m.nq == 9 and m.nv == 9 and sorted(idx_v.tolist()) == list(range(9))
    tips = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"tip{i + 1}") for i in range(3)]
    verts = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"vertex{i + 1}") for i in range(3)]
    return MjRobot(
        m, d, idx_q, idx_v, tips, verts,
        [int(m.site_bodyid[s]) for s in tips], [int(m.site_bodyid[s]) for s in verts],
    )


def _key(g: Geometry) -> tuple:
    return tuple(
        np.concatenate(
            [g.A.ravel(), [g.l1, g.l2, g.l3], g.alpha, [g.m1, g.c1, g.I1, g.m2, g.c2, g.I2, g.m3, g.I3]]
        ).tolist()
    )


@lru_cache(maxsize=16)
def _build_cached(key: tuple) -> MjRobot:
    k = np.asarray(key)
    g = Geometry(
        A=k[0:6].reshape(3, 2), l1=k[6], l2=k[7], l3=k[8], alpha=k[9:12],
        m1=k[12], c1=k[13], I1=k[14], m2=k[15], c2=k[16], I2=k[17], m3=k[18], I3=k[19],
        branch=np.ones(3), home=np.full(3, np.nan),
    )
    return _build(g)


def build_model(geom: Mapping[str, Any] | Geometry) -> MjRobot:
    """Compile the MJCF of :func:`mjcf_xml` into a fresh :class:`MjRobot`.

    Parameters
    ----------
    geom : mapping or Geometry

    Returns
    -------
    MjRobot
    """
    return _build(parse_geometry(geom))


def _robot(geom: Mapping[str, Any] | Geometry) -> MjRobot:
    return _build_cached(_key(parse_geometry(geom)))


def kkt_terms(
    rob: MjRobot, q: np.ndarray, dq: np.ndarray, tau_a: np.ndarray | None = None
) -> dict[str, np.ndarray]:
    """MuJoCo's own quantities for the rigid KKT system, permuted to SPEC order.

    Parameters
    ----------
    rob : MjRobot
    q, dq : np.ndarray, shape (9,)
    tau_a : np.ndarray, shape (3,), optional
        Motor controls (default zero).

    Returns
    -------
    dict
        ``M`` (9, 9), ``h`` (9,) = qfrc_bias − qfrc_passive, ``tau`` (9,) = qfrc_actuator,
        ``J`` (6, 9) and ``Jdot_v`` (6,) of the loop closures (tip − vertex, x/y rows),
        ``efc_pos`` (9,) MuJoCo's own equality residuals (3 per connect).
    """
    m, d = rob.model, rob.data
    rob.set_state(q, dq, tau_a)
    p = rob.idx_v  # SPEC k ← MuJoCo dof p[k]
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    J = np.zeros((6, 9))
    Jdv = np.zeros(6)
    jt, jv = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    jdt, jdv = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    for i in range(3):
        mujoco.mj_jacSite(m, d, jt, None, rob.tip_sites[i])
        mujoco.mj_jacSite(m, d, jv, None, rob.vertex_sites[i])
        # mj_jacDot takes a world point attached to a body: the site's current position.
        mujoco.mj_jacDot(m, d, jdt, None, d.site_xpos[rob.tip_sites[i]], rob.tip_bodies[i])
        mujoco.mj_jacDot(m, d, jdv, None, d.site_xpos[rob.vertex_sites[i]], rob.vertex_bodies[i])
        J[2 * i : 2 * i + 2] = (jt - jv)[:2][:, p]
        Jdv[2 * i : 2 * i + 2] = ((jdt - jdv) @ d.qvel)[:2]
    return {
        "M": M[np.ix_(p, p)],
        "h": (d.qfrc_bias - d.qfrc_passive)[p],
        "tau": d.qfrc_actuator[p].copy(),
        "J": J,
        "Jdot_v": Jdv,
        "efc_pos": d.efc_pos[: d.nefc].copy(),
    }


def _kkt_matrix(t: dict[str, np.ndarray]) -> np.ndarray:
    K = np.zeros((15, 15))
    K[:9, :9] = t["M"]
    K[:9, 9:] = t["J"].T
    K[9:, :9] = t["J"]
    return K


def forward_dynamics_full(
    geom: Mapping[str, Any] | Geometry, q: np.ndarray, dq: np.ndarray, tau_a: np.ndarray
) -> np.ndarray:
    """Rigid constrained forward dynamics from MuJoCo's quantities (KKT solve).

    Parameters
    ----------
    geom : mapping or Geometry
    q : np.ndarray, shape (9,)
        Full coordinates on the loop closure, SPEC order.
    dq : np.ndarray, shape (9,)
        Consistent full velocities.
    tau_a : np.ndarray, shape (3,)
        Active joint torques (applied through MuJoCo's motors), N m.

    Returns
    -------
    np.ndarray, shape (9,)
        q̈ in SPEC order.
    """
    t = kkt_terms(_robot(geom), np.asarray(q, float), np.asarray(dq, float), tau_a)
    rhs = np.concatenate([t["tau"] - t["h"], -t["Jdot_v"]])
    return np.linalg.solve(_kkt_matrix(t), rhs)[:9]


def active_joint_dynamics(
    geom: Mapping[str, Any] | Geometry, q: np.ndarray, dq: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Reduced dynamics at the active joints, M(θa)·θ̈a + bias = τa, by rigid KKT solves.

    The KKT matrix depends on q only, so one factorisation serves all right-hand
    sides: unit active torques with zero drift give the columns of M⁻¹ exactly
    (no need to re-evaluate at zero velocity), and the zero-torque solve at the
    actual velocity gives θ̈a0 = −M⁻¹·bias.

    Parameters
    ----------
    geom : mapping or Geometry
    q, dq : np.ndarray, shape (9,)

    Returns
    -------
    M : np.ndarray, shape (3, 3)
        Reduced inertia (not symmetrised).
    bias : np.ndarray, shape (3,)
        C(θa, θ̇a)·θ̇a.
    """
    t = kkt_terms(_robot(geom), np.asarray(q, float), np.asarray(dq, float))
    rhs = np.zeros((15, 4))
    rhs[:3, :3] = np.eye(3)  # unit torques on the active joints only
    rhs[:9, 3] = -t["h"]
    rhs[9:, 3] = -t["Jdot_v"]
    sol = np.linalg.solve(_kkt_matrix(t), rhs)
    M = np.linalg.inv(sol[:3, :3])
    bias = -M @ sol[:3, 3]
    return M, bias


def soft_qacc(
    geom: Mapping[str, Any] | Geometry, q: np.ndarray, dq: np.ndarray, tau_a: np.ndarray
) -> np.ndarray:
    """MuJoCo's own (soft-constraint) accelerations, SPEC order, shape (9,).

    Only for a loose wiring check: agreement with the rigid solve is ~1e-4, not 1e-15.
    """
    rob = _robot(geom)
    rob.set_state(np.asarray(q, float), np.asarray(dq, float), tau_a)
    return rob.from_mj_v(rob.data.qacc)
