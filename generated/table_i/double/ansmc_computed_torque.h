/*
 * ansmc_computed_torque.h: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc codegen [--geometry FILE]`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 * Precision: double (casadi_real = double, casadi_int = int).
 *
 * Group 'computed_torque': ansmc_table_i_computed_torque_rate, ansmc_table_i_computed_torque_step, ansmc_table_i_computed_torque_control.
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
 * Gains of computed_torque compiled in (its defaults):
 *   kp = (100.0, 100.0, 100.0)
 *   kd = (20.0, 20.0, 20.0)
 *   viscous = (0.0, 0.0, 0.0)
 *   coulomb = (0.0, 0.0, 0.0)
 *   hold = 0.0
 */
#ifndef ANSMC_TABLE_I_COMPUTED_TORQUE_DOUBLE_H
#define ANSMC_TABLE_I_COMPUTED_TORQUE_DOUBLE_H

#ifdef __cplusplus
extern "C" {
#endif

/* The real type of this build. One translation unit sees one precision. */
#ifdef ANSMC_TABLE_I_FLOAT
#error "ansmc_computed_torque.h (double) included together with a float header of table_i"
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
void ansmc_table_i_computed_torque_casadi_version(int* major, int* minor, int* patch);
int ansmc_table_i_computed_torque_casadi_int_size(void);
int ansmc_table_i_computed_torque_casadi_real_size(void);

/*
 * ansmc_table_i_computed_torque_rate: computed-torque control, feedback linearisation with PD on e (not in the paper), continuous time: torque and controller state rate.
 *
 *   arg[0] xc         0x1   controller state (layout: see its group in README.md) [integral: rad s or rad^n s; W, K: N m]
 *   arg[1] theta_d    3x1   desired joint angles [rad]
 *   arg[2] dtheta_d   3x1   desired joint rates [rad/s]
 *   arg[3] ddtheta_d  3x1   desired joint accelerations [rad/s^2]
 *   arg[4] theta_a    3x1   active joint angles (absolute) [rad]
 *   arg[5] dtheta_a   3x1   active joint rates [rad/s]
 *   arg[6] M_hat      3x3   the controller's mass matrix [kg m^2, column-major]
 *   arg[7] C_hat      3x3   the controller's Coriolis matrix [kg m^2/s, column-major]
 *   res[0] tau        3x1   active joint torques [N m]
 *   res[1] dxc        0x1   rate of the controller state [units of xc per s]
 *   res[2] s          3x1   sliding variable [rad/s]
 *   res[3] f_hat      3x1   neural network estimate of the lumped uncertainty (zeros for smc) [N m]
 *
 * Work: SZ_ARG 8, SZ_RES 4, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 57 = 57 arithmetic (24 add, 27 mul, 6 sub) + 0 math + 0 other.
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_computed_torque_rate_SZ_ARG 8
#define ansmc_table_i_computed_torque_rate_SZ_RES 4
#define ansmc_table_i_computed_torque_rate_SZ_IW 0
#define ansmc_table_i_computed_torque_rate_SZ_W 0
int ansmc_table_i_computed_torque_rate(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_computed_torque_rate_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_computed_torque_rate_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_computed_torque_rate_n_in(void);
int ansmc_table_i_computed_torque_rate_n_out(void);
const char* ansmc_table_i_computed_torque_rate_name_in(int i);
const char* ansmc_table_i_computed_torque_rate_name_out(int i);
const int* ansmc_table_i_computed_torque_rate_sparsity_in(int i);
const int* ansmc_table_i_computed_torque_rate_sparsity_out(int i);
double ansmc_table_i_computed_torque_rate_default_in(int i);
int ansmc_table_i_computed_torque_rate_checkout(void);
void ansmc_table_i_computed_torque_rate_release(int mem);
void ansmc_table_i_computed_torque_rate_incref(void);
void ansmc_table_i_computed_torque_rate_decref(void);

/*
 * ansmc_table_i_computed_torque_step: computed-torque control, feedback linearisation with PD on e (not in the paper), sampled: torque and the controller state at the next sample (forward Euler).
 *
 *   arg[0] xc         0x1   controller state (layout: see its group in README.md) [integral: rad s or rad^n s; W, K: N m]
 *   arg[1] theta_d    3x1   desired joint angles [rad]
 *   arg[2] dtheta_d   3x1   desired joint rates [rad/s]
 *   arg[3] ddtheta_d  3x1   desired joint accelerations [rad/s^2]
 *   arg[4] theta_a    3x1   active joint angles (absolute) [rad]
 *   arg[5] dtheta_a   3x1   active joint rates [rad/s]
 *   arg[6] M_hat      3x3   the controller's mass matrix [kg m^2, column-major]
 *   arg[7] C_hat      3x3   the controller's Coriolis matrix [kg m^2/s, column-major]
 *   arg[8] h          1x1   sample time [s]
 *   res[0] tau        3x1   active joint torques [N m]
 *   res[1] xc_next    0x1   controller state at the next sample, xc + h dxc [as xc]
 *   res[2] s          3x1   sliding variable [rad/s]
 *   res[3] f_hat      3x1   neural network estimate of the lumped uncertainty (zeros for smc) [N m]
 *
 * Work: SZ_ARG 9, SZ_RES 4, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 57 = 57 arithmetic (24 add, 27 mul, 6 sub) + 0 math + 0 other.
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_computed_torque_step_SZ_ARG 9
#define ansmc_table_i_computed_torque_step_SZ_RES 4
#define ansmc_table_i_computed_torque_step_SZ_IW 0
#define ansmc_table_i_computed_torque_step_SZ_W 0
int ansmc_table_i_computed_torque_step(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_computed_torque_step_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_computed_torque_step_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_computed_torque_step_n_in(void);
int ansmc_table_i_computed_torque_step_n_out(void);
const char* ansmc_table_i_computed_torque_step_name_in(int i);
const char* ansmc_table_i_computed_torque_step_name_out(int i);
const int* ansmc_table_i_computed_torque_step_sparsity_in(int i);
const int* ansmc_table_i_computed_torque_step_sparsity_out(int i);
double ansmc_table_i_computed_torque_step_default_in(int i);
int ansmc_table_i_computed_torque_step_checkout(void);
void ansmc_table_i_computed_torque_step_release(int mem);
void ansmc_table_i_computed_torque_step_incref(void);
void ansmc_table_i_computed_torque_step_decref(void);

/*
 * ansmc_table_i_computed_torque_control: the controller component's kernel, computed-torque control, feedback linearisation with PD on e (not in the paper): sampled law at the FK pose with this robot's model scaled by model_scale, gains as data, and the pose margins (no checks: the component does them).
 *
 *   arg[0] X_fk       3x1   platform pose estimate from forward kinematics (x, y, phi) [m, m, rad]
 *   arg[1] theta_a    3x1   active joint angles (absolute) [rad]
 *   arg[2] dtheta_a   3x1   active joint rates [rad/s]
 *   arg[3] theta_d    3x1   desired joint angles [rad]
 *   arg[4] dtheta_d   3x1   desired joint rates [rad/s]
 *   arg[5] ddtheta_d  3x1   desired joint accelerations [rad/s^2]
 *   arg[6] xc         0x1   controller state (layout: see its group in README.md) [integral: rad s or rad^n s; W, K: N m]
 *   arg[7] h          1x1   sample time [s]
 *   arg[8] gains      12x1  the controller's tunable gains, three per field, fields in the order of its README notes [each field's]
 *   arg[9] model_scale 1x1   scale of the controller's model: it uses model_scale * M, model_scale * C [1]
 *   res[0] tau        3x1   active joint torques [N m]
 *   res[1] xc_next    0x1   controller state at the next sample, xc + h dxc [as xc]
 *   res[2] s          3x1   sliding variable [rad/s]
 *   res[3] f_hat      3x1   neural network estimate of the lumped uncertainty (zeros for smc) [N m]
 *   res[4] cos_p      3x1   cos theta_p of each leg: reachable iff all lie in [-1, 1]; |sin theta_p| = sqrt(1 - cos_p^2) is the serial singularity measure [1]
 *   res[5] parallel   1x1   inverse condition number of the dimensionless platform Jacobian B diag(1, 1, 1/l3): 0 at a parallel singularity, 1 at best [1]
 *
 * Work: SZ_ARG 10, SZ_RES 6, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 783 = 764 arithmetic (167 add, 23 div, 427 mul, 27 sq, 109 sub, 11 twice) + 11 math (1 atan, 2 cos, 1 sin, 7 sqrt) + 8 other (4 fmax, 1 fmin, 3 sign).
 * Returns: ANSMC_STATUS_OK always: no checks (the controller component checks its inputs and outputs; call it through the component).
 */
#define ansmc_table_i_computed_torque_control_SZ_ARG 10
#define ansmc_table_i_computed_torque_control_SZ_RES 6
#define ansmc_table_i_computed_torque_control_SZ_IW 0
#define ansmc_table_i_computed_torque_control_SZ_W 0
int ansmc_table_i_computed_torque_control(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_computed_torque_control_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_computed_torque_control_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_computed_torque_control_n_in(void);
int ansmc_table_i_computed_torque_control_n_out(void);
const char* ansmc_table_i_computed_torque_control_name_in(int i);
const char* ansmc_table_i_computed_torque_control_name_out(int i);
const int* ansmc_table_i_computed_torque_control_sparsity_in(int i);
const int* ansmc_table_i_computed_torque_control_sparsity_out(int i);
double ansmc_table_i_computed_torque_control_default_in(int i);
int ansmc_table_i_computed_torque_control_checkout(void);
void ansmc_table_i_computed_torque_control_release(int mem);
void ansmc_table_i_computed_torque_control_incref(void);
void ansmc_table_i_computed_torque_control_decref(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ANSMC_TABLE_I_COMPUTED_TORQUE_DOUBLE_H */
