/*
 * ansmc_plant.h: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc mcu --write-sources`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 * Precision: double (casadi_real = double, casadi_int = int).
 *
 * Group 'plant': ansmc_table_i_plant_step, ansmc_table_i_plant_output.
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
#ifndef ANSMC_TABLE_I_PLANT_DOUBLE_H
#define ANSMC_TABLE_I_PLANT_DOUBLE_H

#ifdef __cplusplus
extern "C" {
#endif

/* The real type of this build. One translation unit sees one precision. */
#ifdef ANSMC_TABLE_I_FLOAT
#error "ansmc_plant.h (double) included together with a float header of table_i"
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
void ansmc_table_i_plant_casadi_version(int* major, int* minor, int* patch);
int ansmc_table_i_plant_casadi_int_size(void);
int ansmc_table_i_plant_casadi_real_size(void);

/*
 * ansmc_table_i_plant_step: one ode5 step (h = 1 ms) of the true plant of the paper's scenario with the torque held (zero-order hold): rigid model, friction (eq. 31), disturbance (eq. 32) from 8 s.
 *
 *   arg[0] xp         6x1   plant state [X (3); dtheta_a (3)] [m, m, rad; rad/s]
 *   arg[1] tau        3x1   active joint torques [N m]
 *   arg[2] t          1x1   time of the sample [s]
 *   res[0] xp_next    6x1   plant state one step h later [as xp]
 *
 * Work: SZ_ARG 3, SZ_RES 1, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 4304 = 4230 arithmetic (898 add, 96 div, 2457 mul, 84 sq, 623 sub, 72 twice) + 32 math (7 cos, 7 sin, 18 sqrt) + 42 other (18 if_else_zero, 6 le, 18 sign).
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_plant_step_SZ_ARG 3
#define ansmc_table_i_plant_step_SZ_RES 1
#define ansmc_table_i_plant_step_SZ_IW 0
#define ansmc_table_i_plant_step_SZ_W 0
int ansmc_table_i_plant_step(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_plant_step_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_plant_step_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_plant_step_n_in(void);
int ansmc_table_i_plant_step_n_out(void);
const char* ansmc_table_i_plant_step_name_in(int i);
const char* ansmc_table_i_plant_step_name_out(int i);
const int* ansmc_table_i_plant_step_sparsity_in(int i);
const int* ansmc_table_i_plant_step_sparsity_out(int i);
double ansmc_table_i_plant_step_default_in(int i);
int ansmc_table_i_plant_step_checkout(void);
void ansmc_table_i_plant_step_release(int mem);
void ansmc_table_i_plant_step_incref(void);
void ansmc_table_i_plant_step_decref(void);

/*
 * ansmc_table_i_plant_output: the plant's sensors: active joint angles (closed-form IK of the pose) and rates.
 *
 *   arg[0] xp         6x1   plant state [X (3); dtheta_a (3)] [m, m, rad; rad/s]
 *   res[0] theta_a    3x1   active joint angles (absolute) [rad]
 *   res[1] dtheta_a   3x1   active joint rates [rad/s]
 *
 * Work: SZ_ARG 1, SZ_RES 2, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 113 = 99 arithmetic (21 add, 6 div, 42 mul, 9 sq, 18 sub, 3 twice) + 8 math (3 atan, 1 cos, 1 sin, 3 sqrt) + 6 other (3 copysign, 3 lt).
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_plant_output_SZ_ARG 1
#define ansmc_table_i_plant_output_SZ_RES 2
#define ansmc_table_i_plant_output_SZ_IW 0
#define ansmc_table_i_plant_output_SZ_W 0
int ansmc_table_i_plant_output(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_plant_output_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_plant_output_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_plant_output_n_in(void);
int ansmc_table_i_plant_output_n_out(void);
const char* ansmc_table_i_plant_output_name_in(int i);
const char* ansmc_table_i_plant_output_name_out(int i);
const int* ansmc_table_i_plant_output_sparsity_in(int i);
const int* ansmc_table_i_plant_output_sparsity_out(int i);
double ansmc_table_i_plant_output_default_in(int i);
int ansmc_table_i_plant_output_checkout(void);
void ansmc_table_i_plant_output_release(int mem);
void ansmc_table_i_plant_output_incref(void);
void ansmc_table_i_plant_output_decref(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ANSMC_TABLE_I_PLANT_DOUBLE_H */
