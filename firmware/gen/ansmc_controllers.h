/*
 * ansmc_controllers.h: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc mcu --write-sources`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 *
 * The control law of the loop, one per registered controller: the build defines
 * ANSMC_CTRL_<NAME> (firmware/Makefile, from gen/controllers.mk). Include it after
 * ansmc_robot.h (ANSMC_FN) and ansmc_scenario.h. Written by `ansmc mcu`.
 */

#ifndef ANSMC_CONTROLLERS_H
#define ANSMC_CONTROLLERS_H

#if defined(ANSMC_CTRL_SMC)
#include "ansmc_smc.h"
#define CTRL_LAW ANSMC_FN(smc_step)
#define CTRL_SZ_ARG ANSMC_FN(smc_step_SZ_ARG)
#define CTRL_SZ_RES ANSMC_FN(smc_step_SZ_RES)
#define CTRL_NAME "smc"
#define CTRL_NXC ANSMC_SCN_SMC_NXC
#define CTRL_XC0 ANSMC_SCN_SMC_XC0
#elif defined(ANSMC_CTRL_ANSMC_PID)
#include "ansmc_ansmc_pid.h"
#define CTRL_LAW ANSMC_FN(ansmc_pid_step)
#define CTRL_SZ_ARG ANSMC_FN(ansmc_pid_step_SZ_ARG)
#define CTRL_SZ_RES ANSMC_FN(ansmc_pid_step_SZ_RES)
#define CTRL_NAME "ansmc_pid"
#define CTRL_NXC ANSMC_SCN_ANSMC_PID_NXC
#define CTRL_XC0 ANSMC_SCN_ANSMC_PID_XC0
#elif defined(ANSMC_CTRL_ANSMC_ITSM)
#include "ansmc_ansmc_itsm.h"
#define CTRL_LAW ANSMC_FN(ansmc_itsm_step)
#define CTRL_SZ_ARG ANSMC_FN(ansmc_itsm_step_SZ_ARG)
#define CTRL_SZ_RES ANSMC_FN(ansmc_itsm_step_SZ_RES)
#define CTRL_NAME "ansmc_itsm"
#define CTRL_NXC ANSMC_SCN_ANSMC_ITSM_NXC
#define CTRL_XC0 ANSMC_SCN_ANSMC_ITSM_XC0
#elif defined(ANSMC_CTRL_COMPUTED_TORQUE)
#include "ansmc_computed_torque.h"
#define CTRL_LAW ANSMC_FN(computed_torque_step)
#define CTRL_SZ_ARG ANSMC_FN(computed_torque_step_SZ_ARG)
#define CTRL_SZ_RES ANSMC_FN(computed_torque_step_SZ_RES)
#define CTRL_NAME "computed_torque"
#define CTRL_NXC ANSMC_SCN_COMPUTED_TORQUE_NXC
#define CTRL_XC0 ANSMC_SCN_COMPUTED_TORQUE_XC0
#elif defined(ANSMC_CTRL_SUPER_TWISTING)
#include "ansmc_super_twisting.h"
#define CTRL_LAW ANSMC_FN(super_twisting_step)
#define CTRL_SZ_ARG ANSMC_FN(super_twisting_step_SZ_ARG)
#define CTRL_SZ_RES ANSMC_FN(super_twisting_step_SZ_RES)
#define CTRL_NAME "super_twisting"
#define CTRL_NXC ANSMC_SCN_SUPER_TWISTING_NXC
#define CTRL_XC0 ANSMC_SCN_SUPER_TWISTING_XC0
#else
#error "define ANSMC_CTRL_<NAME> for one of: smc ansmc_pid ansmc_itsm computed_torque super_twisting"
#endif

#endif /* ANSMC_CONTROLLERS_H */
