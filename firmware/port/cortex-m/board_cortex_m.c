/*
 * board_cortex_m.c: the stand-alone image's board on a Cortex-M under QEMU: SysTick at the
 * loop rate from the core clock BOARD_CPU_HZ (the machine's: 25 MHz on MPS2), and the exit
 * by semihosting SYS_EXIT_EXTENDED with a status (no semihosting library, no stdio).
 */
#include <stdint.h>

#include "board.h"

#ifndef BOARD_CPU_HZ
#define BOARD_CPU_HZ 25000000u
#endif

#define SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t*)0xE000E018u)

void SysTick_Handler(void);

void SysTick_Handler(void)
{
    board_tick();
}

void board_timer_start(uint32_t hz)
{
    SYST_RVR = BOARD_CPU_HZ / hz - 1u;
    SYST_CVR = 0u;
    SYST_CSR = 0x7u; /* processor clock, interrupt, enabled */
}

void board_timer_stop(void)
{
    SYST_CSR = 0u;
}

void board_wait(void)
{
    __asm volatile("wfi");
}

void platform_init(void);
__attribute__((noreturn)) void platform_exit(int status);

void platform_init(void) {}

/* Semihosting SYS_EXIT_EXTENDED (0x20): ADP_Stopped_ApplicationExit with a status. */
__attribute__((noreturn)) void platform_exit(int status)
{
    static uint32_t block[2];
    block[0] = 0x20026u;
    block[1] = (uint32_t)status;
    for (;;) {
        register uint32_t r0 __asm("r0") = 0x20u;
        register uint32_t* r1 __asm("r1") = block;
        __asm volatile("bkpt 0xab" : : "r"(r0), "r"(r1) : "memory");
    }
}
