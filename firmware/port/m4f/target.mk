# Cortex-M4F, ARMv7E-M, single-precision FPU: qemu-system-arm -M mps2-an386 (Arm MPS2 AN386, code in SSRAM1, data in SSRAM2/3, SysTick at 25 MHz).
T_CC := arm-none-eabi-gcc
T_ARCH := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
T_LDSCRIPT := port/m4f/mps2_an386.ld
T_CPPFLAGS := -DPORT_NAME='"m4f"' -DPORT_INSTR_PER_TICK_NUM=40u -DPORT_INSTR_PER_TICK_DEN=1u -DBOARD_CPU_HZ=25000000u
T_QEMU := qemu-system-arm
T_QEMU_MACHINE := mps2-an386
include port/cortex-m/cortex-m.mk
