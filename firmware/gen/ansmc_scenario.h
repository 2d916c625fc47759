/*
 * ansmc_scenario.h: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc mcu --write-sources`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 *
 * Constants of the paper's scenario (conventions §5) for the firmware, from ansmc.sim.Scenario.
 * Written by `ansmc mcu` (ansmc.mcu.write_firmware_sources). ANSMC_R(x) is the caller's
 * literal macro: x or x##f, so the values are literals of the build's precision.
 */

#ifndef ANSMC_SCENARIO_H
#define ANSMC_SCENARIO_H

/* Sample time, s. */
#define ANSMC_SCN_H ANSMC_R(0.001)
/* The controller's model is (1 - delta) M, (1 - delta) C. */
#define ANSMC_SCN_MODEL_SCALE ANSMC_R(0.9)
/* Period of the reference in samples (t is taken modulo it; 0: no wrap). */
#define ANSMC_SCN_PERIOD_TICKS 2000u
/* Home pose (m, m, rad), the FK's cold start, and its active joint angles (rad). */
#define ANSMC_SCN_HOME {ANSMC_R(0.25), ANSMC_R(0.14433756729740643), ANSMC_R(0.0)}
#define ANSMC_SCN_THETA_HOME {ANSMC_R(-0.4747537945225342), ANSMC_R(1.6196413078706617), ANSMC_R(-2.5691488969157295)}
/* smc: controller state length and xc(0) (0 values). */
#define ANSMC_SCN_SMC_NXC 0
#define ANSMC_SCN_SMC_XC0 {ANSMC_R(0.0)}
/* ansmc_pid: controller state length and xc(0) (27 values). */
#define ANSMC_SCN_ANSMC_PID_NXC 27
#define ANSMC_SCN_ANSMC_PID_XC0 {ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.1), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.1), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.1), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0)}
/* ansmc_itsm: controller state length and xc(0) (27 values). */
#define ANSMC_SCN_ANSMC_ITSM_NXC 27
#define ANSMC_SCN_ANSMC_ITSM_XC0 {ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.1), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.1), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.1), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0)}
/* computed_torque: controller state length and xc(0) (0 values). */
#define ANSMC_SCN_COMPUTED_TORQUE_NXC 0
#define ANSMC_SCN_COMPUTED_TORQUE_XC0 {ANSMC_R(0.0)}
/* super_twisting: controller state length and xc(0) (3 values). */
#define ANSMC_SCN_SUPER_TWISTING_NXC 3
#define ANSMC_SCN_SUPER_TWISTING_XC0 {ANSMC_R(0.0), ANSMC_R(0.0), ANSMC_R(0.0)}

#endif /* ANSMC_SCENARIO_H */
