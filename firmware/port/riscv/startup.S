/*
 * Startup code of the RISC-V targets (rv32imafc on QEMU's virt machine, machine mode):
 * stack and global pointers, the FPU enabled (mstatus.FS = initial) before any
 * floating-point instruction runs where the build has one (__riscv_flen), .data copied
 * from its load image, .bss zeroed, then platform_init() and main(); main's return value
 * goes to platform_exit().
 */
    .section .text.init, "ax", @progbits
    .globl _start
    .type _start, @function
_start:
    .option push
    .option norelax
    la gp, __global_pointer$
    .option pop
    la sp, __stack_top
#if defined(__riscv_flen)
    li t0, 0x2000              /* mstatus.FS = 01 (initial) */
    csrs mstatus, t0
    csrw fcsr, zero
#endif
    la t0, __data_load
    la t1, __data_start
    la t2, __data_end
1:  bgeu t1, t2, 2f
    lw t3, 0(t0)
    sw t3, 0(t1)
    addi t0, t0, 4
    addi t1, t1, 4
    j 1b
2:  la t1, __bss_start
    la t2, __bss_end
3:  bgeu t1, t2, 4f
    sw zero, 0(t1)
    addi t1, t1, 4
    j 3b
4:  call platform_init
    call main
    call platform_exit
5:  j 5b
    .size _start, . - _start
