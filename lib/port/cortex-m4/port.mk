# lib/port/cortex-m4/port.mk - what a program for the Cortex-M4F on QEMU
# mps2-an386 links around the core: startup (vector table, Reset_Handler,
# fault reporting), the port's counters, the linker script; and how to run
# it. Included at the end of lib/lib.mk.
#
# To build a program for the board (the firmware does the same):
#   my.elf: my.o $(PORT_M4_OBJS) $(LIB_M4) $(PORT_M4_LD)
#   	$(ARM_CC) $(ARM_ARCH) -o $@ my.o $(PORT_M4_OBJS) $(LIB_M4) $(PORT_M4_LDFLAGS)
# and to run it (exit status = main's; 99 = fault or stack overflow;
# 124 = hang):
#   $(QEMU_M4) my.elf
# main() runs on the process stack (PSP) with an MPU guard under it; the
# handlers on their own stack (see mps2-an386.ld). A different stack: add
# -Wl,--defsym=__stack_size=<bytes, multiple of 256> to the link.
# A program that wants SysTick for itself links only $(PORT_M4_STARTUP).

PORT_M4_DIR := lib/port/cortex-m4
PORT_M4_LD := $(PORT_M4_DIR)/mps2-an386.ld
PORT_M4_STARTUP := $(BUILD)/cortex-m4/port/startup.o
PORT_M4_OBJS := $(PORT_M4_STARTUP) $(BUILD)/cortex-m4/port/port.o
# Port code talks to newlib and hardware registers, but is held to the
# core's warnings all the same.
PORT_M4_CFLAGS := $(ARM_ARCH) $(CORE_WARN) -Os -g -ffunction-sections -fdata-sections
# -nostartfiles: our Reset_Handler, not newlib's crt0 (which moves the stack
# to where the semihosting host says); rdimon.specs: newlib with semihosting
# syscalls. Recursive (=) so that $@ is the target's when used.
PORT_M4_LDFLAGS = -T $(PORT_M4_LD) -nostartfiles --specs=rdimon.specs \
                  -Wl,--gc-sections -Wl,-Map=$@.map -lm
QEMU_M4_TIMEOUT ?= 120
# -icount shift=0: one instruction = 1 ns of virtual time, so SysTick counts
# instructions (40 per tick on mps2: see port.h) and every run is the same.
QEMU_M4 = timeout $(QEMU_M4_TIMEOUT) qemu-system-arm -M mps2-an386 -nographic -monitor none \
          -semihosting-config enable=on,target=native -icount shift=0 -kernel

$(BUILD)/cortex-m4/port/%.o: $(PORT_M4_DIR)/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(PORT_M4_CFLAGS) $(DEPFLAGS) -c $< -o $@

# The port's own checks (see selftest.c): counters and meter, a fault, a
# stack overflow caught by the MPU guard, and the linker script's RAM
# overflow ASSERT (a stack as big as the whole RAM must not link).
PORT_M4_SELFTEST := $(BUILD)/cortex-m4/port/selftest.elf
PORT_M4_OVERFLOW := $(BUILD)/cortex-m4/port/selftest-overflow.elf
$(BUILD)/cortex-m4/port/selftest-overflow.o: $(PORT_M4_DIR)/selftest.c
	@mkdir -p $(@D)
	$(ARM_CC) $(PORT_M4_CFLAGS) -DSELFTEST_OVERFLOW $(DEPFLAGS) -c $< -o $@
$(BUILD)/cortex-m4/port/selftest%elf: $(BUILD)/cortex-m4/port/selftest%o $(PORT_M4_OBJS) $(PORT_M4_LD)
	$(ARM_CC) $(ARM_ARCH) -o $@ $< $(PORT_M4_OBJS) $(PORT_M4_LDFLAGS)

.PHONY: test-port-m4
test-port-m4: $(PORT_M4_SELFTEST) $(PORT_M4_OVERFLOW)
	@rc=0; $(QEMU_M4) $(PORT_M4_SELFTEST) < /dev/null > $(PORT_M4_SELFTEST).out 2>&1 || rc=$$?; \
	  cat $(PORT_M4_SELFTEST).out; \
	  grep -q '^selftest: ok' $(PORT_M4_SELFTEST).out && grep -q '^FAULT: exception 6 (UsageFault)' $(PORT_M4_SELFTEST).out \
	    && [ $$rc -eq 99 ] || { echo "test-port-m4: FAILED (exit $$rc, want the checks ok and a UsageFault with 99)"; exit 1; }
	@rc=0; $(QEMU_M4) $(PORT_M4_OVERFLOW) < /dev/null > $(PORT_M4_OVERFLOW).out 2>&1 || rc=$$?; \
	  cat $(PORT_M4_OVERFLOW).out; \
	  grep -q '^FAULT: stack overflow' $(PORT_M4_OVERFLOW).out && [ $$rc -eq 99 ] \
	    || { echo "test-port-m4: FAILED (exit $$rc, want the overflow reported with 99)"; exit 1; }
	@if $(ARM_CC) $(ARM_ARCH) -o $(BUILD)/cortex-m4/port/overflow.elf $(BUILD)/cortex-m4/port/selftest.o \
	     $(PORT_M4_OBJS) $(subst $@.map,$(BUILD)/cortex-m4/port/overflow.elf.map,$(PORT_M4_LDFLAGS)) -Wl,--defsym=__stack_size=0x400000 > $(BUILD)/cortex-m4/port/overflow.log 2>&1; then \
	   echo "test-port-m4: FAILED: a 4 MiB stack linked"; exit 1; \
	 elif grep -q 'RAM overflow' $(BUILD)/cortex-m4/port/overflow.log; then \
	   echo "test-port-m4: a stack of the whole RAM is refused at link time (RAM overflow): ok"; \
	 else cat $(BUILD)/cortex-m4/port/overflow.log; echo "test-port-m4: FAILED: link failed for another reason"; exit 1; fi
	@echo "test-port-m4: ok"

TEST_STEPS += test-port-m4

-include tests/vectors/vectors.mk
