/*
 * port_m4.c: the harness' platform on the Cortex-M4F under QEMU (mps2-an386): semihosting
 * (librdimon) for the log and exit status, SysTick as the instruction counter, stack painting.
 */
#include <stdint.h>
#include <stdlib.h>

#include "port.h"

extern void initialise_monitor_handles(void);

const char port_name[] = "m4";
const uint32_t port_instructions_per_tick = 40u;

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
    return (to - from) & SYST_MASK;
}

#define PAINT 0xC5A5C5A5u
#define PAINT_GAP 128u /* bytes left below the caller's frame for the painting call itself */

static uint32_t* paint_lo;
static uint32_t* paint_hi;

int port_stack_paint(uint32_t bytes)
{
    uint32_t* p;
    uint32_t here;
    __asm volatile("mov %0, sp" : "=r"(here));
    paint_hi = (uint32_t*)((here - PAINT_GAP) & ~3u);
    paint_lo = paint_hi - bytes / 4u;
    for (p = paint_lo; p < paint_hi; ++p) {
        *(volatile uint32_t*)p = PAINT;
    }
    return 1;
}

uint32_t port_stack_used(void)
{
    const uint32_t* p = paint_lo;
    while (p < paint_hi && *(volatile const uint32_t*)p == PAINT) {
        ++p;
    }
    /* Depth below the caller's stack pointer at paint time. */
    return (uint32_t)((uintptr_t)paint_hi - (uintptr_t)p) + PAINT_GAP;
}
