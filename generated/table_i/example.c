/*
 * example.c: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc codegen [--geometry FILE]`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 *
 * Calls the model functions the way an application does; build and run: make check.
 */

#include "ansmc_model.h"

/* The real type of the headers included: the same program builds in both precisions. */
typedef ANSMC_TABLE_I_REAL real;

/* Largest |a[i] - b[i]| / max(|b[i]|, 1). */
static real max_error(const real* a, const real* b, int n) {
  real worst = 0;
  int i;
  for (i = 0; i < n; ++i) {
    real d = a[i] - b[i], scale = b[i] < 0 ? -b[i] : b[i];
    d = d < 0 ? -d : d;
    d = scale > 1 ? d / scale : d;
    worst = d > worst ? d : worst;
  }
  return worst;
}

int main(void) {
  /* The home pose (x, y, phi) in m, m, rad, and a start 1 cm and 0.05 rad away. */
  const real X_home[3] = {(real)0.25, (real)0.14433756729740643, (real)0.0};
  const real X_guess[3] = {(real)0.26, (real)0.13433756729740642, (real)0.05};
  const real dtheta_a[3] = {(real)0.5, (real)-0.3, (real)0.2};   /* rad/s */
  const real tau[3] = {(real)0.1, (real)-0.2, (real)0.05};       /* N m */
  const real tol = (real)1e-4;
  real theta_a[3], theta_p[3], X[3], residual, M[9], Mt[9], ddtheta_a[3], tau_back[3];
  int i, j;

  /* Inverse kinematics of the home pose, then forward kinematics back from X_guess. */
  {
    const real* arg[ansmc_table_i_ik_SZ_ARG] = {X_home};
    real* res[ansmc_table_i_ik_SZ_RES] = {theta_a, theta_p};
    if (ansmc_table_i_ik(arg, res, 0, 0, 0)) return 1;
  }
  {
    const real* arg[ansmc_table_i_fk_SZ_ARG] = {theta_a, X_guess};
    real* res[ansmc_table_i_fk_SZ_RES] = {X, &residual};
    if (ansmc_table_i_fk(arg, res, 0, 0, 0)) return 1;
  }
  if (residual > tol || max_error(X, X_home, 3) > tol) return 2;

  /* The mass matrix (column-major: M[i + 3*j] is M_ij) is symmetric. */
  {
    const real* arg[ansmc_table_i_mass_matrix_SZ_ARG] = {X};
    real* res[ansmc_table_i_mass_matrix_SZ_RES] = {M};
    if (ansmc_table_i_mass_matrix(arg, res, 0, 0, 0)) return 1;
  }
  for (i = 0; i < 3; ++i)
    for (j = 0; j < 3; ++j) Mt[i + 3 * j] = M[j + 3 * i];
  if (max_error(Mt, M, 9) > tol || M[0] <= 0) return 3;

  /* Inverse dynamics undoes forward dynamics. */
  {
    const real* arg[ansmc_table_i_forward_dynamics_SZ_ARG] = {X, dtheta_a, tau};
    real* res[ansmc_table_i_forward_dynamics_SZ_RES] = {ddtheta_a};
    if (ansmc_table_i_forward_dynamics(arg, res, 0, 0, 0)) return 1;
  }
  {
    const real* arg[ansmc_table_i_inverse_dynamics_SZ_ARG] = {X, dtheta_a, ddtheta_a};
    real* res[ansmc_table_i_inverse_dynamics_SZ_RES] = {tau_back};
    if (ansmc_table_i_inverse_dynamics(arg, res, 0, 0, 0)) return 1;
  }
  return max_error(tau_back, tau, 3) > tol ? 4 : 0;
}
