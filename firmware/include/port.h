/*
 * port.h: what the test harness needs from the platform it runs on (port/cortex-m,
 * port/riscv, port/host).
 */
#ifndef ANSMC_PORT_H
#define ANSMC_PORT_H

#include <stdint.h>

/* Platform name, for the harness' log (the target's name, "m4f", or "host"). */
extern const char port_name[];

/*
 * A free-running counter of ticks and the instructions one tick stands for (0: no counter).
 * port_counter_elapsed() gives the ticks between two reads. On a Cortex-M the counter is
 * SysTick under QEMU -icount shift=0 and the port converts its ticks into instructions
 * (one tick per instruction); on RISC-V it is minstret, instructions retired.
 */
extern const uint32_t port_instructions_per_tick;
void port_counter_start(void);
uint32_t port_counter_read(void);
uint32_t port_counter_elapsed(uint32_t from, uint32_t to);

/*
 * Stack high-water measurement: paint the `bytes` below the caller's stack frame with a
 * pattern, run code, then port_stack_used() gives the depth below the painted top that
 * was overwritten. port_stack_paint() returns 0 where this is not supported (the host).
 */
int port_stack_paint(uint32_t bytes);
uint32_t port_stack_used(void);

#endif /* ANSMC_PORT_H */
