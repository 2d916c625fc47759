# firmware/: the control loop on emulated microcontrollers, and the same C on the host.
#
#   make TARGET=m4f       build everything for one target (port/<target>/target.mk: m0, m3,
#                         m4f, m7, m33, m55, rv32imafc): for each controller (CTRLS: every
#                         registered one, gen/controllers.mk) and precision (float double) the
#                         harness for the host and for the target (QEMU, semihosting), and the
#                         stand-alone firmware image
#   make TARGET=m4f run   run all harnesses (the target's under QEMU -icount shift=0) and the
#                         firmware images: build/{host,<target>}/<ctrl>_<real>.log,
#                         build/<target>/<ctrl>_<real>_fw.status
#   make check            the whole comparison and cost report on every target: `python3 -m
#                         ansmc.mcu`, the same as `ansmc mcu` (regenerates gen/, runs `make all
#                         run` per target, compares target and host)
#   make sources          regenerate gen/ only
#   make clean
#
# Options: TARGET (default m4f), STEPS (samples per harness run, default 2000 = 2 s), FK_STEPS
# (Newton steps per sample, default 1), GEN (the generated C of the robot, default
# ../generated/table_i), BUILD (the build folder, default build).
# Needs gcc-arm-none-eabi, libnewlib-arm-none-eabi, binutils-arm-none-eabi, qemu-system-arm
# and newlib-source (libm is compiled from its sources for the host and the Cortex-M targets);
# rv32imafc needs gcc-riscv64-unknown-elf, picolibc-riscv64-unknown-elf, qemu-system-misc.

TARGET ?= m4f
GEN ?= ../generated/table_i
STEPS ?= 2000
FK_STEPS ?= 1
PYTHON ?= python3
BUILD ?= build
# CTRLS (the registered controllers), written by `ansmc mcu`.
include gen/controllers.mk
REALS ?= float double

ifeq ($(wildcard port/$(TARGET)/target.mk),)
$(error unknown TARGET '$(TARGET)': one of $(notdir $(patsubst %/target.mk,%,$(wildcard port/*/target.mk))))
endif
include port/$(TARGET)/target.mk
T := $(TARGET)

CC_HOST ?= cc
CC_host = $(CC_HOST)
CC_$(T) := $(T_CC)
# The objects of the robot's generated C and of the plant are compiled once per compiler, flags and
# source into a cache that every work folder shares (OBJ_CACHE: <the ansmc cache>/objects, as
# LIBM_CACHE below; `ansmc mcu` passes it), by src/objcache.sh; CC_ID_<platform>, the compiler's
# identity (`cc -v`), is in its key.
OBJ_CACHE ?= $(or $(ANSMC_CACHE),$(HOME)/.cache/ansmc)/objects
ifeq ($(NL_OUT),)
CC_ID_host := $(firstword $(shell $(CC_host) -v 2>&1 | sha256sum))
CC_ID_$(T) := $(firstword $(shell $(CC_$(T)) $(T_ARCH) -v 2>&1 | sha256sum))
endif
WARN := -std=c99 -Wall -Wextra -Werror -pedantic
WARN_float := -Wdouble-promotion -Wfloat-conversion
WARN_double :=
# -ffp-contract=off: no fused multiply-add, so host and target round alike; -fno-math-errno:
# sqrt is the FPU's instruction (correctly rounded on both), errno is not read.
OPT := -O2 -ffp-contract=off -fno-math-errno -ffunction-sections -fdata-sections
CFLAGS_host := $(OPT)
CFLAGS_$(T) := $(T_ARCH) $(OPT) -fstack-usage -fcallgraph-info=su
LDFLAGS_$(T) := $(T_ARCH) $(T_LDFLAGS)

# ----- libm: newlib 3.3.0's, compiled from its sources for the host and Cortex-M -----------
# The same C with the same flags on host and target, so that the math agrees bit for bit:
# glibc's functions differ from newlib's in the last bits, and the toolchain's prebuilt M4F
# libm contracts its single-precision kernels to fused multiply-adds (VFMA), which the host
# compiler does not reproduce (atan2f differs by one ulp at some arguments). These are the
# fdlibm routines the prebuilt libm.a of the v7e-m+fp/hard multilib holds (__OBSOLETE_MATH);
# _IEEE_LIBM: the wrappers do not set errno (no reentrancy structure in RAM). __OBSOLETE_MATH=1:
# these fdlibm routines on every target (newlib picks its newer float routines by default where
# the FPU has double precision, M7 and M55, which the host build would not reproduce).
#
# Built once per compiler, flags and tarball into a cache that every work folder shares
# (LIBM_CACHE: <the ansmc cache>/newlib, as ansmc.runtime.cache_dir: $ANSMC_CACHE, else
# ~/.cache/ansmc; `ansmc mcu` passes it): the sources in src-<tarball's sha256>/, each
# platform's objects, stack-usage files and libm.a in libm-<key>/, the key a sha256 of the
# compiler's identity (`cc -v`), its flags (the cache's own path left out: a cache reached by
# another path, a link, shares the entries), the object list and the tarball's. Each is built in
# a temporary folder and renamed into place, so that builds running side by side never see half
# a library; $(BUILD)/<platform>/newlib is a link to the platform's entry.
NEWLIB_TAR ?= /usr/src/newlib/newlib-3.3.0.tar.xz
LIBM_CACHE ?= $(or $(ANSMC_CACHE),$(HOME)/.cache/ansmc)/newlib
NL_TAR_SHA := $(firstword $(shell sha256sum $(NEWLIB_TAR) 2>/dev/null))
NL_SRC := $(LIBM_CACHE)/src-$(NL_TAR_SHA)
NL_MATH := s_sin s_cos k_sin k_cos e_rem_pio2 k_rem_pio2 s_atan w_exp e_exp w_log e_log \
           e_sqrt w_sqrt s_fabs s_floor w_sincos \
           sf_sin sf_cos kf_sin kf_cos ef_rem_pio2 kf_rem_pio2 sf_atan wf_exp wf_log ef_log \
           ef_exp ef_sqrt wf_sqrt sf_fabs sf_floor wf_sincos
NL_COMMON := s_scalbn s_finite s_copysign s_fmax s_fmin s_fpclassify s_nan s_lib_ver \
             sf_scalbn sf_finite sf_copysign sf_fmax sf_fmin sf_fpclassify sf_nan
NL_FLAGS = -O2 -ffp-contract=off -fno-builtin -ffunction-sections -fdata-sections -nostdinc \
           -I$(NL_SRC)/libm/common -I$(NL_SRC)/libc/include \
           $(foreach d,include include-fixed,-I$(shell $(CC_$(1)) $(ARCH_$(1)) -print-file-name=$(d))) -D_IEEE_LIBM \
           -D__OBSOLETE_MATH=1 -w
ARCH_host :=
ARCH_$(T) := $(T_ARCH)
SU_host :=
SU_$(T) := -fstack-usage -fcallgraph-info=su
AR_host ?= ar
AR_$(T) := $(T_AR)

ifeq ($(NL_TAR_SHA),)
$(NL_SRC)/.extracted:
	@echo "$(NEWLIB_TAR): not found (libm is compiled from it): apt-get install -y newlib-source" >&2; exit 1
else
$(NL_SRC)/.extracted:
	@mkdir -p $(LIBM_CACHE)
	@tmp=$$(mktemp -d $(LIBM_CACHE)/.src-XXXXXX) && \
	  tar -xJf $(NEWLIB_TAR) -C $$tmp --strip-components=2 --wildcards \
	      '*/newlib/libm/math/*' '*/newlib/libm/common/*' '*/newlib/libc/include/*' && \
	  touch $$tmp/.extracted && { mv -T $$tmp $(NL_SRC) 2>/dev/null || rm -rf $$tmp; } || { rm -rf $$tmp; exit 1; }
endif

# A cache entry's contents, made by a make of this Makefile with NL_OUT (its temporary folder)
# and NL_PLATFORM set (which leaves the work folder's files alone).
ifneq ($(NL_OUT),)
$(NL_OUT)/%.o:
	$(CC_$(NL_PLATFORM)) $(ARCH_$(NL_PLATFORM)) $(call NL_FLAGS,$(NL_PLATFORM)) $(SU_$(NL_PLATFORM)) \
	    -c $(firstword $(wildcard $(NL_SRC)/libm/math/$*.c $(NL_SRC)/libm/common/$*.c)) -o $@
$(NL_OUT)/libm.a: $(NL_MATH:%=$(NL_OUT)/%.o) $(NL_COMMON:%=$(NL_OUT)/%.o)
	$(AR_$(NL_PLATFORM)) rcs $@ $^
endif

# $(call libm_rules,PLATFORM): its cache entry and the link to it. The key is written to
# $(BUILD)/PLATFORM/newlib.key when it changes (the link then removed), and what links libm
# depends on that file too (NL_STAMP_PLATFORM): another key relinks it even when the key's
# entry is older than it.
define libm_rules
NL_KEY_$(1) := $(shell { printf '%s\n' '$(CC_$(1)) $(ARCH_$(1)) $(subst $(NL_SRC),NL_SRC,$(call NL_FLAGS,$(1))) $(SU_$(1))' \
    '$(NL_MATH) $(NL_COMMON)' '$(NL_TAR_SHA)'; $(CC_$(1)) $(ARCH_$(1)) -v 2>&1; } | sha256sum | cut -c1-24)
NL_DIR_$(1) := $(LIBM_CACHE)/libm-$$(NL_KEY_$(1))
NL_STAMP_$(1) := $(BUILD)/$(1)/newlib.key
ifeq ($(NL_OUT),)
$$(shell mkdir -p $(BUILD)/$(1) && echo $$(NL_KEY_$(1)) > $(BUILD)/$(1)/newlib.key.new && \
    { cmp -s $(BUILD)/$(1)/newlib.key.new $(BUILD)/$(1)/newlib.key || \
      { mv $(BUILD)/$(1)/newlib.key.new $(BUILD)/$(1)/newlib.key && rm -rf $(BUILD)/$(1)/newlib; }; }; \
    rm -f $(BUILD)/$(1)/newlib.key.new)
endif
$$(NL_DIR_$(1))/libm.a: | $(NL_SRC)/.extracted
	+@tmp=$$$$(mktemp -d $(LIBM_CACHE)/.libm-XXXXXX) && \
	  $$(MAKE) --no-print-directory NL_OUT=$$$$tmp NL_PLATFORM=$(1) $$$$tmp/libm.a && \
	  { mv -T $$$$tmp $$(NL_DIR_$(1)) 2>/dev/null || rm -rf $$$$tmp; } || { rm -rf $$$$tmp; exit 1; }
$(BUILD)/$(1)/newlib/libm.a: $$(NL_DIR_$(1))/libm.a
	rm -rf $(BUILD)/$(1)/newlib && ln -s $$(NL_DIR_$(1)) $(BUILD)/$(1)/newlib
endef
$(eval $(call libm_rules,host))
ifeq ($(T_LIBM),newlib)
$(eval $(call libm_rules,$(T)))
LIBM_$(T) := $(BUILD)/$(T)/newlib/libm.a
endif

# ----- Objects -----------------------------------------------------------------------------
# STEPS and FK_STEPS reach the C through a header that is rewritten only when they change,
# so that changing them rebuilds what depends on them.
OPTIONS_H := $(BUILD)/ansmc_options.h
ifeq ($(NL_OUT),)
$(shell mkdir -p $(BUILD) && printf '#define ANSMC_HARNESS_STEPS %s\n#define ANSMC_CTRL_FK_STEPS %s\n' \
    '$(STEPS)' '$(FK_STEPS)' > $(OPTIONS_H).new && \
    (cmp -s $(OPTIONS_H).new $(OPTIONS_H) || mv $(OPTIONS_H).new $(OPTIONS_H)); rm -f $(OPTIONS_H).new)
endif

INC = -Iinclude -Isrc -I$(GEN)/$(1) -Igen/$(1) -Igen

# The laws whose steps every harness times (src/harness.c, bench_blocks), whichever controller it runs.
HARNESS_LAWS := smc ansmc_pid ansmc_itsm

# $(call precision_rules,PLATFORM,REAL): generated model, laws and reference, harness.
define precision_rules
$(BUILD)/$(1)/$(2)/%.o: $(GEN)/$(2)/%.c $(GEN)/$(2)/%.h
	@mkdir -p $$(@D)
	sh src/objcache.sh $(OBJ_CACHE) $(CC_ID_$(1)) $$< $$@ $$(CC_$(1)) $(WARN) $(WARN_$(2)) $$(CFLAGS_$(1)) -c $$< -o $$@
$(BUILD)/$(1)/$(2)/ansmc_reference.o: gen/$(2)/ansmc_reference.c gen/$(2)/ansmc_reference.h
	@mkdir -p $$(@D)
	$$(CC_$(1)) $(WARN) $(WARN_$(2)) $$(CFLAGS_$(1)) -c $$< -o $$@
$(BUILD)/$(1)/$(2)/harness.o: src/harness.c include/ansmc_ctrl.h include/port.h src/harness_plant.h gen/ansmc_robot.h $(OPTIONS_H)
	@mkdir -p $$(@D)
	$$(CC_$(1)) $(WARN) $(WARN_$(2)) $$(CFLAGS_$(1)) $(call INC,$(2)) -include $(OPTIONS_H) -c $$< -o $$@
$(1)_$(2)_LIB := $(BUILD)/$(1)/$(2)/ansmc_model.o $(HARNESS_LAWS:%=$(BUILD)/$(1)/$(2)/ansmc_%.o) \
    $(BUILD)/$(1)/$(2)/ansmc_reference.o
endef

# $(call controller_rules,PLATFORM,REAL,CTRL): the control loop and its harness (the generated C
# of CTRL and of HARNESS_LAWS only: a build of some controllers compiles no other's).
define controller_rules
$(BUILD)/$(1)/$(2)/$(3)/ansmc_ctrl.o: src/ansmc_ctrl.c include/ansmc_ctrl.h gen/ansmc_scenario.h gen/ansmc_robot.h gen/ansmc_controllers.h \
        $(GEN)/$(2)/ansmc_ctrl_$(3).h $(OPTIONS_H)
	@mkdir -p $$(@D)
	$$(CC_$(1)) $(WARN) $(WARN_$(2)) $$(CFLAGS_$(1)) $(call INC,$(2)) -DANSMC_CTRL_$(shell echo $(3) | tr a-z A-Z) \
	    -include $(OPTIONS_H) -c $$< -o $$@
HARNESS_$(1) += $(BUILD)/$(1)/$(3)_$(2)$(EXE_$(1))
LOGS += $(BUILD)/$(1)/$(3)_$(2).log
$(BUILD)/$(1)/$(3)_$(2)$(EXE_$(1)): $(BUILD)/$(1)/$(2)/$(3)/ansmc_ctrl.o $(BUILD)/$(1)/$(2)/harness.o $$($(1)_$(2)_LIB) \
        $(BUILD)/$(1)/$(2)/ansmc_$(3).o $(BUILD)/$(1)/$(2)/ansmc_ctrl_$(3).o \
        $(PORT_$(1)) $(BUILD)/$(1)/plant/ansmc_plant.o $(BUILD)/$(1)/plant/harness_plant.o $(LIBM_$(1)) $(NL_STAMP_$(1))
	$$(CC_$(1)) $(LDFLAGS_$(1)) $$(filter %.o,$$^) $(LIBS_$(1)) -o $$@
endef

EXE_host :=
EXE_$(T) := .elf
LDFLAGS_host := -Wl,--gc-sections
LIBS_host := $(BUILD)/host/newlib/libm.a
LIBS_$(T) := $(LIBM_$(T)) $(T_HARNESS_LIBS)
LIBM_host := $(BUILD)/host/newlib/libm.a
PORT_host := $(BUILD)/host/port_host.o
PORT_$(T) := $(T_HARNESS_PORT:%=$(BUILD)/$(T)/%.o)

$(foreach p,host $(T),$(foreach r,$(REALS),$(eval $(call precision_rules,$(p),$(r)))))
$(foreach p,host $(T),$(foreach r,$(REALS),$(foreach c,$(CTRLS),$(eval $(call controller_rules,$(p),$(r),$(c))))))

# The plant is double on every build: it is the world, not the firmware.
$(BUILD)/%/plant/ansmc_plant.o: gen/plant/ansmc_plant.c gen/plant/ansmc_plant.h
	@mkdir -p $(@D)
	sh src/objcache.sh $(OBJ_CACHE) $(CC_ID_$*) $< $@ $(CC_$*) $(WARN) $(CFLAGS_$*) -c $< -o $@
$(BUILD)/%/plant/harness_plant.o: src/harness_plant.c src/harness_plant.h gen/plant/ansmc_plant.h gen/ansmc_scenario.h gen/ansmc_robot.h
	@mkdir -p $(@D)
	$(CC_$*) $(WARN) $(CFLAGS_$*) -Isrc -Igen/plant -Igen -c $< -o $@
$(BUILD)/host/port_host.o: port/host/port_host.c include/port.h
	@mkdir -p $(@D)
	$(CC_host) $(WARN) $(CFLAGS_host) -Iinclude -c $< -o $@
$(BUILD)/$(T)/%.o: $(T_PORT_DIR)/%.c include/port.h include/board.h port/$(T)/target.mk
	@mkdir -p $(@D)
	$(CC_$(T)) $(WARN) $(CFLAGS_$(T)) $(T_CPPFLAGS) -Iinclude -c $< -o $@
$(BUILD)/$(T)/%.o: port/common/%.c include/port.h port/$(T)/target.mk
	@mkdir -p $(@D)
	$(CC_$(T)) $(WARN) $(CFLAGS_$(T)) $(T_CPPFLAGS) -Iinclude -c $< -o $@
$(BUILD)/$(T)/%.o: $(T_PORT_DIR)/%.S port/$(T)/target.mk
	@mkdir -p $(@D)
	$(CC_$(T)) $(CFLAGS_$(T)) $(T_CPPFLAGS) -c $< -o $@

# The port's instruction counter against a loop of known length (port/common/counter_check.c).
$(BUILD)/$(T)/counter_check.elf: $(BUILD)/$(T)/counter_check.o $(PORT_$(T)) $(LIBM_$(T)) $(NL_STAMP_$(T))
	$(CC_$(T)) $(LDFLAGS_$(T)) $(filter %.o,$^) $(LIBS_$(T)) -o $@

# ----- The stand-alone firmware image (flash, RAM): no semihosting library, no stdio -------
define firmware_main_rule
$(BUILD)/$(T)/$(1)/firmware_main.o: src/firmware_main.c include/ansmc_ctrl.h include/board.h gen/ansmc_scenario.h gen/ansmc_robot.h $(OPTIONS_H)
	@mkdir -p $$(@D)
	$(CC_$(T)) $(WARN) $(WARN_$(1)) $(CFLAGS_$(T)) $(call INC,$(1)) -include $(OPTIONS_H) -c $$< -o $$@
endef
define firmware_rules
FIRMWARE += $(BUILD)/$(T)/$(2)_$(1)_fw.elf
FW_STATUS += $(BUILD)/$(T)/$(2)_$(1)_fw.status
$(BUILD)/$(T)/$(2)_$(1)_fw.elf: $(T_FW_PORT:%=$(BUILD)/$(T)/%.o) $(BUILD)/$(T)/$(1)/firmware_main.o \
        $(BUILD)/$(T)/$(1)/$(2)/ansmc_ctrl.o $(BUILD)/$(T)/$(1)/ansmc_model.o $(BUILD)/$(T)/$(1)/ansmc_reference.o \
        $(BUILD)/$(T)/$(1)/ansmc_$(2).o $(BUILD)/$(T)/$(1)/ansmc_ctrl_$(2).o $(LIBM_$(T)) $(NL_STAMP_$(T))
	$(CC_$(T)) $(LDFLAGS_$(T)) $(T_FW_LIBS) -Wl,-Map=$$(@:.elf=.map) $$(filter %.o,$$^) $(LIBM_$(T)) -o $$@
endef
$(foreach r,$(REALS),$(eval $(call firmware_main_rule,$(r))))
$(foreach r,$(REALS),$(foreach c,$(CTRLS),$(eval $(call firmware_rules,$(r),$(c)))))

# ----- Runs ----------------------------------------------------------------------------------
.PHONY: all run check clean sources
all: $(HARNESS_host) $(HARNESS_$(T)) $(FIRMWARE)
run: $(LOGS) $(FW_STATUS)

$(BUILD)/host/%.log: $(BUILD)/host/%
	./$< > $@.tmp && mv $@.tmp $@
$(BUILD)/$(T)/%_fw.status: $(BUILD)/$(T)/%_fw.elf
	$(T_QEMU) $(T_QEMU_FLAGS) -kernel $< ; echo $$? > $@
$(BUILD)/$(T)/%.log: $(BUILD)/$(T)/%.elf
	$(T_QEMU) $(T_QEMU_FLAGS) -kernel $< > $@.tmp && mv $@.tmp $@

check:
	$(PYTHON) -m ansmc.mcu --work $(CURDIR) --target all --steps $(STEPS) --fk-steps $(FK_STEPS)

sources:
	$(PYTHON) -m ansmc.mcu --work $(CURDIR) --write-sources

clean:
	$(RM) -r $(BUILD)
