# Makefile: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc codegen [--geometry FILE]`.
# Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
# Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
#
# make: build/libansmc_table_i_double.a and build/libansmc_table_i_float.a;
# make double / make float: one of them; CC, AR and CFLAGS as usual, e.g.
# make CC=arm-none-eabi-gcc AR=arm-none-eabi-ar CFLAGS='-O2 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16' float

CFLAGS ?= -O2
STRICT := -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow
# WERROR=-Werror turns the warnings into errors (the project's tests do; off by default).
WERROR ?=
STEMS := ansmc_model ansmc_smc ansmc_ansmc_pid ansmc_ansmc_itsm ansmc_computed_torque ansmc_super_twisting ansmc_closed_loop ansmc_lyapunov_monitor ansmc_ctrl_smc ansmc_ctrl_ansmc_pid ansmc_ctrl_ansmc_itsm ansmc_ctrl_computed_torque ansmc_ctrl_super_twisting

.PHONY: all double float clean check
all: double float
double: build/libansmc_table_i_double.a
float: build/libansmc_table_i_float.a

build/libansmc_table_i_double.a: $(STEMS:%=build/double/%.o)
build/libansmc_table_i_float.a: $(STEMS:%=build/float/%.o)
build/%.a:
	$(RM) $@
	$(AR) rcs $@ $^

build/%.o: %.c %.h
	@mkdir -p $(@D)
	$(CC) $(STRICT) $(WERROR) $(CFLAGS) -c $< -o $@

check: build/example_double build/example_float
	./build/example_double
	./build/example_float

build/example_double: example.c build/libansmc_table_i_double.a
	$(CC) $(STRICT) $(WERROR) $(CFLAGS) -Idouble $< build/libansmc_table_i_double.a -lm -o $@
build/example_float: example.c build/libansmc_table_i_float.a
	$(CC) $(STRICT) $(WERROR) $(CFLAGS) -Ifloat $< build/libansmc_table_i_float.a -lm -o $@

clean:
	$(RM) -r build
