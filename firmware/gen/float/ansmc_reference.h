/*
 * ansmc_reference.h: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc mcu --write-sources`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 * Precision: float, true single precision (casadi_real = float, casadi_int = int; float math functions sinf, cosf, expf, sqrtf, powf, atan2f... and f-suffixed literals).
 *
 * Group 'reference': ansmc_table_i_reference.
 *
 * Calling convention (CasADi's), for every function f below:
 *   int f(const float** arg, float** res, int* iw, float* w, int mem);
 * arg[i] points to input i and res[i] to output i, each a dense array; matrices are
 * column-major (M[i + 3*j] is M_ij). A NULL arg[i] reads as zeros; a NULL res[i] is not
 * written. arg and res have room for f_SZ_ARG and f_SZ_RES pointers; iw and w are caller-owned
 * work arrays of f_SZ_IW ints and f_SZ_W reals. mem: pass 0. Returns 0.
 * No heap, no mutable static state: reentrant, and safe to call from an interrupt.
 */
#ifndef ANSMC_TABLE_I_REFERENCE_FLOAT_H
#define ANSMC_TABLE_I_REFERENCE_FLOAT_H

#ifdef __cplusplus
extern "C" {
#endif

/* The real type of this build. One translation unit sees one precision. */
#ifdef ANSMC_TABLE_I_DOUBLE
#error "ansmc_reference.h (float) included together with a double header of table_i"
#endif
#define ANSMC_TABLE_I_FLOAT 1
#define ANSMC_TABLE_I_REAL float

/* The CasADi version, and sizeof(casadi_int), sizeof(casadi_real) of this file. */
void ansmc_table_i_reference_casadi_version(int* major, int* minor, int* patch);
int ansmc_table_i_reference_casadi_int_size(void);
int ansmc_table_i_reference_casadi_real_size(void);

/*
 * ansmc_table_i_reference: the paper's reference (eq. 30, circle about home) in the active joints, exact derivatives: theta_d(t), dtheta_d(t), ddtheta_d(t).
 *
 *   arg[0] t          1x1   time of the sample [s]
 *   res[0] theta_d    3x1   desired joint angles [rad]
 *   res[1] dtheta_d   3x1   desired joint rates [rad/s]
 *   res[2] ddtheta_d  3x1   desired joint accelerations [rad/s^2]
 *
 * Work: SZ_ARG 1, SZ_RES 3, SZ_IW 0, SZ_W 0 (iw, w may be NULL); stack: at most 28 local reals (112 B).
 * Operations: 200 = 186 arithmetic (35 add, 9 div, 100 mul, 9 sq, 27 sub, 6 twice) + 8 math (3 atan, 1 cos, 1 sin, 3 sqrt) + 6 other (3 copysign, 3 lt).
 */
#define ansmc_table_i_reference_SZ_ARG 1
#define ansmc_table_i_reference_SZ_RES 3
#define ansmc_table_i_reference_SZ_IW 0
#define ansmc_table_i_reference_SZ_W 0
int ansmc_table_i_reference(const float** arg, float** res, int* iw, float* w, int mem);
int ansmc_table_i_reference_work(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_reference_work_bytes(int* sz_arg, int* sz_res, int* sz_iw, int* sz_w);
int ansmc_table_i_reference_n_in(void);
int ansmc_table_i_reference_n_out(void);
const char* ansmc_table_i_reference_name_in(int i);
const char* ansmc_table_i_reference_name_out(int i);
const int* ansmc_table_i_reference_sparsity_in(int i);
const int* ansmc_table_i_reference_sparsity_out(int i);
float ansmc_table_i_reference_default_in(int i);
int ansmc_table_i_reference_checkout(void);
void ansmc_table_i_reference_release(int mem);
void ansmc_table_i_reference_incref(void);
void ansmc_table_i_reference_decref(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ANSMC_TABLE_I_REFERENCE_FLOAT_H */
