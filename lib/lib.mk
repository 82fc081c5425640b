# lib/ - the portable core (C99, no heap, no I/O). Three builds of the same
# sources: host release, host sanitized (unit tests), Cortex-M4F (cross).

LIB_SRCS := $(sort $(wildcard lib/src/*.c))

# The library's version (gadpp/config.h, gadpp.pc, the CMake package, the
# shared library's SONAME libgadpp.so.MAJOR).
GADPP_VERSION := 0.1.0
# gadpp/config.h, one per build: the real type and the result capacity that
# change public structs, so users read them from the library's own header
# (and its link guard) rather than repeat them. PLAN_MAX_CTRL= overrides the
# capacity (default 2048 on the host, 256 for Cortex-M4F, as planner.h says).
PLAN_MAX_CTRL ?=
CONFIG_HOST := $(BUILD)/config/host
CONFIG_M4 := $(BUILD)/config/cortex-m4
# Written while make reads this file, so it exists before any rule runs
# and needs no prerequisite in every fragment; rewritten only on change.
ifneq ($(shell lib/gen_config.sh $(CONFIG_HOST)/gadpp/config.h $(REAL) $(or $(PLAN_MAX_CTRL),2048) $(GADPP_VERSION) && \
               lib/gen_config.sh $(CONFIG_M4)/gadpp/config.h $(REAL) $(or $(PLAN_MAX_CTRL),256) $(GADPP_VERSION) && echo ok),ok)
$(error lib/gen_config.sh failed (see above))
endif
LIB_HOST := $(BUILD)/host/libgadpp.a
LIB_SAN := $(BUILD)/san/libgadpp.a
LIB_M4 := $(BUILD)/cortex-m4/libgadpp.a

ARM_CC := arm-none-eabi-gcc
ARM_SIZE := arm-none-eabi-size
ARM_ARCH := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
ARM_CFLAGS := $(ARM_ARCH) $(CORE_WARN) -Os -g -ffunction-sections -fdata-sections -I$(CONFIG_M4)

# Same bits on every machine (make test-qemu compares host and Cortex-M4F
# output bit for bit): no contraction of a*b+c into a fused multiply-add.
# The M4F's FPU has VFMA and x86-64 with -march=haswell has FMA3; a fused
# result is rounded once instead of twice, so it differs in the last bit
# whenever one machine fuses and the other does not. -std=c99 already
# implies this in GCC, -std=gnu99 and clang do not: say it outright.
# -fno-fast-math for the same reason should anyone add -Ofast to OPT.
#
# -fno-math-errno: sqrt of a negative number need not set errno (the core
# never reads errno), so GCC emits the FPU's square root inline (vsqrt.f32
# on the M4F, sqrtss on x86-64) instead of calling newlib's sqrtf and
# __ieee754_sqrtf: 5 % of a plan's instructions on the M4F went there.
# Both are IEEE square roots, correctly rounded: the same bits as before.
LIB_FPFLAGS := -ffp-contract=off -fno-fast-math -fno-math-errno

# More specific than the generic host rules in the top Makefile, so these win.
$(BUILD)/host/lib/%.o: lib/%.c
	@mkdir -p $(@D)
	$(CC) $(CORE_WARN) $(OPT) $(LIB_FPFLAGS) $(REAL_DEF) -Ilib/include -I$(CONFIG_HOST) $(DEPFLAGS) -c $< -o $@
$(BUILD)/san/lib/%.o: lib/%.c
	@mkdir -p $(@D)
	$(CC) $(CORE_WARN) -O1 -g $(SAN) $(LIB_FPFLAGS) $(REAL_DEF) -Ilib/include -I$(CONFIG_HOST) $(DEPFLAGS) -c $< -o $@
# The guide A* is built at -O2 on the M4F: -Os keeps its node and heap
# helpers out of line, and at -O2 a plan on the 100 m field takes 1.9 M
# fewer instructions (a tenth) for 0.9 KB more flash (make bench-mcu).
LIB_M4_O2 := lib/src/astar.c
$(BUILD)/cortex-m4/lib/%.o: lib/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CFLAGS) $(if $(filter $<,$(LIB_M4_O2)),-O2) $(LIB_FPFLAGS) $(REAL_DEF) -Ilib/include $(DEPFLAGS) -c $< -o $@

$(LIB_HOST): $(patsubst %.c,$(BUILD)/host/%.o,$(LIB_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(LIB_SAN): $(patsubst %.c,$(BUILD)/san/%.o,$(LIB_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(LIB_M4): $(patsubst %.c,$(BUILD)/cortex-m4/%.o,$(LIB_SRCS))
	@mkdir -p $(@D); rm -f $@; arm-none-eabi-ar rcs $@ $^

.PHONY: lib-m4-size
lib-m4-size: $(LIB_M4)
	@echo "libgadpp.a for Cortex-M4F (flash = text + data, static RAM = data + bss):"
	@$(ARM_SIZE) -t $(LIB_M4) | tail -n 1 | awk '{printf "  flash %d B, static RAM %d B\n", $$1+$$2, $$2+$$3}'

ALL_TARGETS += $(LIB_HOST)
CROSS_TARGETS += lib-m4-size
-include lib/port/cortex-m4/port.mk
