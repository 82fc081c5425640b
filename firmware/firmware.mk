# firmware/ - sensor-node firmware. The logic (src/: node, tracker, wire
# codec, UART framing) is built three ways from the same sources: host
# release (gadpp-node), host sanitized (unit tests), Cortex-M4F (make cross).
# HALs: host/ (LCM radio, GADPP_TRUTH sensor, sim clock) and m4/ (CMSDK
# UART radio, SysTick clock, flash-page config).

FW_SRCS := $(sort $(wildcard firmware/src/*.c))
FW_LIB := $(BUILD)/host/libgadpp_fw.a
FW_LIB_SAN := $(BUILD)/san/libgadpp_fw.a
# The logic is held to the core's warnings; the generated LCM headers are
# included as system headers (-isystem) since lcm-gen's code is not ours.
FW_INC := -Ifirmware/include -Ilib/include
FW_HOST_INC := $(FW_INC) -I$(CONFIG_HOST) -isystem $(GEN)

$(BUILD)/host/firmware/src/%.o: firmware/src/%.c | $(MSGS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CORE_WARN) $(OPT) $(REAL_DEF) $(FW_HOST_INC) $(DEPFLAGS) -c $< -o $@
$(BUILD)/san/firmware/src/%.o: firmware/src/%.c | $(MSGS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CORE_WARN) -O1 -g $(SAN) $(REAL_DEF) $(FW_HOST_INC) $(DEPFLAGS) -c $< -o $@

$(FW_LIB): $(patsubst %.c,$(BUILD)/host/%.o,$(FW_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(FW_LIB_SAN): $(patsubst %.c,$(BUILD)/san/%.o,$(FW_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^

# Host processes: the node, the field launcher.
FW_HOST_CFLAGS := -Ifirmware/include -Ifirmware/host
$(BUILD)/host/firmware/host/%.o: EXTRA_CFLAGS = $(FW_HOST_CFLAGS)
$(BUILD)/host/firmware/host/%.o: | $(MSGS_STAMP)

$(BIN)/gadpp-node: $(BUILD)/host/firmware/host/node_main.o $(BUILD)/host/firmware/host/hal_host.o \
                   $(FW_LIB) $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm
$(BIN)/gadpp-field: $(BUILD)/host/firmware/host/field_main.o $(HOSTLIB) $(LIB_HOST)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ -lm

# Decodes what the Cortex-M4F build sent on its UART (test-fw-qemu).
$(BIN)/gadpp-fw-uartdump: $(BUILD)/host/firmware/host/uartdump_main.o $(FW_LIB) $(HOSTLIB) $(LIB_HOST) \
                          $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm

ALL_TARGETS += $(FW_LIB) $(BIN)/gadpp-node $(BIN)/gadpp-field $(BIN)/gadpp-fw-uartdump
TEST_LIBS += $(FW_LIB_SAN)

.PHONY: test-firmware-net
test-firmware-net: $(BIN)/gadpp-node $(BIN)/gadpp-field $(BIN)/gadpp-truth-script $(BIN)/gadpp-fw-check $(BIN)/gadpp-keygen
	timeout 60 tests/sim/firmware_net.sh
TEST_STEPS += test-firmware-net

-include firmware/m4/m4.mk

# The firmware's unit tests see its headers and the in-process fake HAL.
$(BUILD)/san/tests/unit/test_fw_%.o: INCLUDES += -Ifirmware/include
