/*
 * board.h: what the stand-alone firmware image (src/firmware_main.c) needs from the board
 * it runs on: a periodic timer interrupt and a way to stop. Implemented per architecture in
 * port/cortex-m/board_cortex_m.c (SysTick, semihosting exit) and port/riscv/board_riscv.c
 * (the CLINT's machine timer, the virt machine's test finisher).
 */
#ifndef ANSMC_BOARD_H
#define ANSMC_BOARD_H

#include <stdint.h>

/* The application's loop body; the board's timer interrupt calls it at the rate asked for. */
void board_tick(void);

/* Start the periodic interrupt at hz (the core clock BOARD_CPU_HZ of the build divided down). */
void board_timer_start(uint32_t hz);

/* Stop it. */
void board_timer_stop(void);

/* Sleep until the next interrupt. */
void board_wait(void);

#endif /* ANSMC_BOARD_H */
