# Cortex-M0, ARMv6-M, no FPU: qemu-system-arm -M microbit (the nRF51822 of the BBC micro:bit, 256 KiB flash, 16 KiB RAM, SysTick at 16 MHz).
T_CC := arm-none-eabi-gcc
T_ARCH := -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
T_LDSCRIPT := port/m0/nrf51.ld
T_CPPFLAGS := -DPORT_NAME='"m0"' -DPORT_INSTR_PER_TICK_NUM=125u -DPORT_INSTR_PER_TICK_DEN=2u -DBOARD_CPU_HZ=16000000u
T_QEMU := qemu-system-arm
T_QEMU_MACHINE := microbit
include port/cortex-m/cortex-m.mk
