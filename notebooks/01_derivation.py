# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 1. From bodies to `M(θa) θ̈a + C(θa, θ̇a) θ̇a = τa`: the derivation, step by step
#
# The 3-RRR robot is a closed chain: three legs `A_i → B_i → C_i` hold one triangular platform.
# Its dynamics cannot be written leg by leg; `ansmc` derives them from the Lagrangian of all seven
# bodies with six loop-closure constraints, then reduces them to the three driven joints.
#
# In this notebook you will see, with SymPy output at every step:
#
# 1. the **coordinates** and the seven **bodies** (where each centre of mass is, how each body turns);
# 2. the **kinetic energy** `T` (the robot is horizontal: no potential energy);
# 3. the six **loop-closure constraints** `Φ(q) = 0` and their Jacobian `Φ_q`;
# 4. the full-coordinate **mass matrix** `M_q` (Hessian of `T`) and the **Christoffel** matrix `C_q`;
# 5. the **reduction** to the active joints, `M = Sᵀ M_q S`, `C = Sᵀ (M_q Ṡ + C_q S)` with `Φ_q S = 0`,
#    and what it gives in numbers at the home pose;
# 6. a check of this derivation against the **second, independent derivation** (CasADi, closed-form
#    Jacobians) that the C code is generated from;
# 7. a **drawing** of the robot at a few poses.
#
# Everything comes from the package's public API: `ansmc.derive.derive()`,
# `ansmc.derive.SymPyModel`, `ansmc.kinematics` and `ansmc.Robot`. Units are SI throughout
# (m, kg, rad, s, N m). Run time: about 10 s, most of it SymPy.

# %%
import os
import time
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from IPython.display import Math, display

import ansmc
from ansmc import kinematics
from ansmc.derive import SymPyModel, derive, parameter_values

HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
OUT = Path(os.environ.get("ANSMC_NOTEBOOK_OUTPUT", HERE / "_output")) / "01_derivation"
OUT.mkdir(parents=True, exist_ok=True)
np.set_printoptions(precision=5, suppress=True, linewidth=110)
print(f"ansmc {ansmc.__version__}, SymPy {sp.__version__}; figures go to {OUT}")

# %% [markdown]
# ## Step 1: the coordinates
#
# `derive()` runs the whole derivation once (it is cached) and returns a `SymbolicModel`. The robot
# is described in nine **full coordinates**, functions of time: the three active angles `θa_i`
# (absolute, from the +x axis), the three passive angles `θp_i` (relative to the active link) and the
# platform pose `(x, y, φ)`. Only three of them are free; the constraints of step 3 tie the rest.
#
# SymPy prints `theta_a1(t)`; for reading, the helper `tex` below renders the coordinates as
# `θ_{a1}` and their rates as `\dot θ_{a1}` (it only renames, it changes no expression).

# %%
t0 = time.perf_counter()
model = derive()
print(f"derive(): {time.perf_counter() - t0:.1f} s (symbolic in every geometry parameter)")

_NAMES = {"theta_a": r"\theta_{a%s}", "theta_p": r"\theta_{p%s}"}


def _tex_name(function_name: str) -> str:
    for prefix, pattern in _NAMES.items():
        if function_name.startswith(prefix):
            return pattern % function_name[len(prefix):]
    return {"phi": r"\phi"}.get(function_name, function_name)


_display_map = {dq: sp.Symbol(r"\dot{" + _tex_name(q.func.__name__) + "}") for q, dq in zip(model.q, model.dq)}
_display_map |= {q: sp.Symbol(_tex_name(q.func.__name__)) for q in model.q}


def tex(expr) -> str:
    """LaTeX of a model expression with q(t) shown as plain symbols (rates first, then angles)."""
    return sp.latex(sp.sympify(expr).subs(_display_map))


display(Math(r"q = " + tex(model.q.T) + r"^{T}"))
print("geometry parameters (kept symbolic):", ", ".join(model.params))

# %% [markdown]
# ## Step 2: the seven bodies
#
# Each `Body` carries its mass and inertia symbols, the position of its centre of mass and its
# absolute angle, all as functions of `q(t)`. Active link `i` turns about `A_i` with angle `θa_i`;
# passive link `i` starts at `B_i = A_i + l_1 (cos θa_i, sin θa_i)` with absolute angle `θa_i + θp_i`;
# the platform's centre of mass is the point `P = (x, y)` and it turns by `φ`.

# %%
for body in model.bodies:
    display(Math(r"\text{%s}:\quad m = %s,\; I = %s,\quad r_{\mathrm{com}} = %s,\quad \vartheta = %s"
                 % (body.name, sp.latex(body.mass), sp.latex(body.inertia), tex(body.com), tex(body.angle))))

# %% [markdown]
# ## Step 3: the kinetic energy and the loop closures
#
# The energy of a body is `½ m |ṙ_com|² + ½ I ϑ̇²`; `T` is the sum over the seven bodies. Here is the
# energy of the first passive link (the most interesting one: it moves with both of its leg's angles),
# and the size of the whole `T`.

# %%
T_passive = sp.trigsimp(sp.expand(model.bodies[1].kinetic_energy()))
display(Math(r"T_{\text{passive link 1}} = " + tex(T_passive)))
print(f"T (all 7 bodies, expanded) has {len(sp.Add.make_args(model.T))} terms")

# %% [markdown]
# The constraints say that the tip of leg `i`, `C_i = B_i + l_2 (cos(θa_i + θp_i), sin(θa_i + θp_i))`,
# is the platform vertex `P + R(φ) c_i` (`c_i`: the vertex in the platform frame). Two scalar equations
# per leg, six in all. Leg 1:

# %%
display(Math(r"\Phi_{1:2}(q) = " + tex(model.Phi[0:2, :]) + r" = 0"))
print(f"Phi: {model.Phi.shape[0]} constraints on {model.q.shape[0]} coordinates "
      f"-> {model.q.shape[0] - model.Phi.shape[0]} degrees of freedom")

# %% [markdown]
# ## Step 4: the full-coordinate mass and Coriolis matrices
#
# Lagrange's equations with multipliers read `M_q q̈ + C_q q̇ = Q + Φ_qᵀ λ`, with `M_q` the Hessian of
# `T` in the velocities and `C_q` built from the Christoffel symbols of `M_q`,
# `C_kj = Σ_i ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i` (the choice that makes `Ṁ_q − 2C_q`
# skew-symmetric, notebook 02). Each leg couples only its own two angles, and the platform block is
# constant, so `M_q` is sparse; its non-zero pattern (1 = entry not identically zero):

# %%
pattern = sp.Matrix(9, 9, lambda r, c: int(model.M_q[r, c] != 0))
display(Math(r"\mathrm{pattern}(M_q) = " + sp.latex(pattern)))
display(Math(r"M_{q,11} = " + tex(model.M_q[0, 0])))
display(Math(r"M_{q,14} = " + tex(model.M_q[0, 3])))
display(Math(r"M_{q}[x, y, \phi] = " + tex(model.M_q[6:9, 6:9])))
display(Math(r"C_{q,14} = " + tex(model.C_q[0, 3])))

# %% [markdown]
# The constraint Jacobian `Φ_q = ∂Φ/∂q` (6 × 9) is what the reduction needs. The two rows of leg 1
# involve only `θa_1`, `θp_1` and the platform pose:

# %%
display(Math(r"\Phi_q[1{:}2,\,:] = " + tex(model.Phi_q[0:2, :])))

# %% [markdown]
# ## Step 5: the reduction to the active joints, and the numbers at the home pose
#
# Every admissible velocity is `q̇ = S(q) θ̇a` with `Φ_q S = 0`: with `Φ_q = [Φ_a  Φ_d]` split into
# the columns of the active and of the six dependent coordinates, `S = [I; −Φ_d⁻¹ Φ_a]`.
# Premultiplying Lagrange's equations by `Sᵀ` removes the multipliers (`Sᵀ Φ_qᵀ = 0`) and leaves
#
# $$M(\theta_a) = S^T M_q S, \qquad C(\theta_a, \dot\theta_a) = S^T (M_q \dot S + C_q S), \qquad
# M \ddot\theta_a + C \dot\theta_a = \tau_a .$$
#
# `SymPyModel` evaluates exactly this with NumPy for one geometry (the paper's Table I robot here).
# At the home pose `X = (0.25, √3/12, 0)` the full coordinates come from the closed-form IK:

# %%
geom = ansmc.Geometry.table_i()
home = np.asarray(geom.home)
sym_model = SymPyModel(geom)
q_home = sym_model.full_coordinates(home)
print("home pose X = (x, y, phi):", home, "(m, m, rad)")
print("q at home (theta_a1..3, theta_p1..3 in rad; x, y in m; phi in rad):\n", q_home)
print(f"loop-closure residual |Phi(q_home)|_max = {np.max(np.abs(sym_model.constraint_residual(q_home))):.2e} m")

# %% [markdown]
# The velocity basis `S` at home (rows: the nine coordinates; columns: a unit rate of each active
# joint). Substituting the numbers into the symbolic `Φ_q` confirms `Φ_q S = 0`:

# %%
S_home = sym_model.S(q_home)
values = {model.params[k]: v for k, v in parameter_values(geom).items()}
Phi_q_home = np.array(model.Phi_q.subs(dict(zip(model.q, q_home))).subs(values).evalf(), dtype=float)
rows = ["dtheta_a1", "dtheta_a2", "dtheta_a3", "dtheta_p1", "dtheta_p2", "dtheta_p3", "dx", "dy", "dphi"]
units = ["rad/s"] * 6 + ["m/s", "m/s", "rad/s"]
print("S at home: response of each coordinate to a unit rate (1 rad/s) of theta_a1, theta_a2, theta_a3")
for name, unit, row in zip(rows, units, S_home):
    print(f"  {name:<10} {'(' + unit + ')':<8} " + "  ".join(f"{v:+.4f}" for v in row))
print(f"max |Phi_q S| at home = {np.max(np.abs(Phi_q_home @ S_home)):.1e} m/rad")

# %% [markdown]
# The reduced matrices at home. `ansmc.Robot` is the user-facing API (default backend: CasADi);
# functions of `θa` find the platform pose by forward kinematics from home. `M` is symmetric positive
# definite; `C` depends on the joint rates, here `θ̇a = (0.3, −0.2, 0.25)` rad/s.

# %%
robot = ansmc.Robot(geom)
theta_home, theta_p_home = robot.ik(home)
M_home = robot.mass_matrix(theta_home)
dtheta = np.array([0.3, -0.2, 0.25])
C_home = robot.coriolis_matrix(theta_home, dtheta)
print("active joint angles at home theta_a (rad):", theta_home)
print("passive joint angles at home theta_p (rad):", theta_p_home)
print("M(theta_home) (kg m^2):\n", M_home)
print("eigenvalues of M (kg m^2):", np.linalg.eigvalsh(M_home))
print(f"S^T M_q S from the SymPy derivation differs by {np.max(np.abs(sym_model.mass_matrix(home) - M_home)):.1e} kg m^2")
print("C(theta_home, dtheta) (kg m^2/s):\n", C_home)
print("Coriolis and centrifugal torque C dtheta (N m):", C_home @ dtheta)

# %% [markdown]
# ## Step 6: the check against the second derivation
#
# `ansmc.derive.casadi_model` builds the same `M` and `C` a different way: legs in `(θa_i, ψ_i)`,
# platform in `X`, closed-form Jacobians instead of the 9 × 9 matrices. It is the form the C code is
# generated from. `Robot(backend="numpy")` evaluates the SymPy derivation of this notebook,
# `Robot(backend="casadi")` the other one. They agree entry by entry, `C` included (not just `C θ̇a`),
# on random poses and rates across the workspace:

# %%
robot_numpy = ansmc.Robot(geom, backend="numpy")
robot_casadi = ansmc.Robot(geom, backend="casadi")
rng = np.random.default_rng(0)
poses = kinematics.sample_workspace(geom, 20, rng)
err_M, err_C = 0.0, 0.0
for X in poses:
    theta_a = robot_casadi.ik(X)[0]
    v = rng.normal(0.0, 1.0, 3)
    M_a, M_b = robot_numpy.mass_matrix(theta_a, X=X), robot_casadi.mass_matrix(theta_a, X=X)
    C_a, C_b = robot_numpy.coriolis_matrix(theta_a, v, X=X), robot_casadi.coriolis_matrix(theta_a, v, X=X)
    err_M = max(err_M, np.max(np.abs(M_a - M_b)) / np.max(np.abs(M_b)))
    err_C = max(err_C, np.max(np.abs(C_a - C_b)) / np.max(np.abs(C_b)))
print(f"{len(poses)} random poses: max relative difference numpy vs casadi: M {err_M:.1e}, C {err_C:.1e}")
assert err_M < 1e-12 and err_C < 1e-12

# %% [markdown]
# ## Step 7: the robot at a few poses
#
# The drawing uses only the inverse kinematics and the geometry: `B_i = A_i + l_1 (cos θa_i, sin θa_i)`,
# `C_i = B_i + l_2 (cos(θa_i + θp_i), sin(θa_i + θp_i))`. The platform triangle is drawn from the pose,
# `P + R(φ) c_i`, so that each leg ending on its vertex is the loop closure `Φ = 0` made visible
# (the largest gap is printed).

# %%
def leg_points(geom, X):
    """A_i, B_i, C_i of the three legs for pose X (each (3, 2), m), from the closed-form IK."""
    theta_a, theta_p = kinematics.ik(geom, X)
    A = np.asarray(geom.base)
    B = A + geom.active_link.length * np.c_[np.cos(theta_a), np.sin(theta_a)]
    C = B + geom.passive_link.length * np.c_[np.cos(theta_a + theta_p), np.sin(theta_a + theta_p)]
    return A, B, C


def platform_vertices(geom, X):
    """P + R(phi) c_i, (3, 2), m."""
    c, s = np.cos(X[2]), np.sin(X[2])
    return np.asarray(X[:2]) + np.asarray(geom.vertex_offsets()) @ np.array([[c, s], [-s, c]])


def draw_robot(ax, geom, X, color):
    A, B, C = leg_points(geom, X)
    for i in range(3):
        ax.plot(*np.c_[A[i], B[i]], color=color, lw=3, solid_capstyle="round")     # active link
        ax.plot(*np.c_[B[i], C[i]], color=color, lw=1.8, alpha=0.8)                # passive link
    ax.plot(*B.T, "o", color=color, ms=4)
    vertices = platform_vertices(geom, X)
    ax.fill(*vertices.T, color=color, alpha=0.35)
    ax.plot(X[0], X[1], "+", color=color, ms=8)
    return float(np.max(np.abs(vertices - C)))


poses = {
    "home": home,
    "x + 3 cm (start of the circle)": home + [0.03, 0.0, 0.0],
    "y + 3 cm, phi = +15 deg": home + [0.0, 0.03, np.radians(15.0)],
    "x - 4 cm, y - 2 cm, phi = -20 deg": home + [-0.04, -0.02, np.radians(-20.0)],
}
fig, axes = plt.subplots(1, len(poses), figsize=(16, 4.4), sharey=True)
base = np.asarray(geom.base)
for ax, (label, X), color in zip(axes, poses.items(), ["C0", "C1", "C2", "C3"]):
    ax.fill(*base.T, fill=False, ls="--", color="grey")
    ax.plot(*base.T, "ks", ms=6)
    gap = draw_robot(ax, geom, np.asarray(X), color)
    ax.set_title(f"{label}\n|C_i(leg) - C_i(platform)| = {gap:.0e} m", fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
axes[0].set_ylabel("y (m)")
fig.suptitle("Table I robot: active links (thick), passive links (thin), platform (filled), base A_i (squares)")
fig.savefig(OUT / "poses.png", dpi=110)
plt.show()

# %% [markdown]
# ## What to take away
#
# * The derivation is the physics written once, symbolically in every geometry parameter; the numbers
#   enter only at evaluation (`parameter_values(geom)`), so the same derivation serves every robot file.
# * The reduction needs nothing but `S` with `Φ_q S = 0`; with the Christoffel `C_q` it keeps
#   `Ṁ − 2C` skew-symmetric, which the controller's stability proof relies on: that is notebook 02.
# * Two independent derivations agree to rounding; `ansmc verify` and the tests check the same thing
#   on 1000 states, and against Pinocchio and MuJoCo.
