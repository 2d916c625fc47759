/*
 * stack_paint.c: stack high-water measurement of the harness on every target (port.h):
 * paint the bytes below the caller's frame with a pattern, and later find the deepest word
 * that was overwritten.
 */
#include <stdint.h>

#include "port.h"

#define PAINT 0xC5A5C5A5u
#define PAINT_GAP 128u /* bytes left below the caller's frame for the painting call itself */

static uint32_t* paint_lo;
static uint32_t* paint_hi;

int port_stack_paint(uint32_t bytes)
{
    uint32_t* p;
    /* This function's frame: the caller's stack pointer, less this frame. */
    const uintptr_t here = (uintptr_t)__builtin_frame_address(0);
    paint_hi = (uint32_t*)((here - PAINT_GAP) & ~(uintptr_t)3u);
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
