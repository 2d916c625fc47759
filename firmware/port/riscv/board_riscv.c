/*
 * board_riscv.c: the stand-alone image's board on QEMU's RISC-V virt machine (machine
 * mode): the CLINT's machine timer (mtime at BOARD_TIMER_HZ, 10 MHz on virt) interrupts at
 * the loop rate, and the exit goes through the machine's test finisher (SiFive test device
 * at 0x100000: 0x5555 passes, status << 16 | 0x3333 fails with a status). No semihosting,
 * no stdio.
 */
#include <stdint.h>

#include "board.h"

#ifndef BOARD_TIMER_HZ
#define BOARD_TIMER_HZ 10000000u
#endif

#define CLINT_MTIMECMP_LO (*(volatile uint32_t*)0x02004000u)
#define CLINT_MTIMECMP_HI (*(volatile uint32_t*)0x02004004u)
#define CLINT_MTIME_LO (*(volatile uint32_t*)0x0200BFF8u)
#define CLINT_MTIME_HI (*(volatile uint32_t*)0x0200BFFCu)
#define TEST_FINISHER (*(volatile uint32_t*)0x00100000u)
#define MIE_MTIE 0x80u
#define MSTATUS_MIE 0x8u

static uint64_t next;
static uint32_t period;

static uint64_t mtime(void)
{
    uint32_t hi, lo;
    do {
        hi = CLINT_MTIME_HI;
        lo = CLINT_MTIME_LO;
    } while (hi != CLINT_MTIME_HI);
    return ((uint64_t)hi << 32) | lo;
}

static void set_mtimecmp(uint64_t t)
{
    CLINT_MTIMECMP_HI = 0xFFFFFFFFu; /* no spurious interrupt while the halves change */
    CLINT_MTIMECMP_LO = (uint32_t)t;
    CLINT_MTIMECMP_HI = (uint32_t)(t >> 32);
}

/* The only trap expected: the machine timer. Saves every caller-saved register (ISR). */
__attribute__((interrupt("machine"), aligned(4))) static void trap_handler(void)
{
    next += period;
    set_mtimecmp(next);
    board_tick();
}

void board_timer_start(uint32_t hz)
{
    period = BOARD_TIMER_HZ / hz;
    next = mtime() + period;
    set_mtimecmp(next);
    __asm volatile("csrw mtvec, %0" : : "r"((uintptr_t)trap_handler));
    __asm volatile("csrs mie, %0" : : "r"(MIE_MTIE));
    __asm volatile("csrs mstatus, %0" : : "r"(MSTATUS_MIE));
}

void board_timer_stop(void)
{
    __asm volatile("csrc mie, %0" : : "r"(MIE_MTIE));
    __asm volatile("csrc mstatus, %0" : : "r"(MSTATUS_MIE));
}

void board_wait(void)
{
    __asm volatile("wfi");
}

void platform_init(void);
__attribute__((noreturn)) void platform_exit(int status);

void platform_init(void) {}

__attribute__((noreturn)) void platform_exit(int status)
{
    for (;;) {
        TEST_FINISHER = status == 0 ? 0x5555u : ((uint32_t)status << 16) | 0x3333u;
    }
}
