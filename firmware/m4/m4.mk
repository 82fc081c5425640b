# firmware/m4/m4.mk - the same firmware logic (firmware/src) for the
# Cortex-M4F on QEMU mps2-an386, over the board HAL (firmware/m4), linked
# with the port's startup and linker script (lib/port/cortex-m4).
#
#   make cross            builds gadpp-node.elf and prints its flash and RAM
#   make test-fw-qemu     runs it under QEMU for 2.5 s of board time, keyed
#                         and unkeyed, feeding its UART0 and decoding and
#                         verifying what it sends on the host
#   gadpp-fw-keypage      (host) writes the key page image from a key file
#
# LCM on the target: lcm-gen -c --c-no-pubsub output and lcm_coretypes.h,
# copied from the installed package into the build folder at build time
# (never -I/usr/include in a cross build). Decoding allocates nothing:
# wire.c bounds each count and drives lcm-gen's non-allocating per-field
# decoders into static arrays (see fw/wire.h).

FW_M4_GEN := $(BUILD)/cortex-m4/gen
FW_M4_STAMP := $(FW_M4_GEN)/.msgs-stamp
FW_M4_TYPES := header obstacle detection report heartbeat track_event alert
FW_M4_ELF := $(BUILD)/cortex-m4/gadpp-node.elf
FW_M4_RUN_US ?= 2500000
FW_M4_CFLAGS := $(ARM_CFLAGS) $(REAL_DEF) -Ifirmware/include -Ilib/include -isystem $(FW_M4_GEN)

$(FW_M4_STAMP): $(MSGS_LCM) /usr/include/lcm/lcm_coretypes.h
	@mkdir -p $(FW_M4_GEN)/lcm
	lcm-gen -c --c-no-pubsub --c-cpath $(FW_M4_GEN) --c-hpath $(FW_M4_GEN) $(MSGS_LCM)
	cp /usr/include/lcm/lcm_coretypes.h $(FW_M4_GEN)/lcm/lcm_coretypes.h
	@touch $@

$(BUILD)/cortex-m4/firmware/src/%.o: firmware/src/%.c | $(FW_M4_STAMP)
	@mkdir -p $(@D)
	$(ARM_CC) $(FW_M4_CFLAGS) $(DEPFLAGS) -c $< -o $@
$(BUILD)/cortex-m4/firmware/m4/%.o: firmware/m4/%.c | $(FW_M4_STAMP)
	@mkdir -p $(@D)
	$(ARM_CC) $(FW_M4_CFLAGS) -I$(PORT_M4_DIR) -DFW_M4_RUN_US=$(FW_M4_RUN_US) $(DEPFLAGS) -c $< -o $@
# lcm-gen's code is not held to -pedantic (it casts function pointers to
# void*), but it compiles warning-free under -Wall for the target.
$(BUILD)/cortex-m4/fwgen/%.o: $(FW_M4_STAMP)
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -std=gnu99 -Wall -Werror -Os -g -ffunction-sections -fdata-sections \
	  -I$(FW_M4_GEN) -c $(FW_M4_GEN)/$*.c -o $@

FW_M4_LOGIC := $(patsubst %.c,$(BUILD)/cortex-m4/%.o,$(FW_SRCS))
FW_M4_OBJS := $(FW_M4_LOGIC) \
              $(BUILD)/cortex-m4/firmware/m4/hal_m4.o $(BUILD)/cortex-m4/firmware/m4/main_m4.o \
              $(BUILD)/cortex-m4/firmware/m4/keypage.o \
              $(patsubst %,$(BUILD)/cortex-m4/fwgen/gadpp_%_t.o,$(FW_M4_TYPES))

$(FW_M4_ELF): $(FW_M4_OBJS) $(PORT_M4_OBJS) $(LIB_M4) $(PORT_M4_LD)
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -o $@ $(FW_M4_OBJS) $(PORT_M4_OBJS) $(LIB_M4) $(PORT_M4_LDFLAGS) \
	  -Wl,--defsym=__stack_size=8192
	@# the port's linker script gives the image all 4 MiB: it must stop short
	@# of the key page (keypage.h), below which the config page also lies
	@flash=$$($(ARM_SIZE) $@ | tail -n 1 | awk '{print $$1 + $$2}'); \
	  if [ $$flash -gt $$((0x003FE000)) ]; then \
	    echo "$@: $$flash B of flash reach the key page at 0x003FE000"; rm -f $@; exit 1; fi

.PHONY: fw-m4-size test-fw-qemu
fw-m4-size: $(FW_M4_ELF)
	@echo "gadpp-node.elf for Cortex-M4F (flash = text + data, static RAM = data + bss):"
	@$(ARM_SIZE) $(FW_M4_ELF) | tail -n 1 | \
	  awk '{printf "  whole image: flash %d B, static RAM %d B (+ 8192 B stack)\n", $$1+$$2, $$2+$$3}'
	@$(ARM_SIZE) -t $(FW_M4_LOGIC) | tail -n 1 | \
	  awk '{printf "  firmware logic (node, tracker, wire, frame): code %d B, static RAM %d B\n", $$1+$$2, $$2+$$3}'
	@printf "  the fw_node instance (static in main_m4.c): %d B\n" \
	  0x$$(arm-none-eabi-nm -S $(FW_M4_ELF) | awk '$$4 == "node" {print $$2}')
CROSS_TARGETS += fw-m4-size

# Provisioning on the host: the key page image for QEMU's -device loader (or
# a flash programmer), from a gadpp-keygen key file. The record layout is
# keypage.c, the same object the board reads it with.
FW_KEYPAGE_BIN := $(BIN)/gadpp-fw-keypage
$(FW_KEYPAGE_BIN): $(BUILD)/host/firmware/m4/keypage_main.o $(BUILD)/host/firmware/m4/keypage.o \
                   $(HOSTLIB) $(LIB_HOST)
	@mkdir -p $(@D)
	$(CC) -o $@ $^
ALL_TARGETS += $(FW_KEYPAGE_BIN)

# The board's HAL end to end under QEMU: tests/sim/firmware_qemu.sh feeds
# UART0 through a pipe (a peer's signed heartbeat, a replay, a bad CRC,
# junk, a frame with one bit flipped, one signed under another key, then a
# sensor frame), verifies every frame the firmware sent on the host, and
# runs the node keyed, unkeyed and with a damaged key page.
test-fw-qemu: $(FW_M4_ELF) $(BIN)/gadpp-fw-uartdump $(FW_KEYPAGE_BIN) $(BIN)/gadpp-keygen
	timeout 90 tests/sim/firmware_qemu.sh $(FW_M4_ELF)
TEST_STEPS += test-fw-qemu
