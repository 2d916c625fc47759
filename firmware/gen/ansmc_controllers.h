/*
 * ansmc_controllers.h: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc mcu --write-sources`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 *
 * The controller component of the loop, one per registered controller: the build defines
 * ANSMC_CTRL_<NAME> (firmware/Makefile, from gen/controllers.mk). Include it after
 * ansmc_robot.h (ANSMC_FN) and ansmc_scenario.h. Written by `ansmc mcu`.
 */

#ifndef ANSMC_CONTROLLERS_H
#define ANSMC_CONTROLLERS_H

#if defined(ANSMC_CTRL_SMC)
#include "ansmc_ctrl_smc.h"
#define CTRL(name) ANSMC_FN(smc_ctrl##name)
#define CTRL_NAME "smc"
#elif defined(ANSMC_CTRL_ANSMC_PID)
#include "ansmc_ctrl_ansmc_pid.h"
#define CTRL(name) ANSMC_FN(ansmc_pid_ctrl##name)
#define CTRL_NAME "ansmc_pid"
#elif defined(ANSMC_CTRL_ANSMC_ITSM)
#include "ansmc_ctrl_ansmc_itsm.h"
#define CTRL(name) ANSMC_FN(ansmc_itsm_ctrl##name)
#define CTRL_NAME "ansmc_itsm"
#elif defined(ANSMC_CTRL_COMPUTED_TORQUE)
#include "ansmc_ctrl_computed_torque.h"
#define CTRL(name) ANSMC_FN(computed_torque_ctrl##name)
#define CTRL_NAME "computed_torque"
#elif defined(ANSMC_CTRL_SUPER_TWISTING)
#include "ansmc_ctrl_super_twisting.h"
#define CTRL(name) ANSMC_FN(super_twisting_ctrl##name)
#define CTRL_NAME "super_twisting"
#else
#error "define ANSMC_CTRL_<NAME> for one of: smc ansmc_pid ansmc_itsm computed_torque super_twisting"
#endif

#endif /* ANSMC_CONTROLLERS_H */
