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
# # 2. Why `Ṁ − 2C` is skew, and whether the paper's Lyapunov proof holds
#
# The stability proof of the proposed controller (paper, eqs. 21-28) rests on one property of the
# robot's model, `sᵀ(Ṁ − 2C)s = 0` for every vector `s`, and on the adaptive laws (19)-(20). In this
# notebook you will see:
#
# 1. **why** `Ṁ − 2C` is skew-symmetric for the Christoffel choice of `C`, in full coordinates and after
#    the reduction to the active joints, proved by SymPy (`ansmc.derive.prove_skew_symmetry`);
# 2. the **numeric check** on the model the controllers use (`ansmc.verify.skew_check`), a hands-on
#    finite-difference version, and why the property belongs to the *choice* of `C`;
# 3. the **proof of eqs. 21-28 walked through**, with the paper's typos pointed out and checked with
#    numbers (conventions §4, §6, §8): the Gaussian's missing minus sign, the order `Φσsᵀ`, the shapes in
#    `tr(W̃ᵀΦ⁻¹W̃)`, and `M̂` written where `dM̂/dt` is meant;
# 4. the **Lyapunov monitor** on a 4 s run of the proposed controller
#    (`ansmc.analysis.lyapunov_monitor`): where `V̇ > 0`, which term causes it, and why;
# 5. the same monitor on a run where the proof's assumptions are made true.
#
# Units: `s` in rad/s, torques in N m, `V` in J, `V̇` in W. Run time: about 10 s.

# %%
import os
import time
from pathlib import Path

import casadi as ca
import numpy as np
import sympy as sp
from IPython.display import Image, Math, display

import ansmc
from ansmc import kinematics
from ansmc.analysis import lyapunov_monitor, write_lyapunov
from ansmc.controllers import RBFParams, default_gains, sigma_numpy, weight_rate, with_overrides
from ansmc.derive import derive, prove_skew_symmetry
from ansmc.sim import PlantOptions, Scenario
from ansmc.verify import skew_check

HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
OUT = Path(os.environ.get("ANSMC_NOTEBOOK_OUTPUT", HERE / "_output")) / "02_skew_and_lyapunov"
OUT.mkdir(parents=True, exist_ok=True)
np.set_printoptions(precision=4, linewidth=110)
geom = ansmc.Geometry.table_i()
robot = ansmc.Robot(geom)
print(f"ansmc {ansmc.__version__}; robot {geom.name!r}; outputs go to {OUT}")

# %% [markdown]
# ## Step 1: why `Ṁ − 2C` is skew
#
# In full coordinates `q` (notebook 01), `C_q` is built from the Christoffel symbols of `M_q`:
# `(C_q)_kj = Σ_i ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i`. Since `(Ṁ_q)_kj = Σ_i ∂M_kj/∂q_i q̇_i`,
#
# $$\big(\dot M_q - 2 C_q\big)_{kj} = \sum_i \Big(\frac{\partial M_{ij}}{\partial q_k}
#   - \frac{\partial M_{ki}}{\partial q_j}\Big)\dot q_i ,$$
#
# which changes sign when `k` and `j` are swapped (`M_q` is symmetric): **identity 1**, `K_q + K_qᵀ = 0`
# with `K_q = Ṁ_q − 2C_q`.
#
# The reduction `M = SᵀM_qS`, `C = Sᵀ(M_qṠ + C_qS)` keeps it. Differentiating `M` and collecting terms
# gives, for **any** time-varying `S(t)`, **identity 2**:
#
# $$\dot M - 2C = S^T K_q S + \big(\dot S^T M_q S - S^T M_q \dot S\big),$$
#
# a sum of two skew matrices (the second is `N − Nᵀ`). `prove_skew_symmetry()` has SymPy expand both
# identities to the zero matrix, with `S` a 9 × 3 matrix of undefined functions of time (so nothing
# about the robot's own `S` is assumed). The certificate:

# %%
t0 = time.perf_counter()
cert = prove_skew_symmetry()
print(f"prove_skew_symmetry(): {time.perf_counter() - t0:.1f} s")
print(f"  identity 1, K_q + K_q^T expands to zero (full coordinates):      {cert.full_symmetric_part_is_zero}")
print(f"  identity 2, the reduction formula holds for a generic S(t):      {cert.reduction_identity_holds}")
print(f"  reduced (dM/dt - 2C) + (dM/dt - 2C)^T expands to zero:           {cert.reduced_symmetric_part_is_zero}")
assert cert.holds

# %% [markdown]
# Two entries of `K_q` show the antisymmetry: the coupling of leg 1's active and passive angles
# (`θ_{a1}`, `θ_{p1}`, rows and columns 1 and 4) is the same expression with opposite signs.
# The rates are shown as `\dot θ`.

# %%
model = derive()
rename = {dq: sp.Symbol(r"\dot\theta_{%s}" % str(q.func)[6:]) for q, dq in zip(model.q[:6], model.dq[:6])}
rename |= {q: sp.Symbol(r"\theta_{%s}" % str(q.func)[6:]) for q in model.q[:6]}
K14, K41 = (sp.factor(cert.K_q[r, c].subs(rename)) for r, c in ((0, 3), (3, 0)))
display(Math(r"(K_q)_{14} = " + sp.latex(K14)))
display(Math(r"(K_q)_{41} = " + sp.latex(K41)))
nonzero = sum(1 for e in cert.K_q if e != 0)
print(f"K_q has {nonzero} of 81 entries not identically zero; its diagonal is {list(cert.K_q.diagonal())}")

# %% [markdown]
# ## Step 2: the numeric check, and why it is a property of the choice of `C`
#
# `skew_check` measures `max |sym(Ṁ − 2C)| / max |Ṁ − 2C|` on the CasADi model (the one the
# controllers and the generated C use) over 1000 random workspace states, `Ṁ` by forward-mode
# automatic differentiation. Rounding level means skew:

# %%
check = skew_check(geom)
print(f"{check.name}: {check.value:.2e} (threshold {check.threshold:g}, passed: {check.passed})")
print(f"  what: {check.detail}")

# %% [markdown]
# The same by hand with the public `Robot` API: at one state, `Ṁ` by a central difference of
# `M(X(t))` along the platform velocity `Ẋ` that the joint rates produce. The difference has an
# `O(h²)` error, so the symmetric part is small (not rounding-small) compared with `Ṁ − 2C` itself,
# and the quadratic form `sᵀ(Ṁ − 2C)s` for random `s` is as small.

# %%
X = np.asarray(geom.home) + np.array([0.02, -0.01, 0.1])
theta = robot.ik(X)[0]
dtheta = np.array([0.8, -0.5, 0.3])                          # rad/s
dX = kinematics.velocity_map(geom, X, dtheta)                # m/s, m/s, rad/s
h = 1e-5                                                     # s
M_plus = robot.mass_matrix(robot.ik(X + h * dX)[0], X=X + h * dX)
M_minus = robot.mass_matrix(robot.ik(X - h * dX)[0], X=X - h * dX)
dM = (M_plus - M_minus) / (2 * h)
K = dM - 2 * robot.coriolis_matrix(theta, dtheta, X=X)
sym = 0.5 * (K + K.T)
print("dM/dt - 2C at this state (kg m^2/s):\n", K)
print(f"max |sym part| / max |dM/dt - 2C| = {np.max(np.abs(sym)) / np.max(np.abs(K)):.1e} (central difference, h = {h:g} s)")
s_random = np.random.default_rng(1).normal(size=(5, 3))
print("s^T (dM/dt - 2C) s for 5 random s in rad/s (W):", np.einsum("ki,ij,kj->k", s_random, K, s_random))

# %% [markdown]
# Only `C θ̇a` is fixed by the dynamics; `C` itself is a choice (conventions §4). Adding any `N` with
# `N θ̇a = 0` gives a model with identical motion, `M θ̈ + (C + N) θ̇ = τ`, but `Ṁ − 2(C + N)` is no longer
# skew. The proof needs the Christoffel (or projected Christoffel) choice, which `ansmc` uses:

# %%
w = np.cross(dtheta, [0.0, 0.0, 1.0])                        # w ⟂ dtheta
N = np.outer([1.0, 2.0, -1.0], w) * 0.01                     # N dtheta = 0, kg m^2/s
C_alt = robot.coriolis_matrix(theta, dtheta, X=X) + N
K_alt = dM - 2 * C_alt
print(f"|N dtheta| = {np.linalg.norm(N @ dtheta):.1e} N m: the same torques")
print(f"max |sym(dM/dt - 2C_alt)| / max |dM/dt - 2C_alt| = {np.max(np.abs(K_alt + K_alt.T)) / 2 / np.max(np.abs(K_alt)):.2f}: not skew")

# %% [markdown]
# ## Step 3: the proof of eqs. 21-28, walked through
#
# The proposed controller (eq. 18) is `τ = M̂(θ̈d + B) + ĈA + f̂ + diag(K̂) sgn(s) + Hs` with the network
# output `f̂ = Ŵᵀσ(x)`, `x = [e; ė]`. With the plant (3) and `f = ΔM θ̈ + ΔC θ̇ + F_a + ϱ` the sliding
# variable obeys (eq. 25)
#
# $$\hat M \dot s = -\hat C s + \tilde W^T \sigma + \zeta - \mathrm{diag}(\hat K)\,\mathrm{sgn}(s) - H s,
# \qquad \tilde W = W^* - \hat W,$$
#
# where `f = W*ᵀσ + ζ` is the ideal network with residual `|ζ_i| ≤ ζ_Ni`. The paper then takes
# (eq. 23, corrected below) `V = ½sᵀM̂s + ½tr(W̃Φ⁻¹W̃ᵀ) + ½K̃ᵀγ⁻¹K̃`, `K̃ = ζ_N − K̂`. Four typos are in
# the way of checking this; each is tested with numbers here.
#
# ### Typo 1, eq. 15: the Gaussian has lost its minus sign
#
# The paper writes `σ_j = exp(‖x − z_j‖² / b_j²)`. That is not a radial basis function: it *grows* away
# from its centre, without bound. The network is `σ_j = exp(−‖x − z_j‖² / b²)` (conventions §6), values in
# `(0, 1]`. With Table II's `b = 5` and centres `z_j = 0.5·(−1.5 … 1.5)` in all six inputs:

# %%
rbf = RBFParams()
centres = np.asarray(rbf.centers)
for label, x in [("x = 0 (on the trajectory)", np.zeros(6)),
                 ("x = [e; de] = 1 in every component", np.ones(6)),
                 ("x = 10 in every component (far off)", 10 * np.ones(6))]:
    ours = sigma_numpy(x, rbf)
    as_printed = np.exp(np.sum((x[None, :] - centres[:, None]) ** 2, axis=1) / rbf.width ** 2)
    print(f"{label:<38} sigma (ansmc): max {ours.max():.3g}, min {ours.min():.3g}  |  "
          f"as printed: max {as_printed.max():.3g}")

# %% [markdown]
# ### Typo 2, eq. 20: `Ŵ̇ = Φσsᵀ` does not type-check
#
# `Ŵ` is `L × 3` (7 × 3), `σ` is `7 × 1`, `s` is `3 × 1` and `Φ = diag(Φ_1, Φ_2, Φ_3)` is `3 × 3`, so
# `Φσ` is `(3 × 3)(7 × 1)`: undefined. The law that makes the proof work (see typo 3) is
# `Ŵ̇ = σsᵀΦ` (7 × 3). With Table II's `Φ = 500 I` both readings give `500 σsᵀ`, so the paper's numbers
# are not affected. `ansmc.controllers.weight_rate` implements `σsᵀΦ`:

# %%
rng = np.random.default_rng(2)
sig, s = rng.random((7, 1)), rng.normal(size=(3, 1))
Phi = np.diag([100.0, 500.0, 2500.0])                        # a non-scalar Phi, N m/rad
try:
    Phi @ sig @ s.T
except ValueError as err:
    print("Phi sigma s^T as printed:", err)
W_dot = weight_rate(ca.DM(sig), ca.DM(s), RBFParams(Phi=(100.0, 500.0, 2500.0))).full()
print("weight_rate(sigma, s) has shape", W_dot.shape, "and equals sigma s^T Phi:",
      np.allclose(W_dot, sig @ s.T @ Phi))

# %% [markdown]
# ### Typo 3, eqs. 23-26: `tr(W̃ᵀΦ⁻¹W̃)` has the wrong shapes
#
# `W̃ᵀΦ⁻¹` is `(3 × 7)(3 × 3)`: undefined. The term is `½tr(W̃Φ⁻¹W̃ᵀ)` (conventions §8). Its rate, with
# `dW̃/dt = −Ŵ̇` (`W*` is constant) and the law `Ŵ̇ = σsᵀΦ`, is
# `−tr(W̃Φ⁻¹Ŵ̇ᵀ) = −tr(W̃Φ⁻¹Φsσᵀ) = −sᵀW̃ᵀσ`: it cancels the term `sᵀW̃ᵀσ` that `sᵀM̂ṡ` brings from
# eq. 25, for any positive diagonal `Φ`. Checked with random matrices and the non-scalar `Φ` above:

# %%
W_tilde = rng.normal(size=(7, 3))                            # W* - W_hat, N m
weight_term_rate = -np.trace(W_tilde @ np.linalg.inv(Phi) @ W_dot.T)
from_eq25 = (s.T @ W_tilde.T @ sig).item()
print(f"d/dt 1/2 tr(W~ Phi^-1 W~^T) = {weight_term_rate:+.6f} W;  s^T W~^T sigma = {from_eq25:+.6f} W;  "
      f"sum = {weight_term_rate + from_eq25:.1e} W")

# %% [markdown]
# ### Typo 4, eqs. 26-28: `M̂` where `dM̂/dt` is meant
#
# Differentiating `½sᵀM̂s` gives `sᵀM̂ṡ + ½sᵀ(dM̂/dt)s` (eq. 24 has it right). Eq. 26 then writes
# `½sᵀM̂s`, eq. 27 `Ṁ`, and the text before eq. 28 claims `sᵀ(M̂ − 2Ĉ)s = 0`. Read literally that is
# false: `M̂` is positive definite, so `sᵀM̂s > 0`, and nothing cancels it. What holds is
# `sᵀ(dM̂/dt − 2Ĉ)s = 0` (conventions §4), because `M̂ = 0.9 M` and `Ĉ = 0.9 C` make `dM̂/dt − 2Ĉ = 0.9 (Ṁ − 2C)`
# skew. At the state of step 2:

# %%
M_hat, C_hat, dM_hat = 0.9 * robot.mass_matrix(theta, X=X), 0.9 * robot.coriolis_matrix(theta, dtheta, X=X), 0.9 * dM
s = np.array([0.3, -0.1, 0.2])                               # rad/s
print(f"s^T (M_hat - 2 C_hat) s     = {s @ (M_hat - 2 * C_hat) @ s:+.3e} J  (as printed: not zero)")
print(f"s^T (dM_hat/dt - 2 C_hat) s = {s @ (dM_hat - 2 * C_hat) @ s:+.3e} W    (as meant: zero up to the "
      "finite difference)")

# %% [markdown]
# ### The step from eq. 27 to eq. 28, and what it needs
#
# With the corrections, the terms of `V̇` are (the monitor below splits `V̇` exactly so):
#
# $$\dot V = \underbrace{\tfrac12 s^T(\dot{\hat M} - 2\hat C)s}_{\text{skew}=0}
#   + \underbrace{s^T\zeta}_{\text{residual}}
#   \underbrace{-\hat K^T|s|}_{\text{switching}} \underbrace{-\,s^T H s}_{\text{damping}}
#   + \underbrace{s^T\tilde W^T\sigma - \mathrm{tr}(\tilde W\Phi^{-1}\dot{\hat W}^T)}_{\text{weights}=0}
#   \underbrace{-\,\tilde K^T\gamma^{-1}\dot{\hat K}}_{\text{gain}} .$$
#
# Eq. 28 follows only if `dK̂_i/dt = γ_i|s_i|` for every joint: then the gain term is `−(ζ_N − K̂)ᵀ|s|`,
# the switching and gain terms add up to `−ζ_Nᵀ|s|`, and `V̇ ≤ Σ(|ζ_i| − ζ_Ni)|s_i| − sᵀHs ≤ 0` (the paper
# writes `(ζ_i − ζ_Ni)|s|`, without the index on `s` and the absolute value on `ζ`). But the adaptive law
# (19) has a **dead zone**: `dK̂_i/dt = 0` while `|s_i| ≤ λ_i`, with `λ = 2` rad/s in Table II. There the
# gain term is 0 and `V̇ = sᵀζ − K̂ᵀ|s| − sᵀHs`, which is `≤ 0` only if `K̂_i ≥ |ζ_i|`. With `K̂(0) = 0`
# nothing makes that true. The monitor measures what happens.
#
# ## Step 4: the Lyapunov monitor on a run of the proposed controller
#
# `lyapunov_monitor(geom, scenario)` simulates the paper's scenario (friction, 10 % model error; the
# disturbance would start at 8 s, after this 4 s run), fits `W*` as the least-squares fit of the true
# lumped uncertainty `f` on `σ(x(t))`, takes `ζ_N` as the largest residual per joint, evaluates `V` and
# `V̇` (by automatic differentiation along the closed loop) at every 1 ms sample, and splits `V̇` into
# the terms above.

# %%
t0 = time.perf_counter()
report = lyapunov_monitor(geom, Scenario(controller="ansmc_itsm", duration=4.0))
summary = report.summary()
print(f"lyapunov_monitor: {time.perf_counter() - t0:.1f} s for {report.t.size} samples")
print(f"samples with dV/dt <= tol ({summary['tol']:g} W):   {summary['fraction_vdot_nonpositive']:.1%}")
print(f"steps over which V does not rise:       {summary['fraction_step_nonincreasing']:.1%}")
print(f"intervals with dV/dt > tol:              {summary['n_violations']}, "
      f"{summary['violation_time']:.2f} s in all; dominant term: {summary['dominant_terms']}")
print(f"V(0) = {summary['V0']:.4g} J, V(4 s) = {summary['V_end']:.4g} J, max dV/dt = {summary['V_dot_max']:.3g} W "
      f"at t = {summary['t_V_dot_max']:.3f} s")
print("zeta_N, bound of the network residual (N m):", np.round(summary["zeta_N"], 3))
print("max K_hat over the run (N m):              ", np.round(summary["K_hat_max"], 6))
print("max |s| after t = 1 s (rad/s):             ", np.round(summary["s_abs_max_after_reaching"], 4),
      f"vs the dead zone lambda = {summary['dead_zone']['lambda']}")
print(f"fraction of samples inside the dead zone:   {summary['dead_zone']['fraction_inside']:.1%}")
print(f"skew term, max |s^T(dM_hat/dt - 2C_hat)s| / (|s|^2 |dM_hat/dt|): {summary['skew_term_max_rel']:.0e}")
print("RMS of the dV/dt terms after t = 1 s (W):")
for term, value in summary["rate_terms_rms_after_reaching"].items():
    print(f"   {term:<15} {value:.3e}")

# %% [markdown]
# The first few intervals where `V̇ > 0`, each with the term that dominates it (its mean over the
# interval is the largest positive one):

# %%
for v in report.violations[:5]:
    print(f"t = {v.start:.3f} … {v.end:.3f} s: dominant {v.dominant!r}, peak dV/dt = {v.peak:.2e} W, "
          f"mean residual {v.mean_terms['residual']:+.2e} W, damping {v.mean_terms['damping']:+.2e} W, "
          f"switching {v.mean_terms['switching']:+.2e} W")

# %% [markdown]
# What the numbers say: the two terms the corrected proof cancels do cancel (skew and weights at
# rounding level), but `|s|` never leaves the dead zone, so `K̂` stays at 0 and cannot dominate the
# residual `sᵀζ`; `V̇ > 0` on about half of the samples, every time because of the residual. The proof's
# step from (27) to (28) does not apply to the paper's own gains. (Tracking is still excellent; the
# controller just is not doing what the proof says: the network and `Hs` do the work.)
#
# The figure shows `V` and its terms, `V̇` with the intervals where it is positive shaded, and the
# non-vanishing terms of eq. 27. `write_lyapunov` stores the report as `lyapunov.json` and draws the figure
# (`ansmc.analysis.lyapunov_figure`) as `lyapunov_ansmc_itsm.png`.

# %%
written = write_lyapunov({"ansmc_itsm": report}, OUT)
print("written:", ", ".join(p.name for p in written))
display(Image(filename=str(OUT / "lyapunov_ansmc_itsm.png"), width=900))

# %% [markdown]
# ## Step 5: when the assumptions are made true
#
# Switch the disturbance off and start the adaptive gain above the residual bound, `K̂(0) = 10` N m
# (`ζ_N` is a few N m here). Now `K̂ ≥ |ζ|` holds inside the dead zone and the corrected eq. 27 gives
# `V̇ ≤ 0` at every sample, as the tests also assert:

# %%
gains = with_overrides(default_gains("ansmc_itsm"), {"adapt.K0": "10"})
assumed = lyapunov_monitor(geom, Scenario(controller="ansmc_itsm", gains=gains, duration=3.0,
                                          plant=PlantOptions(disturbance=False)))
print(f"K_hat(0) = {gains.adapt.K0} N m, zeta_N = {np.round(assumed.zeta_N, 2)} N m")
print(f"samples with dV/dt <= tol: {assumed.fraction_nonpositive:.1%}; intervals with dV/dt > tol: "
      f"{len(assumed.violations)}; max dV/dt = {assumed.V_dot.max():.3g} W")

# %% [markdown]
# ## What to take away
#
# * `Ṁ − 2C` is skew for this closed-chain robot because `C` is the projected Christoffel matrix;
#   SymPy proves it for any `S(t)` and the CasADi model shows it to rounding. Another `C` with the same
#   `C θ̇` would break the proof.
# * Four typos stand between the printed proof and a checkable one; with them fixed, the weight term
#   cancels exactly as claimed.
# * The printed conclusion `V̇ ≤ 0` needs the adaptive gain to grow with `|s|`, which the dead zone
#   `λ = 2` of Table II prevents; the monitor shows `V̇ > 0` on about half the samples, driven by the
#   network residual, and `V̇ ≤ 0` everywhere once `K̂ ≥ ζ_N` is made true.
