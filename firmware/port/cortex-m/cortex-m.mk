# What every Cortex-M target shares (included by port/<target>/target.mk, which sets T_CC,
# T_ARCH, T_LDSCRIPT, T_CPPFLAGS, T_QEMU and T_QEMU_MACHINE).
T_AR := arm-none-eabi-ar
T_SIZE := arm-none-eabi-size
T_LIBM := newlib
# The harness' platform (and port/common/stack_paint.c) and the stand-alone image's board.
T_PORT_DIR := port/cortex-m
T_HARNESS_PORT := startup port_cortex_m dadd_fix stack_paint
T_FW_PORT := startup board_cortex_m dadd_fix
# libgcc 12.2's soft-float double add/subtract misrounds one case: port/cortex-m/dadd_fix.c.
T_LDFLAGS := -nostartfiles -T $(T_LDSCRIPT) -L$(T_PORT_DIR) -Wl,--gc-sections \
             -Wl,--wrap=__aeabi_dadd,--wrap=__aeabi_dsub,--wrap=__aeabi_drsub
T_HARNESS_LIBS := --specs=rdimon.specs
T_FW_LIBS := --specs=nosys.specs
T_QEMU_FLAGS := -M $(T_QEMU_MACHINE) -nographic -monitor none -serial none \
                -semihosting-config enable=on,target=native -icount shift=0
