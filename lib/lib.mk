# lib/ - the portable core (C99, no heap, no I/O). Three builds of the same
# sources: host release, host sanitized (unit tests), Cortex-M4F (cross).

LIB_SRCS := $(sort $(wildcard lib/src/*.c))
LIB_HOST := $(BUILD)/host/libgadpp.a
LIB_SAN := $(BUILD)/san/libgadpp.a
LIB_M4 := $(BUILD)/cortex-m4/libgadpp.a

ARM_CC := arm-none-eabi-gcc
ARM_SIZE := arm-none-eabi-size
ARM_ARCH := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
ARM_CFLAGS := $(ARM_ARCH) $(CORE_WARN) -Os -g -ffunction-sections -fdata-sections

# Same bits on every machine (make test-qemu compares host and Cortex-M4F
# output bit for bit): no contraction of a*b+c into a fused multiply-add.
# The M4F's FPU has VFMA and x86-64 with -march=haswell has FMA3; a fused
# result is rounded once instead of twice, so it differs in the last bit
# whenever one machine fuses and the other does not. -std=c99 already
# implies this in GCC, -std=gnu99 and clang do not: say it outright.
# -fno-fast-math for the same reason should anyone add -Ofast to OPT.
LIB_FPFLAGS := -ffp-contract=off -fno-fast-math

# More specific than the generic host rules in the top Makefile, so these win.
$(BUILD)/host/lib/%.o: lib/%.c
	@mkdir -p $(@D)
	$(CC) $(CORE_WARN) $(OPT) $(LIB_FPFLAGS) $(REAL_DEF) -Ilib/include $(DEPFLAGS) -c $< -o $@
$(BUILD)/san/lib/%.o: lib/%.c
	@mkdir -p $(@D)
	$(CC) $(CORE_WARN) -O1 -g $(SAN) $(LIB_FPFLAGS) $(REAL_DEF) -Ilib/include $(DEPFLAGS) -c $< -o $@
$(BUILD)/cortex-m4/lib/%.o: lib/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CFLAGS) $(LIB_FPFLAGS) $(REAL_DEF) -Ilib/include $(DEPFLAGS) -c $< -o $@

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
