# Cortex-M55, ARMv8.1-M, MVE and a double-precision FPU, Secure state: qemu-system-arm -M mps3-an547 (Arm MPS3 AN547 (SSE-300), code in the ITCM's Secure alias, data in the DTCM's, SysTick at 32 MHz).
T_CC := arm-none-eabi-gcc
T_ARCH := -mcpu=cortex-m55 -mthumb -mfloat-abi=hard
T_LDSCRIPT := port/m55/mps3_an547.ld
T_CPPFLAGS := -DPORT_NAME='"m55"' -DPORT_INSTR_PER_TICK_NUM=125u -DPORT_INSTR_PER_TICK_DEN=4u -DBOARD_CPU_HZ=32000000u
T_QEMU := qemu-system-arm
T_QEMU_MACHINE := mps3-an547
include port/cortex-m/cortex-m.mk
