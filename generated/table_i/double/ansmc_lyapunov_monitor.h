/*
 * ansmc_lyapunov_monitor.h: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc codegen [--geometry FILE]`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 * Precision: double (casadi_real = double, casadi_int = int).
 *
 * Group 'lyapunov_monitor': ansmc_table_i_sliding_energy, ansmc_table_i_sliding_energy_rate.
 *
 * Calling convention (CasADi's), for every function f below:
 *   int f(const double** arg, double** res, int* iw, double* w, int mem);
 * arg[i] points to input i and res[i] to output i, each a dense array; matrices are
 * column-major (M[i + 3*j] is M_ij). A NULL arg[i] reads as zeros; a NULL res[i] is not
 * written. arg and res have room for f_SZ_ARG and f_SZ_RES pointers; iw and w are caller-owned
 * work arrays of f_SZ_IW ints and f_SZ_W reals. mem: pass 0. Returns 0.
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
 * Work: SZ_ARG 2, SZ_RES 1, SZ_IW 0, SZ_W 0 (iw, w may be NULL); stack: at most 6 local reals (48 B).
 * Operations: 27 = 27 arithmetic (8 add, 19 mul) + 0 math + 0 other.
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
 * Work: SZ_ARG 4, SZ_RES 1, SZ_IW 0, SZ_W 0 (iw, w may be NULL); stack: at most 7 local reals (56 B).
 * Operations: 54 = 54 arithmetic (17 add, 37 mul) + 0 math + 0 other.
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

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ANSMC_TABLE_I_LYAPUNOV_MONITOR_DOUBLE_H */
