/*
 * ansmc_closed_loop.h: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc codegen [--geometry FILE]`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 * Precision: double (casadi_real = double, casadi_int = int).
 *
 * Group 'closed_loop': ansmc_table_i_smc_closed_loop_step, ansmc_table_i_ansmc_pid_closed_loop_step, ansmc_table_i_ansmc_itsm_closed_loop_step, ansmc_table_i_computed_torque_closed_loop_step, ansmc_table_i_super_twisting_closed_loop_step.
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
 *
 * Gains of smc compiled in (the Table II defaults):
 *   c = (10.0, 10.0, 10.0)
 *   kappa = (0.9, 0.9, 0.9)
 *   H = (5.0, 5.0, 5.0)
 * Gains of ansmc_pid compiled in (the Table II defaults):
 *   c = (10.0, 10.0, 10.0)
 *   beta = (0.01, 0.01, 0.01)
 *   H = (5.0, 5.0, 5.0)
 *   rbf.width = 5.0
 *   rbf.centers = (-0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75)
 *   rbf.Phi = (500.0, 500.0, 500.0)
 *   rbf.W0 = 0.1
 *   adapt.gamma = (0.1, 0.1, 0.1)
 *   adapt.lam = (2.0, 2.0, 2.0)
 *   adapt.K0 = (0.0, 0.0, 0.0)
 * Gains of ansmc_itsm compiled in (the Table II defaults):
 *   c = (10.0, 10.0, 10.0)
 *   beta = (0.01, 0.01, 0.01)
 *   H = (5.0, 5.0, 5.0)
 *   p = 1.6
 *   q = 0.8
 *   l = 1.6
 *   r = 0.8
 *   eps = 1e-09
 *   rbf.width = 5.0
 *   rbf.centers = (-0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75)
 *   rbf.Phi = (500.0, 500.0, 500.0)
 *   rbf.W0 = 0.1
 *   adapt.gamma = (0.1, 0.1, 0.1)
 *   adapt.lam = (2.0, 2.0, 2.0)
 *   adapt.K0 = (0.0, 0.0, 0.0)
 * Gains of computed_torque compiled in (its defaults):
 *   kp = (100.0, 100.0, 100.0)
 *   kd = (20.0, 20.0, 20.0)
 *   viscous = (0.0, 0.0, 0.0)
 *   coulomb = (0.0, 0.0, 0.0)
 *   hold = 0.0
 * Gains of super_twisting compiled in (its defaults):
 *   c = (10.0, 10.0, 10.0)
 *   H = (5.0, 5.0, 5.0)
 *   k1 = (4.5, 4.5, 4.5)
 *   k2 = (9.9, 9.9, 9.9)
 */
#ifndef ANSMC_TABLE_I_CLOSED_LOOP_DOUBLE_H
#define ANSMC_TABLE_I_CLOSED_LOOP_DOUBLE_H

#ifdef __cplusplus
extern "C" {
#endif

/* The real type of this build. One translation unit sees one precision. */
#ifdef ANSMC_TABLE_I_FLOAT
#error "ansmc_closed_loop.h (double) included together with a float header of table_i"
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
void ansmc_table_i_closed_loop_casadi_version(int* major, int* minor, int* patch);
int ansmc_table_i_closed_loop_casadi_int_size(void);
int ansmc_table_i_closed_loop_casadi_real_size(void);

/*
 * ansmc_table_i_smc_closed_loop_step: one ode5 step (h = 1 ms) of the paper's scenario closed by classic sliding mode control (eq. 7): true plant (friction, 10 % model error, disturbance from 8 s) and controller evaluated in every stage.
 *
 *   arg[0] x          6x1   closed-loop state [X (3); dtheta_a (3); xc] [m, m, rad; rad/s; as xc]
 *   arg[1] t          1x1   time of the sample [s]
 *   res[0] x_next     6x1   closed-loop state one step h later [as x]
 *   res[1] log        24x1  signals at (t, x), 3 each: theta_a, dtheta_a, theta_d, dtheta_d, tau, s, f_hat, f_true [rad, rad/s, rad, rad/s, N m, rad/s, N m, N m]
 *
 * Work: SZ_ARG 2, SZ_RES 2, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 6287 = 6112 arithmetic (1350 add, 153 div, 3483 mul, 138 sq, 880 sub, 108 twice) + 73 math (21 atan, 8 cos, 8 sin, 36 sqrt) + 102 other (21 copysign, 18 if_else_zero, 6 le, 21 lt, 36 sign).
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_smc_closed_loop_step_SZ_ARG 2
#define ansmc_table_i_smc_closed_loop_step_SZ_RES 2
#define ansmc_table_i_smc_closed_loop_step_SZ_IW 0
#define ansmc_table_i_smc_closed_loop_step_SZ_W 0
int ansmc_table_i_smc_closed_loop_step(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_smc_closed_loop_step_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_smc_closed_loop_step_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_smc_closed_loop_step_n_in(void);
int ansmc_table_i_smc_closed_loop_step_n_out(void);
const char* ansmc_table_i_smc_closed_loop_step_name_in(int i);
const char* ansmc_table_i_smc_closed_loop_step_name_out(int i);
const int* ansmc_table_i_smc_closed_loop_step_sparsity_in(int i);
const int* ansmc_table_i_smc_closed_loop_step_sparsity_out(int i);
double ansmc_table_i_smc_closed_loop_step_default_in(int i);
int ansmc_table_i_smc_closed_loop_step_checkout(void);
void ansmc_table_i_smc_closed_loop_step_release(int mem);
void ansmc_table_i_smc_closed_loop_step_incref(void);
void ansmc_table_i_smc_closed_loop_step_decref(void);

/*
 * ansmc_table_i_ansmc_pid_closed_loop_step: one ode5 step (h = 1 ms) of the paper's scenario closed by adaptive neural PID sliding mode control, method [20] (eq. 29): true plant (friction, 10 % model error, disturbance from 8 s) and controller evaluated in every stage.
 *
 *   arg[0] x          33x1  closed-loop state [X (3); dtheta_a (3); xc] [m, m, rad; rad/s; as xc]
 *   arg[1] t          1x1   time of the sample [s]
 *   res[0] x_next     33x1  closed-loop state one step h later [as x]
 *   res[1] log        24x1  signals at (t, x), 3 each: theta_a, dtheta_a, theta_d, dtheta_d, tau, s, f_hat, f_true [rad, rad/s, rad, rad/s, N m, rad/s, N m, N m]
 *
 * Work: SZ_ARG 2, SZ_RES 2, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 8180 = 7885 arithmetic (2112 add, 159 div, 4440 mul, 6 neg, 174 sq, 880 sub, 114 twice) + 85 math (21 atan, 8 cos, 12 exp, 8 sin, 36 sqrt) + 210 other (21 copysign, 18 fabs, 6 fmax, 6 fmin, 78 if_else_zero, 6 le, 39 lt, 36 sign).
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_ansmc_pid_closed_loop_step_SZ_ARG 2
#define ansmc_table_i_ansmc_pid_closed_loop_step_SZ_RES 2
#define ansmc_table_i_ansmc_pid_closed_loop_step_SZ_IW 0
#define ansmc_table_i_ansmc_pid_closed_loop_step_SZ_W 0
int ansmc_table_i_ansmc_pid_closed_loop_step(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_ansmc_pid_closed_loop_step_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_ansmc_pid_closed_loop_step_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_ansmc_pid_closed_loop_step_n_in(void);
int ansmc_table_i_ansmc_pid_closed_loop_step_n_out(void);
const char* ansmc_table_i_ansmc_pid_closed_loop_step_name_in(int i);
const char* ansmc_table_i_ansmc_pid_closed_loop_step_name_out(int i);
const int* ansmc_table_i_ansmc_pid_closed_loop_step_sparsity_in(int i);
const int* ansmc_table_i_ansmc_pid_closed_loop_step_sparsity_out(int i);
double ansmc_table_i_ansmc_pid_closed_loop_step_default_in(int i);
int ansmc_table_i_ansmc_pid_closed_loop_step_checkout(void);
void ansmc_table_i_ansmc_pid_closed_loop_step_release(int mem);
void ansmc_table_i_ansmc_pid_closed_loop_step_incref(void);
void ansmc_table_i_ansmc_pid_closed_loop_step_decref(void);

/*
 * ansmc_table_i_ansmc_itsm_closed_loop_step: one ode5 step (h = 1 ms) of the paper's scenario closed by adaptive neural integral terminal sliding mode control (eqs. 9, 18-20): true plant (friction, 10 % model error, disturbance from 8 s) and controller evaluated in every stage.
 *
 *   arg[0] x          33x1  closed-loop state [X (3); dtheta_a (3); xc] [m, m, rad; rad/s; as xc]
 *   arg[1] t          1x1   time of the sample [s]
 *   res[0] x_next     33x1  closed-loop state one step h later [as x]
 *   res[1] log        24x1  signals at (t, x), 3 each: theta_a, dtheta_a, theta_d, dtheta_d, tau, s, f_hat, f_true [rad, rad/s, rad, rad/s, N m, rad/s, N m, N m]
 *
 * Work: SZ_ARG 2, SZ_RES 2, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 8630 = 8029 arithmetic (2166 add, 177 div, 4512 mul, 6 neg, 174 sq, 880 sub, 114 twice) + 121 math (21 atan, 8 cos, 30 exp, 18 log, 8 sin, 36 sqrt) + 480 other (21 copysign, 36 fabs, 24 fmax, 6 fmin, 186 if_else_zero, 6 le, 93 lt, 54 not, 54 sign).
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_ansmc_itsm_closed_loop_step_SZ_ARG 2
#define ansmc_table_i_ansmc_itsm_closed_loop_step_SZ_RES 2
#define ansmc_table_i_ansmc_itsm_closed_loop_step_SZ_IW 0
#define ansmc_table_i_ansmc_itsm_closed_loop_step_SZ_W 0
int ansmc_table_i_ansmc_itsm_closed_loop_step(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_ansmc_itsm_closed_loop_step_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_ansmc_itsm_closed_loop_step_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_ansmc_itsm_closed_loop_step_n_in(void);
int ansmc_table_i_ansmc_itsm_closed_loop_step_n_out(void);
const char* ansmc_table_i_ansmc_itsm_closed_loop_step_name_in(int i);
const char* ansmc_table_i_ansmc_itsm_closed_loop_step_name_out(int i);
const int* ansmc_table_i_ansmc_itsm_closed_loop_step_sparsity_in(int i);
const int* ansmc_table_i_ansmc_itsm_closed_loop_step_sparsity_out(int i);
double ansmc_table_i_ansmc_itsm_closed_loop_step_default_in(int i);
int ansmc_table_i_ansmc_itsm_closed_loop_step_checkout(void);
void ansmc_table_i_ansmc_itsm_closed_loop_step_release(int mem);
void ansmc_table_i_ansmc_itsm_closed_loop_step_incref(void);
void ansmc_table_i_ansmc_itsm_closed_loop_step_decref(void);

/*
 * ansmc_table_i_computed_torque_closed_loop_step: one ode5 step (h = 1 ms) of the paper's scenario closed by computed-torque control, feedback linearisation with PD on e (not in the paper): true plant (friction, 10 % model error, disturbance from 8 s) and controller evaluated in every stage.
 *
 *   arg[0] x          6x1   closed-loop state [X (3); dtheta_a (3); xc] [m, m, rad; rad/s; as xc]
 *   arg[1] t          1x1   time of the sample [s]
 *   res[0] x_next     6x1   closed-loop state one step h later [as x]
 *   res[1] log        24x1  signals at (t, x), 3 each: theta_a, dtheta_a, theta_d, dtheta_d, tau, s, f_hat, f_true [rad, rad/s, rad, rad/s, N m, rad/s, N m, N m]
 *
 * Work: SZ_ARG 2, SZ_RES 2, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 6152 = 5995 arithmetic (1288 add, 153 div, 3432 mul, 138 sq, 876 sub, 108 twice) + 73 math (21 atan, 8 cos, 8 sin, 36 sqrt) + 84 other (21 copysign, 18 if_else_zero, 6 le, 21 lt, 18 sign).
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_computed_torque_closed_loop_step_SZ_ARG 2
#define ansmc_table_i_computed_torque_closed_loop_step_SZ_RES 2
#define ansmc_table_i_computed_torque_closed_loop_step_SZ_IW 0
#define ansmc_table_i_computed_torque_closed_loop_step_SZ_W 0
int ansmc_table_i_computed_torque_closed_loop_step(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_computed_torque_closed_loop_step_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_computed_torque_closed_loop_step_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_computed_torque_closed_loop_step_n_in(void);
int ansmc_table_i_computed_torque_closed_loop_step_n_out(void);
const char* ansmc_table_i_computed_torque_closed_loop_step_name_in(int i);
const char* ansmc_table_i_computed_torque_closed_loop_step_name_out(int i);
const int* ansmc_table_i_computed_torque_closed_loop_step_sparsity_in(int i);
const int* ansmc_table_i_computed_torque_closed_loop_step_sparsity_out(int i);
double ansmc_table_i_computed_torque_closed_loop_step_default_in(int i);
int ansmc_table_i_computed_torque_closed_loop_step_checkout(void);
void ansmc_table_i_computed_torque_closed_loop_step_release(int mem);
void ansmc_table_i_computed_torque_closed_loop_step_incref(void);
void ansmc_table_i_computed_torque_closed_loop_step_decref(void);

/*
 * ansmc_table_i_super_twisting_closed_loop_step: one ode5 step (h = 1 ms) of the paper's scenario closed by super-twisting sliding mode control, continuous second order (not in the paper): true plant (friction, 10 % model error, disturbance from 8 s) and controller evaluated in every stage.
 *
 *   arg[0] x          9x1   closed-loop state [X (3); dtheta_a (3); xc] [m, m, rad; rad/s; as xc]
 *   arg[1] t          1x1   time of the sample [s]
 *   res[0] x_next     9x1   closed-loop state one step h later [as x]
 *   res[1] log        24x1  signals at (t, x), 3 each: theta_a, dtheta_a, theta_d, dtheta_d, tau, s, f_hat, f_true [rad, rad/s, rad, rad/s, N m, rad/s, N m, N m]
 *
 * Work: SZ_ARG 2, SZ_RES 2, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 6482 = 6271 arithmetic (1428 add, 153 div, 3564 mul, 138 sq, 880 sub, 108 twice) + 91 math (21 atan, 8 cos, 8 sin, 54 sqrt) + 120 other (21 copysign, 18 fabs, 18 if_else_zero, 6 le, 21 lt, 36 sign).
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_super_twisting_closed_loop_step_SZ_ARG 2
#define ansmc_table_i_super_twisting_closed_loop_step_SZ_RES 2
#define ansmc_table_i_super_twisting_closed_loop_step_SZ_IW 0
#define ansmc_table_i_super_twisting_closed_loop_step_SZ_W 0
int ansmc_table_i_super_twisting_closed_loop_step(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_super_twisting_closed_loop_step_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_super_twisting_closed_loop_step_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_super_twisting_closed_loop_step_n_in(void);
int ansmc_table_i_super_twisting_closed_loop_step_n_out(void);
const char* ansmc_table_i_super_twisting_closed_loop_step_name_in(int i);
const char* ansmc_table_i_super_twisting_closed_loop_step_name_out(int i);
const int* ansmc_table_i_super_twisting_closed_loop_step_sparsity_in(int i);
const int* ansmc_table_i_super_twisting_closed_loop_step_sparsity_out(int i);
double ansmc_table_i_super_twisting_closed_loop_step_default_in(int i);
int ansmc_table_i_super_twisting_closed_loop_step_checkout(void);
void ansmc_table_i_super_twisting_closed_loop_step_release(int mem);
void ansmc_table_i_super_twisting_closed_loop_step_incref(void);
void ansmc_table_i_super_twisting_closed_loop_step_decref(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ANSMC_TABLE_I_CLOSED_LOOP_DOUBLE_H */
