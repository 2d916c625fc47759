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

The MJCF text is the project's own (:mod:`ansmc.interop.mjcf`), so these checks also
cover the model that ``ansmc``'s MuJoCo plant runs; everything this engine computes
from it (M, bias, loop-closure Jacobians) comes from MuJoCo, not from ``ansmc``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Mapping

import mujoco
import numpy as np

from ansmc import Geometry as AnsmcGeometry
from ansmc.interop.mjcf import JOINT_NAMES, MujocoSettings
from ansmc.interop.mjcf import mjcf_xml as ansmc_mjcf_xml

from . import Geometry

__all__ = [
    "MjRobot",
    "mjcf_xml",
    "build_model",
    "kkt_terms",
    "forward_dynamics_full",
    "active_joint_dynamics",
    "soft_qacc",
]


#: MuJoCo options of this engine (the rigid KKT solve below does not depend on them;
#: only :func:`soft_qacc` does): stiff but still soft connects, whose time constant is
#: 2·timestep (MuJoCo silently raises a smaller one).
SETTINGS = MujocoSettings(timestep=2.5e-4, integrator="Euler", solref=(5e-4, 1.0),
                          solimp=(0.9999, 0.9999, 0.001, 0.5, 2.0))


def _ansmc_geometry(geom: Mapping[str, Any] | Geometry) -> AnsmcGeometry:
    """The geometry as ``ansmc.Geometry``, which the MJCF builder takes (home pose required)."""
    if isinstance(geom, Mapping):
        return AnsmcGeometry.from_dict(geom)
    g = geom
    return AnsmcGeometry.from_dict({
        "base": {"A": g.A.tolist()},
        "platform": {"circumradius": g.l3, "vertex_angles_deg": np.rad2deg(g.alpha).tolist(),
                     "mass": g.m3, "inertia": g.I3},
        "active_link": {"length": g.l1, "mass": g.m1, "com": g.c1, "inertia": g.I1},
        "passive_link": {"length": g.l2, "mass": g.m2, "com": g.c2, "inertia": g.I2},
        "kinematics": {"branch": [int(b) for b in g.branch], "home": g.home.tolist()},
    })


def mjcf_xml(geom: Mapping[str, Any] | Geometry) -> str:
    """MJCF text for the robot: :func:`ansmc.interop.mjcf.mjcf_xml` with :data:`SETTINGS`.

    Parameters
    ----------
    geom : mapping or Geometry
        The conventions §3 geometry dict (a :class:`Geometry` needs a finite home pose).

    Returns
    -------
    str
        A self-contained MJCF document. Bodies carry explicit inertials (the geoms are
        display-only and contacts are off); joint, site and equality names are those of
        :data:`JOINT_NAMES`, ``tip<i>``, ``vertex<i>``.
    """
    return ansmc_mjcf_xml(_ansmc_geometry(geom), SETTINGS)


@dataclass
class MjRobot:
    """A compiled MuJoCo model and the map to the coordinate order of conventions §2.

    Attributes
    ----------
    model : mujoco.MjModel
    data : mujoco.MjData
    idx_q : np.ndarray of int, shape (9,)
        ``idx_q[k]`` is the qpos address of full coordinate ``q[k]`` (conventions §2).
    idx_v : np.ndarray of int, shape (9,)
        ``idx_v[k]`` is the dof address of full coordinate ``q[k]`` (conventions §2).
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
        """Load a state in the order of conventions §2 (and active torques) and run ``mj_forward``."""
        d = self.data
        d.qpos[:] = 0.0
        d.qvel[:] = 0.0
        d.qpos[self.idx_q] = q
        d.qvel[self.idx_v] = dq
        d.ctrl[:] = 0.0 if tau_a is None else np.asarray(tau_a, float).reshape(3)
        mujoco.mj_forward(self.model, d)

    def from_mj_v(self, v_mj: np.ndarray) -> np.ndarray:
        """MuJoCo dof vector (nv,) → the order of conventions §2 (9,)."""
        return np.asarray(v_mj)[self.idx_v].copy()


def _build(geom: AnsmcGeometry) -> MjRobot:
    m = mujoco.MjModel.from_xml_string(ansmc_mjcf_xml(geom, SETTINGS))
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


@lru_cache(maxsize=16)
def _build_cached(geom: AnsmcGeometry) -> MjRobot:
    return _build(geom)


def build_model(geom: Mapping[str, Any] | Geometry) -> MjRobot:
    """Compile the MJCF of :func:`mjcf_xml` into a fresh :class:`MjRobot`.

    Parameters
    ----------
    geom : mapping or Geometry

    Returns
    -------
    MjRobot
    """
    return _build(_ansmc_geometry(geom))


def _robot(geom: Mapping[str, Any] | Geometry) -> MjRobot:
    return _build_cached(_ansmc_geometry(geom))


def kkt_terms(
    rob: MjRobot, q: np.ndarray, dq: np.ndarray, tau_a: np.ndarray | None = None
) -> dict[str, np.ndarray]:
    """MuJoCo's own quantities for the rigid KKT system, permuted to the order of conventions §2.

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
    p = rob.idx_v  # full coordinate k ← MuJoCo dof p[k]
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
        Full coordinates on the loop closure, in the order of conventions §2.
    dq : np.ndarray, shape (9,)
        Consistent full velocities.
    tau_a : np.ndarray, shape (3,)
        Active joint torques (applied through MuJoCo's motors), N m.

    Returns
    -------
    np.ndarray, shape (9,)
        q̈ in the order of conventions §2.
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
    """MuJoCo's own (soft-constraint) accelerations, in the order of conventions §2, shape (9,).

    Only for a loose wiring check: agreement with the rigid solve is ~1e-4, not 1e-15.
    """
    rob = _robot(geom)
    rob.set_state(np.asarray(q, float), np.asarray(dq, float), tau_a)
    return rob.from_mj_v(rob.data.qacc)
