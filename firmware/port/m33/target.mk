# Cortex-M33, ARMv8-M Mainline, single-precision FPU, Secure state: qemu-system-arm -M mps2-an505 (Arm MPS2 AN505 (SSE-200), code in SSRAM1's Secure alias, data in SSRAM2's, SysTick at 20 MHz).
T_CC := arm-none-eabi-gcc
T_ARCH := -mcpu=cortex-m33 -mthumb -mfloat-abi=hard -mfpu=fpv5-sp-d16
T_LDSCRIPT := port/m33/mps2_an505.ld
T_CPPFLAGS := -DPORT_NAME='"m33"' -DPORT_INSTR_PER_TICK_NUM=50u -DPORT_INSTR_PER_TICK_DEN=1u -DBOARD_CPU_HZ=20000000u
T_QEMU := qemu-system-arm
T_QEMU_MACHINE := mps2-an505
include port/cortex-m/cortex-m.mk
