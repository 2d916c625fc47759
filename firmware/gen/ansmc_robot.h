/*
 * ansmc_robot.h: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc mcu --write-sources`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 *
 * The robot the firmware is built for: the names of its generated C, so that the firmware's
 * sources serve any robot. Include it after a generated header (ansmc_model.h, ansmc_plant.h):
 * ANSMC_ROBOT_FLOAT follows the precision macro that header defines.
 * Written by `ansmc mcu` (ansmc.mcu.write_firmware_sources).
 */

#ifndef ANSMC_ROBOT_H
#define ANSMC_ROBOT_H

/* The robot's name. */
#define ANSMC_ROBOT_NAME "table_i"
/* ANSMC_FN(fk_step) is ansmc_table_i_fk_step; also the _SZ_ARG and _SZ_RES macros. */
#define ANSMC_FN(name) ansmc_table_i_##name
/* The build's real type, and ANSMC_ROBOT_FLOAT defined in a single-precision build. */
#define ANSMC_ROBOT_REAL ANSMC_TABLE_I_REAL
#if defined(ANSMC_TABLE_I_FLOAT)
#define ANSMC_ROBOT_FLOAT 1
#endif

#endif /* ANSMC_ROBOT_H */
