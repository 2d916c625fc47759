/*
 * port_cortex_m.c: the harness' platform on a Cortex-M under QEMU: semihosting (librdimon)
 * for the log and exit status, SysTick as the instruction counter (stack painting:
 * port/common/stack_paint.c).
 *
 * The build defines PORT_NAME (the target's name, "m4f") and the instructions one SysTick
 * tick stands for as a fraction PORT_INSTR_PER_TICK_NUM / PORT_INSTR_PER_TICK_DEN: QEMU's
 * -icount shift=0 runs one instruction per virtual ns and SysTick counts the machine's
 * system clock (25 MHz on MPS2: 40/1; 20 MHz on the AN505: 50/1; 32 MHz on the AN547:
 * 125/4; 16 MHz on the micro:bit: 125/2). port_counter_elapsed() returns instructions.
 */
#include <stdint.h>
#include <stdlib.h>

#include "port.h"

extern void initialise_monitor_handles(void);

const char port_name[] = PORT_NAME;
const uint32_t port_instructions_per_tick = 1u;

#define SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t*)0xE000E018u)
#define SYST_MASK 0x00FFFFFFu

void platform_init(void)
{
    initialise_monitor_handles();
}

__attribute__((noreturn)) void platform_exit(int status)
{
    exit(status);
}

void port_counter_start(void)
{
    SYST_RVR = SYST_MASK;
    SYST_CVR = 0u;
    SYST_CSR = 0x5u; /* processor clock, no interrupt, enabled */
}

uint32_t port_counter_read(void)
{
    /* SysTick counts down: return an up-counting value. */
    return SYST_MASK - SYST_CVR;
}

uint32_t port_counter_elapsed(uint32_t from, uint32_t to)
{
    /* At most 2^24 ticks times a numerator <= 128: no overflow. */
    return ((to - from) & SYST_MASK) * PORT_INSTR_PER_TICK_NUM / PORT_INSTR_PER_TICK_DEN;
}
