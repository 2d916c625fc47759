/*
 * firmware_main.c: the control loop as a stand-alone firmware image (what the flash and
 * RAM figures measure): the board's timer interrupts at 1 kHz (board.h: SysTick on a
 * Cortex-M, the machine timer on RISC-V), the handler reads the joints, calls
 * ansmc_ctrl_step() and writes the torques. No semihosting, no stdio, no heap.
 *
 * The board layer is a stub: a real board reads encoders and drives its motor current
 * loops in board_read_joints() and board_write_torques(). Here the joints sit at home and
 * the image stops itself after DEMO_TICKS samples (the board's exit, under QEMU), with
 * exit status 0 when the controller reported no fault and produced finite torques.
 */
#include <math.h>
#include <stdint.h>

#include "ansmc_ctrl.h"
#include "ansmc_scenario.h"
#include "board.h"

#if defined(ANSMC_ROBOT_FLOAT)
#define ANSMC_R(x) x##f
#else
#define ANSMC_R(x) x
#endif

#define LOOP_HZ 1000u
#define DEMO_TICKS 20u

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

void board_tick(void)
{
    ansmc_real theta_a[3], dtheta_a[3], tau[3];
    board_read_joints(theta_a, dtheta_a);
    ansmc_ctrl_step(theta_a, dtheta_a, tau);
    board_write_torques(tau);
    ticks++;
}

int main(void)
{
    ansmc_real theta_a[3], dtheta_a[3];
    board_read_joints(theta_a, dtheta_a);
    if (ansmc_ctrl_init(theta_a) != ANSMC_CTRL_OK) {
        return 2;
    }
    board_timer_start(LOOP_HZ);
    while (ticks < DEMO_TICKS) {
        board_wait();
    }
    board_timer_stop();
    return (bad || ansmc_ctrl_telemetry()->fault != ANSMC_CTRL_OK) ? 1 : 0;
}
