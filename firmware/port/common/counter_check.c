/*
 * counter_check.c: the instruction counter of a port against a loop of known length: SPIN
 * iterations of a two-instruction loop (decrement, branch), counted with port_counter_*()
 * less the cost of two back-to-back reads. Prints "C <iterations> <instructions> <overhead>";
 * a right counter gives about 2 x SPIN (tests/test_mcu_targets.py).
 */
#include <stdint.h>
#include <stdio.h>

#include "port.h"

#define SPIN 100000u

static void spin(uint32_t n)
{
#if defined(__arm__) && !defined(__thumb2__)
    __asm volatile("1: sub %0, #1\n\tbne 1b" : "+l"(n) : : "cc"); /* Thumb-1, divided syntax: flag-setting */
#elif defined(__arm__)
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+l"(n) : : "cc");
#elif defined(__riscv)
    __asm volatile("1: addi %0, %0, -1\n\tbnez %0, 1b" : "+r"(n));
#else
#error "counter_check.c: no loop for this architecture"
#endif
}

int main(void)
{
    uint32_t t0, t1, overhead;
    port_counter_start();
    t0 = port_counter_read();
    t1 = port_counter_read();
    overhead = port_counter_elapsed(t0, t1);
    t0 = port_counter_read();
    spin(SPIN);
    t1 = port_counter_read();
    printf("C %lu %lu %lu\n", (unsigned long)SPIN, (unsigned long)(port_counter_elapsed(t0, t1) - overhead),
           (unsigned long)overhead);
    return 0;
}
