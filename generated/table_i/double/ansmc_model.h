/*
 * ansmc_model.h: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc codegen [--geometry FILE]`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 * Precision: double (casadi_real = double, casadi_int = int).
 *
 * Group 'model': ansmc_table_i_ik, ansmc_table_i_velocity_map, ansmc_table_i_mass_matrix, ansmc_table_i_coriolis_matrix, ansmc_table_i_mass_and_coriolis, ansmc_table_i_forward_dynamics, ansmc_table_i_inverse_dynamics, ansmc_table_i_kinetic_energy, ansmc_table_i_fk_step, ansmc_table_i_fk, ansmc_table_i_pose_margins.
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
#ifndef ANSMC_TABLE_I_MODEL_DOUBLE_H
#define ANSMC_TABLE_I_MODEL_DOUBLE_H

#ifdef __cplusplus
extern "C" {
#endif

/* The real type of this build. One translation unit sees one precision. */
#ifdef ANSMC_TABLE_I_FLOAT
#error "ansmc_model.h (double) included together with a float header of table_i"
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
void ansmc_table_i_model_casadi_version(int* major, int* minor, int* patch);
int ansmc_table_i_model_casadi_int_size(void);
int ansmc_table_i_model_casadi_real_size(void);

/*
 * ansmc_table_i_ik: closed-form inverse kinematics on the geometry's branch.
 *
 *   arg[0] X          3x1   platform pose (x, y, phi) [m, m, rad]
 *   res[0] theta_a    3x1   active joint angles (absolute) [rad]
 *   res[1] theta_p    3x1   passive joint angles (relative to the active link) [rad]
 *
 * Work: SZ_ARG 1, SZ_RES 2, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 131 = 108 arithmetic (24 add, 9 div, 45 mul, 9 sq, 18 sub, 3 twice) + 11 math (6 atan, 1 cos, 1 sin, 3 sqrt) + 12 other (6 copysign, 6 lt).
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_UNREACHABLE, ANSMC_STATUS_SINGULAR, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_ik_SZ_ARG 1
#define ansmc_table_i_ik_SZ_RES 2
#define ansmc_table_i_ik_SZ_IW 0
#define ansmc_table_i_ik_SZ_W 0
int ansmc_table_i_ik(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_ik_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_ik_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_ik_n_in(void);
int ansmc_table_i_ik_n_out(void);
const char* ansmc_table_i_ik_name_in(int i);
const char* ansmc_table_i_ik_name_out(int i);
const int* ansmc_table_i_ik_sparsity_in(int i);
const int* ansmc_table_i_ik_sparsity_out(int i);
double ansmc_table_i_ik_default_in(int i);
int ansmc_table_i_ik_checkout(void);
void ansmc_table_i_ik_release(int mem);
void ansmc_table_i_ik_incref(void);
void ansmc_table_i_ik_decref(void);

/*
 * ansmc_table_i_velocity_map: platform velocity dX = J_X(X) dtheta_a.
 *
 *   arg[0] X          3x1   platform pose (x, y, phi) [m, m, rad]
 *   arg[1] dtheta_a   3x1   active joint rates [rad/s]
 *   res[0] dX         3x1   platform velocity (dx, dy, dphi) [m/s, m/s, rad/s]
 *
 * Work: SZ_ARG 2, SZ_RES 1, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 187 = 182 arithmetic (21 add, 12 div, 96 mul, 9 sq, 41 sub, 3 twice) + 5 math (1 cos, 1 sin, 3 sqrt) + 0 other.
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_UNREACHABLE, ANSMC_STATUS_SINGULAR, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_velocity_map_SZ_ARG 2
#define ansmc_table_i_velocity_map_SZ_RES 1
#define ansmc_table_i_velocity_map_SZ_IW 0
#define ansmc_table_i_velocity_map_SZ_W 0
int ansmc_table_i_velocity_map(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_velocity_map_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_velocity_map_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_velocity_map_n_in(void);
int ansmc_table_i_velocity_map_n_out(void);
const char* ansmc_table_i_velocity_map_name_in(int i);
const char* ansmc_table_i_velocity_map_name_out(int i);
const int* ansmc_table_i_velocity_map_sparsity_in(int i);
const int* ansmc_table_i_velocity_map_sparsity_out(int i);
double ansmc_table_i_velocity_map_default_in(int i);
int ansmc_table_i_velocity_map_checkout(void);
void ansmc_table_i_velocity_map_release(int mem);
void ansmc_table_i_velocity_map_incref(void);
void ansmc_table_i_velocity_map_decref(void);

/*
 * ansmc_table_i_mass_matrix: mass matrix M(X) of the active-joint dynamics M ddtheta_a + C dtheta_a = tau.
 *
 *   arg[0] X          3x1   platform pose (x, y, phi) [m, m, rad]
 *   res[0] M          3x3   mass matrix, symmetric positive definite [kg m^2, column-major]
 *
 * Work: SZ_ARG 1, SZ_RES 1, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 349 = 344 arithmetic (65 add, 15 div, 195 mul, 9 sq, 54 sub, 6 twice) + 5 math (1 cos, 1 sin, 3 sqrt) + 0 other.
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_UNREACHABLE, ANSMC_STATUS_SINGULAR, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_mass_matrix_SZ_ARG 1
#define ansmc_table_i_mass_matrix_SZ_RES 1
#define ansmc_table_i_mass_matrix_SZ_IW 0
#define ansmc_table_i_mass_matrix_SZ_W 0
int ansmc_table_i_mass_matrix(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_mass_matrix_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_mass_matrix_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_mass_matrix_n_in(void);
int ansmc_table_i_mass_matrix_n_out(void);
const char* ansmc_table_i_mass_matrix_name_in(int i);
const char* ansmc_table_i_mass_matrix_name_out(int i);
const int* ansmc_table_i_mass_matrix_sparsity_in(int i);
const int* ansmc_table_i_mass_matrix_sparsity_out(int i);
double ansmc_table_i_mass_matrix_default_in(int i);
int ansmc_table_i_mass_matrix_checkout(void);
void ansmc_table_i_mass_matrix_release(int mem);
void ansmc_table_i_mass_matrix_incref(void);
void ansmc_table_i_mass_matrix_decref(void);

/*
 * ansmc_table_i_coriolis_matrix: Coriolis matrix C(X, dtheta_a).
 *
 *   arg[0] X          3x1   platform pose (x, y, phi) [m, m, rad]
 *   arg[1] dtheta_a   3x1   active joint rates [rad/s]
 *   res[0] C          3x3   Coriolis matrix; dM/dt - 2C is skew-symmetric [kg m^2/s, column-major]
 *
 * Work: SZ_ARG 2, SZ_RES 1, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 729 = 724 arithmetic (135 add, 15 div, 435 mul, 9 sq, 124 sub, 6 twice) + 5 math (1 cos, 1 sin, 3 sqrt) + 0 other.
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_UNREACHABLE, ANSMC_STATUS_SINGULAR, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_coriolis_matrix_SZ_ARG 2
#define ansmc_table_i_coriolis_matrix_SZ_RES 1
#define ansmc_table_i_coriolis_matrix_SZ_IW 0
#define ansmc_table_i_coriolis_matrix_SZ_W 0
int ansmc_table_i_coriolis_matrix(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_coriolis_matrix_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_coriolis_matrix_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_coriolis_matrix_n_in(void);
int ansmc_table_i_coriolis_matrix_n_out(void);
const char* ansmc_table_i_coriolis_matrix_name_in(int i);
const char* ansmc_table_i_coriolis_matrix_name_out(int i);
const int* ansmc_table_i_coriolis_matrix_sparsity_in(int i);
const int* ansmc_table_i_coriolis_matrix_sparsity_out(int i);
double ansmc_table_i_coriolis_matrix_default_in(int i);
int ansmc_table_i_coriolis_matrix_checkout(void);
void ansmc_table_i_coriolis_matrix_release(int mem);
void ansmc_table_i_coriolis_matrix_incref(void);
void ansmc_table_i_coriolis_matrix_decref(void);

/*
 * ansmc_table_i_mass_and_coriolis: M(X) and C(X, dtheta_a) in one call, what a control loop needs: the kinematics and the pose check are shared.
 *
 *   arg[0] X          3x1   platform pose (x, y, phi) [m, m, rad]
 *   arg[1] dtheta_a   3x1   active joint rates [rad/s]
 *   res[0] M          3x3   mass matrix, symmetric positive definite [kg m^2, column-major]
 *   res[1] C          3x3   Coriolis matrix; dM/dt - 2C is skew-symmetric [kg m^2/s, column-major]
 *
 * Work: SZ_ARG 2, SZ_RES 2, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 831 = 826 arithmetic (175 add, 15 div, 495 mul, 9 sq, 126 sub, 6 twice) + 5 math (1 cos, 1 sin, 3 sqrt) + 0 other.
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_UNREACHABLE, ANSMC_STATUS_SINGULAR, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_mass_and_coriolis_SZ_ARG 2
#define ansmc_table_i_mass_and_coriolis_SZ_RES 2
#define ansmc_table_i_mass_and_coriolis_SZ_IW 0
#define ansmc_table_i_mass_and_coriolis_SZ_W 0
int ansmc_table_i_mass_and_coriolis(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_mass_and_coriolis_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_mass_and_coriolis_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_mass_and_coriolis_n_in(void);
int ansmc_table_i_mass_and_coriolis_n_out(void);
const char* ansmc_table_i_mass_and_coriolis_name_in(int i);
const char* ansmc_table_i_mass_and_coriolis_name_out(int i);
const int* ansmc_table_i_mass_and_coriolis_sparsity_in(int i);
const int* ansmc_table_i_mass_and_coriolis_sparsity_out(int i);
double ansmc_table_i_mass_and_coriolis_default_in(int i);
int ansmc_table_i_mass_and_coriolis_checkout(void);
void ansmc_table_i_mass_and_coriolis_release(int mem);
void ansmc_table_i_mass_and_coriolis_incref(void);
void ansmc_table_i_mass_and_coriolis_decref(void);

/*
 * ansmc_table_i_forward_dynamics: accelerations of the ideal robot M^-1 (tau - C dtheta_a) (3x3 adjugate inverse).
 *
 *   arg[0] X          3x1   platform pose (x, y, phi) [m, m, rad]
 *   arg[1] dtheta_a   3x1   active joint rates [rad/s]
 *   arg[2] tau        3x1   active joint torques [N m]
 *   res[0] ddtheta_a  3x1   active joint accelerations [rad/s^2]
 *
 * Work: SZ_ARG 3, SZ_RES 1, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 635 = 630 arithmetic (121 add, 16 div, 375 mul, 12 sq, 99 sub, 7 twice) + 5 math (1 cos, 1 sin, 3 sqrt) + 0 other.
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_UNREACHABLE, ANSMC_STATUS_SINGULAR, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_forward_dynamics_SZ_ARG 3
#define ansmc_table_i_forward_dynamics_SZ_RES 1
#define ansmc_table_i_forward_dynamics_SZ_IW 0
#define ansmc_table_i_forward_dynamics_SZ_W 0
int ansmc_table_i_forward_dynamics(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_forward_dynamics_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_forward_dynamics_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_forward_dynamics_n_in(void);
int ansmc_table_i_forward_dynamics_n_out(void);
const char* ansmc_table_i_forward_dynamics_name_in(int i);
const char* ansmc_table_i_forward_dynamics_name_out(int i);
const int* ansmc_table_i_forward_dynamics_sparsity_in(int i);
const int* ansmc_table_i_forward_dynamics_sparsity_out(int i);
double ansmc_table_i_forward_dynamics_default_in(int i);
int ansmc_table_i_forward_dynamics_checkout(void);
void ansmc_table_i_forward_dynamics_release(int mem);
void ansmc_table_i_forward_dynamics_incref(void);
void ansmc_table_i_forward_dynamics_decref(void);

/*
 * ansmc_table_i_inverse_dynamics: torques of the ideal robot M ddtheta_a + C dtheta_a.
 *
 *   arg[0] X          3x1   platform pose (x, y, phi) [m, m, rad]
 *   arg[1] dtheta_a   3x1   active joint rates [rad/s]
 *   arg[2] ddtheta_a  3x1   active joint accelerations [rad/s^2]
 *   res[0] tau        3x1   active joint torques [N m]
 *
 * Work: SZ_ARG 3, SZ_RES 1, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 607 = 602 arithmetic (122 add, 15 div, 360 mul, 9 sq, 90 sub, 6 twice) + 5 math (1 cos, 1 sin, 3 sqrt) + 0 other.
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_UNREACHABLE, ANSMC_STATUS_SINGULAR, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_inverse_dynamics_SZ_ARG 3
#define ansmc_table_i_inverse_dynamics_SZ_RES 1
#define ansmc_table_i_inverse_dynamics_SZ_IW 0
#define ansmc_table_i_inverse_dynamics_SZ_W 0
int ansmc_table_i_inverse_dynamics(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_inverse_dynamics_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_inverse_dynamics_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_inverse_dynamics_n_in(void);
int ansmc_table_i_inverse_dynamics_n_out(void);
const char* ansmc_table_i_inverse_dynamics_name_in(int i);
const char* ansmc_table_i_inverse_dynamics_name_out(int i);
const int* ansmc_table_i_inverse_dynamics_sparsity_in(int i);
const int* ansmc_table_i_inverse_dynamics_sparsity_out(int i);
double ansmc_table_i_inverse_dynamics_default_in(int i);
int ansmc_table_i_inverse_dynamics_checkout(void);
void ansmc_table_i_inverse_dynamics_release(int mem);
void ansmc_table_i_inverse_dynamics_incref(void);
void ansmc_table_i_inverse_dynamics_decref(void);

/*
 * ansmc_table_i_kinetic_energy: kinetic energy 1/2 dtheta_a' M dtheta_a.
 *
 *   arg[0] X          3x1   platform pose (x, y, phi) [m, m, rad]
 *   arg[1] dtheta_a   3x1   active joint rates [rad/s]
 *   res[0] T          1x1   kinetic energy 1/2 dtheta_a' M dtheta_a [J]
 *
 * Work: SZ_ARG 2, SZ_RES 1, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 372 = 367 arithmetic (73 add, 15 div, 210 mul, 9 sq, 54 sub, 6 twice) + 5 math (1 cos, 1 sin, 3 sqrt) + 0 other.
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_UNREACHABLE, ANSMC_STATUS_SINGULAR, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_kinetic_energy_SZ_ARG 2
#define ansmc_table_i_kinetic_energy_SZ_RES 1
#define ansmc_table_i_kinetic_energy_SZ_IW 0
#define ansmc_table_i_kinetic_energy_SZ_W 0
int ansmc_table_i_kinetic_energy(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_kinetic_energy_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_kinetic_energy_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_kinetic_energy_n_in(void);
int ansmc_table_i_kinetic_energy_n_out(void);
const char* ansmc_table_i_kinetic_energy_name_in(int i);
const char* ansmc_table_i_kinetic_energy_name_out(int i);
const int* ansmc_table_i_kinetic_energy_sparsity_in(int i);
const int* ansmc_table_i_kinetic_energy_sparsity_out(int i);
double ansmc_table_i_kinetic_energy_default_in(int i);
int ansmc_table_i_kinetic_energy_checkout(void);
void ansmc_table_i_kinetic_energy_release(int mem);
void ansmc_table_i_kinetic_energy_incref(void);
void ansmc_table_i_kinetic_energy_decref(void);

/*
 * ansmc_table_i_fk_step: one Newton step of forward kinematics X + J_X(X) wrap(theta_a - IK(X)).
 *
 *   arg[0] theta_a    3x1   active joint angles (absolute) [rad]
 *   arg[1] X          3x1   platform pose (x, y, phi) [m, m, rad]
 *   res[0] X_next     3x1   pose after one Newton step [m, m, rad]
 *
 * Work: SZ_ARG 2, SZ_RES 1, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 232 = 212 arithmetic (30 add, 15 div, 111 mul, 9 sq, 44 sub, 3 twice) + 14 math (3 atan, 4 cos, 4 sin, 3 sqrt) + 6 other (3 copysign, 3 lt).
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_fk_step_SZ_ARG 2
#define ansmc_table_i_fk_step_SZ_RES 1
#define ansmc_table_i_fk_step_SZ_IW 0
#define ansmc_table_i_fk_step_SZ_W 0
int ansmc_table_i_fk_step(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_fk_step_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_fk_step_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_fk_step_n_in(void);
int ansmc_table_i_fk_step_n_out(void);
const char* ansmc_table_i_fk_step_name_in(int i);
const char* ansmc_table_i_fk_step_name_out(int i);
const int* ansmc_table_i_fk_step_sparsity_in(int i);
const int* ansmc_table_i_fk_step_sparsity_out(int i);
double ansmc_table_i_fk_step_default_in(int i);
int ansmc_table_i_fk_step_checkout(void);
void ansmc_table_i_fk_step_release(int mem);
void ansmc_table_i_fk_step_incref(void);
void ansmc_table_i_fk_step_decref(void);

/*
 * ansmc_table_i_fk: forward kinematics: 6 Newton steps from X_guess, and the final residual.
 *
 *   arg[0] theta_a    3x1   active joint angles (absolute) [rad]
 *   arg[1] X_guess    3x1   starting pose of the Newton iteration, e.g. the previous sample's X [m, m, rad]
 *   res[0] X          3x1   platform pose (x, y, phi) [m, m, rad]
 *   res[1] residual   1x1   max |wrap(theta_a - IK(X))| at the returned X: reject X if not small [rad]
 *
 * Work: SZ_ARG 2, SZ_RES 2, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 1498 = 1389 arithmetic (204 add, 96 div, 720 mul, 63 sq, 285 sub, 21 twice) + 62 math (21 atan, 10 cos, 10 sin, 21 sqrt) + 47 other (21 copysign, 3 fabs, 2 fmax, 21 lt).
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_FK_NOT_CONVERGED, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_fk_SZ_ARG 2
#define ansmc_table_i_fk_SZ_RES 2
#define ansmc_table_i_fk_SZ_IW 0
#define ansmc_table_i_fk_SZ_W 0
int ansmc_table_i_fk(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_fk_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_fk_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_fk_n_in(void);
int ansmc_table_i_fk_n_out(void);
const char* ansmc_table_i_fk_name_in(int i);
const char* ansmc_table_i_fk_name_out(int i);
const int* ansmc_table_i_fk_sparsity_in(int i);
const int* ansmc_table_i_fk_sparsity_out(int i);
double ansmc_table_i_fk_default_in(int i);
int ansmc_table_i_fk_checkout(void);
void ansmc_table_i_fk_release(int mem);
void ansmc_table_i_fk_incref(void);
void ansmc_table_i_fk_decref(void);

/*
 * ansmc_table_i_pose_margins: what decides whether a pose X is usable: cos theta_p of each leg and the parallel singularity measure (the checks of the functions of X).
 *
 *   arg[0] X          3x1   platform pose (x, y, phi) [m, m, rad]
 *   res[0] cos_p      3x1   cos theta_p of each leg: reachable iff all lie in [-1, 1]; |sin theta_p| = sqrt(1 - cos_p^2) is the serial singularity measure [1]
 *   res[1] parallel   1x1   inverse condition number of the dimensionless platform Jacobian B diag(1, 1, 1/l3): 0 at a parallel singularity, 1 at best [1]
 *
 * Work: SZ_ARG 1, SZ_RES 2, SZ_IW 0, SZ_W 0 (iw, w may be NULL).
 * Operations: 250 = 234 arithmetic (48 add, 11 div, 99 mul, 27 sq, 41 sub, 8 twice) + 11 math (1 atan, 2 cos, 1 sin, 7 sqrt) + 5 other (4 fmax, 1 fmin).
 * Returns: ANSMC_STATUS_OK, ANSMC_STATUS_NONFINITE_INPUT, ANSMC_STATUS_NONFINITE_OUTPUT.
 */
#define ansmc_table_i_pose_margins_SZ_ARG 1
#define ansmc_table_i_pose_margins_SZ_RES 2
#define ansmc_table_i_pose_margins_SZ_IW 0
#define ansmc_table_i_pose_margins_SZ_W 0
int ansmc_table_i_pose_margins(const double** arg, double** res, int* iw, double* w, int mem);
int ansmc_table_i_pose_margins_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_pose_margins_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_pose_margins_n_in(void);
int ansmc_table_i_pose_margins_n_out(void);
const char* ansmc_table_i_pose_margins_name_in(int i);
const char* ansmc_table_i_pose_margins_name_out(int i);
const int* ansmc_table_i_pose_margins_sparsity_in(int i);
const int* ansmc_table_i_pose_margins_sparsity_out(int i);
double ansmc_table_i_pose_margins_default_in(int i);
int ansmc_table_i_pose_margins_checkout(void);
void ansmc_table_i_pose_margins_release(int mem);
void ansmc_table_i_pose_margins_incref(void);
void ansmc_table_i_pose_margins_decref(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ANSMC_TABLE_I_MODEL_DOUBLE_H */
