/*
 * ansmc_lyapunov_monitor.h: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc codegen [--geometry FILE]`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 * Precision: double (casadi_real = double, casadi_int = int).
 *
 * Group 'lyapunov_monitor': ansmc_table_i_sliding_energy, ansmc_table_i_sliding_energy_rate, ansmc_table_i_certificate_check.
 *
 * Calling convention (CasADi's), for every function f below:
 *   int f(const double** arg, double** res, int* iw, double* w, int mem);
 * arg[i] points to input i and res[i] to output i, each a dense array; matrices are
 * column-major (M[i + 3*j] is M_ij). A NULL arg[i] reads as zeros; a NULL res[i] is not
 * written. No output may overlap an input or another output (the code writes outputs while it
 * still reads inputs: xc and xc_next must be distinct buffers, for instance). arg and res have
 * room for f_SZ_ARG and f_SZ_RES pointers; iw and w are caller-owned
 * work arrays of f_SZ_IW ints and f_SZ_W reals. mem: pass 0.
 * Returns a status, ANSMC_STATUS_OK (0) on success (codes below). Each f checks, in order:
 * its inputs finite; an input X (platform pose; not fk_step's iterate) reachable and clear
 * of both singularities; fk's residual at most ANSMC_FK_TOLERANCE; its outputs finite. When
 * the inputs are rejected nothing is evaluated and every output is NaN; otherwise the
 * outputs are as computed.
 * No heap, no mutable static state: reentrant, and safe to call from an interrupt.
 */
#ifndef ANSMC_TABLE_I_LYAPUNOV_MONITOR_DOUBLE_H
#define ANSMC_TABLE_I_LYAPUNOV_MONITOR_DOUBLE_H

#ifdef __cplusplus
extern "C" {
#endif

/* The real type of this build. One translation unit sees one precision. */
#ifdef ANSMC_TABLE_I_FLOAT
#error "ansmc_lyapunov_monitor.h (double) included together with a float header of table_i"
#endif
#define ANSMC_TABLE_I_DOUBLE 1
#define ANSMC_TABLE_I_REAL double

/* The ansmc version that generated this file and the content hash of the robot's geometry. */
#ifndef ANSMC_TABLE_I_VERSION
#define ANSMC_TABLE_I_VERSION "0.1.0"
#define ANSMC_TABLE_I_GEOMETRY_SHA256 "89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331"
#endif

/*
 * Status of every generated function (its return value). Shared by all groups and
 * robots of one precision: defined once, whichever header comes first.
 *   0 ANSMC_STATUS_OK: success: every output written and finite.
 *   1 ANSMC_STATUS_NONFINITE_INPUT: an input holds NaN or an infinity: not evaluated, outputs set to NaN.
 *   2 ANSMC_STATUS_UNREACHABLE: the pose X is outside the workspace (a leg's cos theta_p is outside [-1, 1]): not evaluated, outputs set to NaN.
 *   3 ANSMC_STATUS_SINGULAR: the pose X is near a singularity (a leg's |sin theta_p| < ANSMC_SERIAL_THRESHOLD, or the parallel measure < ANSMC_PARALLEL_THRESHOLD): not evaluated, outputs set to NaN.
 *   4 ANSMC_STATUS_FK_NOT_CONVERGED: forward kinematics did not converge (residual > ANSMC_FK_TOLERANCE or not finite): outputs as computed, X is not a solution.
 *   5 ANSMC_STATUS_NONFINITE_OUTPUT: an output is NaN or infinite (overflow, or a state outside the model's domain): outputs as computed.
 * Thresholds: those of ansmc.kinematics.check_pose; ANSMC_FK_TOLERANCE in rad.
 */
#ifndef ANSMC_STATUS_H
#define ANSMC_STATUS_H
#define ANSMC_STATUS_OK 0
#define ANSMC_STATUS_NONFINITE_INPUT 1
#define ANSMC_STATUS_UNREACHABLE 2
#define ANSMC_STATUS_SINGULAR 3
#define ANSMC_STATUS_FK_NOT_CONVERGED 4
#define ANSMC_STATUS_NONFINITE_OUTPUT 5
#define ANSMC_SERIAL_THRESHOLD 0.1
#define ANSMC_PARALLEL_THRESHOLD 0.05
#define ANSMC_FK_TOLERANCE 1e-09

/* The pose check of ansmc.kinematics.check_pose on the margins of a pose (pose_margins):
   ANSMC_STATUS_OK, ANSMC_STATUS_UNREACHABLE or ANSMC_STATUS_SINGULAR (NaN: UNREACHABLE). */
static inline int ansmc_pose_status(const double cos_p[3], double parallel) {
  int i;
  for (i = 0; i < 3; ++i) {
    if (!(cos_p[i] >= -1 && cos_p[i] <= 1)) return ANSMC_STATUS_UNREACHABLE;
  }
  for (i = 0; i < 3; ++i) {
    if (1 - cos_p[i] * cos_p[i] < ANSMC_SERIAL_THRESHOLD * ANSMC_SERIAL_THRESHOLD) return ANSMC_STATUS_SINGULAR;
  }
  return parallel >= ANSMC_PARALLEL_THRESHOLD ? ANSMC_STATUS_OK : ANSMC_STATUS_SINGULAR;
}

/* A constant string naming a status ("ANSMC_STATUS_SINGULAR: ..."). */
static inline const char* ansmc_status_string(int status) {
  switch (status) {
    case ANSMC_STATUS_OK: return "ANSMC_STATUS_OK: success: every output written and finite";
    case ANSMC_STATUS_NONFINITE_INPUT: return "ANSMC_STATUS_NONFINITE_INPUT: an input holds NaN or an infinity: not evaluated, outputs set to NaN";
    case ANSMC_STATUS_UNREACHABLE: return "ANSMC_STATUS_UNREACHABLE: the pose X is outside the workspace (a leg's cos theta_p is outside [-1, 1]): not evaluated, outputs set to NaN";
    case ANSMC_STATUS_SINGULAR: return "ANSMC_STATUS_SINGULAR: the pose X is near a singularity (a leg's |sin theta_p| < ANSMC_SERIAL_THRESHOLD, or the parallel measure < ANSMC_PARALLEL_THRESHOLD): not evaluated, outputs set to NaN";
    case ANSMC_STATUS_FK_NOT_CONVERGED: return "ANSMC_STATUS_FK_NOT_CONVERGED: forward kinematics did not converge (residual > ANSMC_FK_TOLERANCE or not finite): outputs as computed, X is not a solution";
    case ANSMC_STATUS_NONFINITE_OUTPUT: return "ANSMC_STATUS_NONFINITE_OUTPUT: an output is NaN or infinite (overflow, or a state outside the model's domain): outputs as computed";
    default: return "unknown status";
  }
}
#endif /* ANSMC_STATUS_H */

/* The CasADi version, and sizeof(casadi_int), sizeof(casadi_real) of this file. */
void ansmc_table_i_lyapunov_monitor_casadi_version(int* major, int* minor, int* patch);
int ansmc_table_i_lyapunov_monitor_casadi_int_size(void);
int ansmc_table_i_lyapunov_monitor_casadi_real_size(void);

/*
 * ansmc_table_i_sliding_energy: the measurable Lyapunov term V_s = 1/2 s' M_hat s (eq. 23).
 *
 *   arg[0] s          3x1   sliding variable [rad/s]
 *   arg[1] M_hat      3x3   the controller's mass matrix [kg m^2, column-major]
 *   res[0] V_s        1x1   sliding energy 1/2 s' M_hat s [J]
 *
 * Work: SZ_ARG 2, SZ_RES 1, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 27 = 27 arithmetic (8 add, 19 mul) + 0 math + 0 other.
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_sliding_energy_SZ_ARG 2
#define ansmc_table_i_sliding_energy_SZ_RES 1
#define ansmc_table_i_sliding_energy_SZ_IW 0
#define ansmc_table_i_sliding_energy_SZ_W 0
int ansmc_table_i_sliding_energy(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_sliding_energy_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_sliding_energy_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_sliding_energy_n_in(void);
int ansmc_table_i_sliding_energy_n_out(void);
const char* ansmc_table_i_sliding_energy_name_in(int i);
const char* ansmc_table_i_sliding_energy_name_out(int i);
const int* ansmc_table_i_sliding_energy_sparsity_in(int i);
const int* ansmc_table_i_sliding_energy_sparsity_out(int i);
double ansmc_table_i_sliding_energy_default_in(int i);
int ansmc_table_i_sliding_energy_checkout(void);
void ansmc_table_i_sliding_energy_release(int mem);
void ansmc_table_i_sliding_energy_incref(void);
void ansmc_table_i_sliding_energy_decref(void);

/*
 * ansmc_table_i_sliding_energy_rate: its rate dV_s/dt = s' M_hat ds + 1/2 s' dM_hat s.
 *
 *   arg[0] s          3x1   sliding variable [rad/s]
 *   arg[1] ds         3x1   estimate of ds/dt [rad/s^2]
 *   arg[2] M_hat      3x3   the controller's mass matrix [kg m^2, column-major]
 *   arg[3] dM_hat     3x3   time derivative of the controller's mass matrix; C_hat + C_hat' is exact [kg m^2/s, column-major]
 *   res[0] dV_s       1x1   its rate s' M_hat ds + 1/2 s' dM_hat s [W]
 *
 * Work: SZ_ARG 4, SZ_RES 1, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 54 = 54 arithmetic (17 add, 37 mul) + 0 math + 0 other.
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_sliding_energy_rate_SZ_ARG 4
#define ansmc_table_i_sliding_energy_rate_SZ_RES 1
#define ansmc_table_i_sliding_energy_rate_SZ_IW 0
#define ansmc_table_i_sliding_energy_rate_SZ_W 0
int ansmc_table_i_sliding_energy_rate(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_sliding_energy_rate_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_sliding_energy_rate_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_sliding_energy_rate_n_in(void);
int ansmc_table_i_sliding_energy_rate_n_out(void);
const char* ansmc_table_i_sliding_energy_rate_name_in(int i);
const char* ansmc_table_i_sliding_energy_rate_name_out(int i);
const int* ansmc_table_i_sliding_energy_rate_sparsity_in(int i);
const int* ansmc_table_i_sliding_energy_rate_sparsity_out(int i);
double ansmc_table_i_sliding_energy_rate_default_in(int i);
int ansmc_table_i_sliding_energy_rate_checkout(void);
void ansmc_table_i_sliding_energy_rate_release(int mem);
void ansmc_table_i_sliding_energy_rate_incref(void);
void ansmc_table_i_sliding_energy_rate_decref(void);

/*
 * ansmc_table_i_certificate_check: the Lyapunov certificate at one sample: V, dV/dt, the claim's margin Q - rho and a fault flag (docs/certified_variant.md).
 *
 *   arg[0] s          3x1   sliding variable [rad/s]
 *   arg[1] ds         3x1   estimate of ds/dt [rad/s^2]
 *   arg[2] M_hat      3x3   the controller's mass matrix [kg m^2, column-major]
 *   arg[3] dM_hat     3x3   time derivative of the controller's mass matrix; C_hat + C_hat' is exact [kg m^2/s, column-major]
 *   arg[4] xc         27x1  controller state (layout: see its group in README.md) [integral: rad s or rad^n s; W, K: N m]
 *   arg[5] dxc        27x1  rate of the controller state [units of xc per s]
 *   arg[6] W_star     21x1  certificate bound: ideal weights W* fitted on a logged run, column-major vec of L x 3 [N m]
 *   arg[7] zeta_N     3x1   certificate bound: max |f - W*' sigma| per joint on that run [N m]
 *   arg[8] sigma      2x1   leakage rates (sigma_K, sigma_W) of the claim; (0, 0) is the paper's eq. (28) [1/s]
 *   arg[9] tol        1x1   a rate counts as non-positive up to tol [W]
 *   res[0] V          1x1   Lyapunov function of eq. (23) [J]
 *   res[1] dV         1x1   its rate s' M_hat ds + 1/2 s' dM_hat s - tr(W~ Phi^-1 dW') - K~' gamma^-1 dK [W]
 *   res[2] margin     1x1   Q - rho of the claim dV <= -Q + rho: positive outside the set where dV may be positive [W]
 *   res[3] fault      1x1   1 when margin > 0 and dV > tol (the certificate is violated), else 0 [1]
 *
 * Work: SZ_ARG 10, SZ_RES 4, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 280 = 276 arithmetic (98 add, 103 mul, 48 sq, 27 sub) + 0 math + 4 other (1 and, 1 if_else_zero, 2 lt).
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_certificate_check_SZ_ARG 10
#define ansmc_table_i_certificate_check_SZ_RES 4
#define ansmc_table_i_certificate_check_SZ_IW 0
#define ansmc_table_i_certificate_check_SZ_W 0
int ansmc_table_i_certificate_check(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_certificate_check_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_certificate_check_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_certificate_check_n_in(void);
int ansmc_table_i_certificate_check_n_out(void);
const char* ansmc_table_i_certificate_check_name_in(int i);
const char* ansmc_table_i_certificate_check_name_out(int i);
const int* ansmc_table_i_certificate_check_sparsity_in(int i);
const int* ansmc_table_i_certificate_check_sparsity_out(int i);
double ansmc_table_i_certificate_check_default_in(int i);
int ansmc_table_i_certificate_check_checkout(void);
void ansmc_table_i_certificate_check_release(int mem);
void ansmc_table_i_certificate_check_incref(void);
void ansmc_table_i_certificate_check_decref(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ANSMC_TABLE_I_LYAPUNOV_MONITOR_DOUBLE_H */
