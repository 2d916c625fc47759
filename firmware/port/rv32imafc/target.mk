# RV32IMAFC (single-precision FPU, compressed): qemu-system-riscv32 -M virt -bios none,
# machine mode; gcc-riscv64-unknown-elf with picolibc (its libm: see the README's mcu section
# for how it agrees with the host's newlib libm).
T_CC := riscv64-unknown-elf-gcc
T_AR := riscv64-unknown-elf-ar
T_SIZE := riscv64-unknown-elf-size
T_ARCH := -march=rv32imafc -mabi=ilp32f -mcmodel=medany --specs=picolibc.specs
T_CPPFLAGS := -DPORT_NAME='"rv32imafc"' -DBOARD_TIMER_HZ=10000000u
T_LIBM := picolibc
T_PORT_DIR := port/riscv
T_HARNESS_PORT := startup port_riscv stack_paint
T_FW_PORT := startup board_riscv
T_LDSCRIPT := port/rv32imafc/virt.ld
T_LDFLAGS := -nostartfiles -T $(T_LDSCRIPT) -L$(T_PORT_DIR) -Wl,--gc-sections
T_HARNESS_LIBS := -lm --oslib=semihost
T_FW_LIBS := -lm
T_QEMU := qemu-system-riscv32
T_QEMU_MACHINE := virt
T_QEMU_FLAGS := -M virt -bios none -nographic -monitor none -serial none -chardev stdio,id=semihosting \
                -semihosting-config enable=on,target=native,chardev=semihosting -icount shift=0
