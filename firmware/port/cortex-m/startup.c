/*
 * Startup code of every Cortex-M target (M0, M3, M4F, M7, M33, M55 under QEMU): vector
 * table and reset handler. The reset handler enables the FPU (and on the M55 the MVE,
 * which the same CPACR bits cover) before any floating-point instruction runs, where the
 * build has one (__ARM_FP), copies .data, zeroes .bss, then calls platform_init() (the
 * semihosting harness opens its monitor handles there) and main(); main's return value
 * goes to platform_exit() (semihosting SYS_EXIT under QEMU).
 */
#include <stdint.h>

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern uint32_t __stack_top[];

int main(void);
void Reset_Handler(void);
void Default_Handler(void);
void platform_init(void);
__attribute__((noreturn)) void platform_exit(int status);

/* Every handler not defined elsewhere stops in Default_Handler. */
void NMI_Handler(void) __attribute__((weak, alias("Default_Handler")));
void HardFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void MemManage_Handler(void) __attribute__((weak, alias("Default_Handler")));
void BusFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void UsageFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SVC_Handler(void) __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));

typedef void (*vector_t)(void);

__attribute__((section(".isr_vector"), used))
static const vector_t vectors[16] = {
    (vector_t)(uintptr_t)__stack_top,
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    0, 0, 0, 0,
    SVC_Handler,
    0,
    0,
    PendSV_Handler,
    SysTick_Handler,
};

#if defined(__ARM_FP)
#define SCB_CPACR (*(volatile uint32_t*)0xE000ED88u)
#endif

__attribute__((noreturn)) void Reset_Handler(void)
{
    uint32_t *src, *dst;
#if defined(__ARM_FP)
    /* CP10 and CP11 full access: the FPU, before any float instruction. */
    SCB_CPACR |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");
#endif
    for (src = __data_load, dst = __data_start; dst < __data_end;) {
        *dst++ = *src++;
    }
    for (dst = __bss_start; dst < __bss_end;) {
        *dst++ = 0u;
    }
    platform_init();
    platform_exit(main());
}

void Default_Handler(void)
{
    for (;;) {
    }
}

/* newlib's exit() calls these; nothing to do here. */
void _init(void) {}
void _fini(void) {}
