# tests/actors/bs-script - the base station's test drivers
# (tests/sim/basestation_*.sh):
# gadpp-alert-script plays a timed script of cluster-head alerts, malformed
# bytes and a robot that follows the paths the robot's own acceptance rules
# (robot/path_accept.c) let through; gadpp-path-check checks every published
# path against the same script and the map.

BSSCRIPT_OBJ := $(BUILD)/host/tests/actors/bs-script/script.o
$(BUILD)/host/tests/actors/bs-script/%.o: | $(MSGS_STAMP)

$(BUILD)/host/tests/actors/bs-script/alert_script.o: EXTRA_CFLAGS := -Irobot
$(BIN)/gadpp-alert-script: $(BUILD)/host/tests/actors/bs-script/alert_script.o $(BSSCRIPT_OBJ) \
                           $(BUILD)/host/robot/path_accept.o $(BUILD)/host/robot/boot_window.o $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm
$(BIN)/gadpp-path-check: $(BUILD)/host/tests/actors/bs-script/path_check.o $(BSSCRIPT_OBJ) \
                         $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm

ALL_TARGETS += $(BIN)/gadpp-alert-script $(BIN)/gadpp-path-check
