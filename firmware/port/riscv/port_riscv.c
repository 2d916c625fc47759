/*
 * port_riscv.c: the harness' platform on RISC-V under QEMU (virt, machine mode): stdio and
 * exit status by semihosting (picolibc's libsemihost), minstret as the instruction counter
 * (instructions retired, exact under -icount shift=0); stack painting: port/common/stack_paint.c.
 */
#include <stdint.h>
#include <stdlib.h>

#include "port.h"

const char port_name[] = PORT_NAME;
const uint32_t port_instructions_per_tick = 1u;

void platform_init(void);
__attribute__((noreturn)) void platform_exit(int status);

void platform_init(void) {}

__attribute__((noreturn)) void platform_exit(int status)
{
    exit(status);
}

void port_counter_start(void) {}

uint32_t port_counter_read(void)
{
    uint32_t n;
    __asm volatile("csrr %0, minstret" : "=r"(n));
    return n;
}

uint32_t port_counter_elapsed(uint32_t from, uint32_t to)
{
    return to - from;
}
