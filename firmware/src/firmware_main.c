/*
 * firmware_main.c: the control loop as a stand-alone firmware image (what the flash and
 * RAM figures measure): SysTick interrupts at 1 kHz, the handler reads the joints, calls
 * ansmc_ctrl_step() and writes the torques. No semihosting, no stdio, no heap.
 *
 * The board layer is a stub: a real board reads encoders and drives its motor current
 * loops in board_read_joints() and board_write_torques(). Here the joints sit at home and
 * the image stops itself after DEMO_TICKS samples (semihosting SYS_EXIT, under QEMU), with
 * exit status 0 when the controller reported no fault and produced finite torques.
 */
#include <math.h>
#include <stdint.h>

#include "ansmc_ctrl.h"
#include "ansmc_scenario.h"

#if defined(ANSMC_TABLE_I_FLOAT)
#define ANSMC_R(x) x##f
#else
#define ANSMC_R(x) x
#endif

/* Core clock of the board: 25 MHz on QEMU's MPS2; e.g. 168000000 on an STM32F4. */
#ifndef BOARD_CPU_HZ
#define BOARD_CPU_HZ 25000000u
#endif
#define LOOP_HZ 1000u
#define DEMO_TICKS 20u

#define SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t*)0xE000E018u)

static volatile uint32_t ticks;
static volatile int bad;

static void board_read_joints(ansmc_real theta_a[3], ansmc_real dtheta_a[3])
{
    static const ansmc_real home[3] = ANSMC_SCN_THETA_HOME;
    int i;
    for (i = 0; i < 3; ++i) {
        theta_a[i] = home[i];
        dtheta_a[i] = 0;
    }
}

static void board_write_torques(const ansmc_real tau[3])
{
    int i;
    for (i = 0; i < 3; ++i) {
        if (!isfinite(tau[i])) {
            bad = 1;
        }
    }
}

void SysTick_Handler(void)
{
    ansmc_real theta_a[3], dtheta_a[3], tau[3];
    board_read_joints(theta_a, dtheta_a);
    ansmc_ctrl_step(theta_a, dtheta_a, tau);
    board_write_torques(tau);
    ticks++;
}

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

int main(void)
{
    ansmc_real theta_a[3], dtheta_a[3];
    board_read_joints(theta_a, dtheta_a);
    if (ansmc_ctrl_init(theta_a) != ANSMC_CTRL_OK) {
        return 2;
    }
    SYST_RVR = BOARD_CPU_HZ / LOOP_HZ - 1u;
    SYST_CVR = 0u;
    SYST_CSR = 0x7u; /* processor clock, interrupt, enabled */
    while (ticks < DEMO_TICKS) {
        __asm volatile("wfi");
    }
    SYST_CSR = 0u;
    return (bad || ansmc_ctrl_telemetry()->fault != ANSMC_CTRL_OK) ? 1 : 0;
}
