# Cortex-M7, ARMv7E-M, double-precision FPU: qemu-system-arm -M mps2-an500 (Arm MPS2 AN500, code in SSRAM1, data in SSRAM2/3, SysTick at 25 MHz).
T_CC := arm-none-eabi-gcc
T_ARCH := -mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16
T_LDSCRIPT := port/m7/mps2_an500.ld
T_CPPFLAGS := -DPORT_NAME='"m7"' -DPORT_INSTR_PER_TICK_NUM=40u -DPORT_INSTR_PER_TICK_DEN=1u -DBOARD_CPU_HZ=25000000u
T_QEMU := qemu-system-arm
T_QEMU_MACHINE := mps2-an500
include port/cortex-m/cortex-m.mk
