/*
 * port_host.c: the harness' platform on the development host: stdio, no instruction
 * counter, no stack painting.
 */
#include <stdint.h>

#include "port.h"

const char port_name[] = "host";
const uint32_t port_instructions_per_tick = 0u;

void port_counter_start(void) {}

uint32_t port_counter_read(void)
{
    return 0u;
}

uint32_t port_counter_elapsed(uint32_t from, uint32_t to)
{
    return to - from;
}

int port_stack_paint(uint32_t bytes)
{
    (void)bytes;
    return 0;
}

uint32_t port_stack_used(void)
{
    return 0u;
}
