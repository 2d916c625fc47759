# Cortex-M3, ARMv7-M, no FPU: qemu-system-arm -M mps2-an385 (Arm MPS2 AN385, code in SSRAM1, data in SSRAM2/3, SysTick at 25 MHz).
T_CC := arm-none-eabi-gcc
T_ARCH := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
T_LDSCRIPT := port/m3/mps2_an385.ld
T_CPPFLAGS := -DPORT_NAME='"m3"' -DPORT_INSTR_PER_TICK_NUM=40u -DPORT_INSTR_PER_TICK_DEN=1u -DBOARD_CPU_HZ=25000000u
T_QEMU := qemu-system-arm
T_QEMU_MACHINE := mps2-an385
include port/cortex-m/cortex-m.mk
