# lib/port/cortex-m4/port.mk - what a program for the Cortex-M4F on QEMU
# mps2-an386 links around the core: startup (vector table, Reset_Handler,
# fault reporting), the port's counters, the linker script; and how to run
# it. Included at the end of lib/lib.mk.
#
# To build a program for the board (the firmware does the same):
#   my.elf: my.o $(PORT_M4_OBJS) $(LIB_M4) $(PORT_M4_LD)
#   	$(ARM_CC) $(ARM_ARCH) -o $@ my.o $(PORT_M4_OBJS) $(LIB_M4) $(PORT_M4_LDFLAGS)
# and to run it (exit status = main's; 99 = fault; 124 = hang):
#   $(QEMU_M4) my.elf
# A different stack: add -Wl,--defsym=__stack_size=<bytes> to the link.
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
# instructions (40 per tick on mps2, RECIPES 5.5) and every run is the same.
QEMU_M4 = timeout $(QEMU_M4_TIMEOUT) qemu-system-arm -M mps2-an386 -nographic -monitor none \
          -semihosting-config enable=on,target=native -icount shift=0 -kernel

$(BUILD)/cortex-m4/port/%.o: $(PORT_M4_DIR)/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(PORT_M4_CFLAGS) $(DEPFLAGS) -c $< -o $@

-include tests/vectors/vectors.mk
