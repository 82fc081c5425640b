# tests/actors/pathsend - gadpp-path-send: publishes one path_t from a text
# or JSON polyline, as the base station would (used by tests/sim/robot_lcm.sh).

PATHSEND_BIN := $(BIN)/gadpp-path-send

$(BUILD)/host/tests/actors/pathsend/pathsend.o: | $(MSGS_STAMP)

$(PATHSEND_BIN): $(BUILD)/host/tests/actors/pathsend/pathsend.o $(HOSTLIB) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm

ALL_TARGETS += $(PATHSEND_BIN)
