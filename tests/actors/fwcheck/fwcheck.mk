# gadpp-fw-check: listens to a running field's alerts and heartbeats, kills
# a cluster head on cue, and checks the alerts against the scenario's ground
# truth (tests/sim/firmware_net.sh).
$(BUILD)/host/tests/actors/fwcheck/%.o: | $(MSGS_STAMP)
$(BIN)/gadpp-fw-check: $(BUILD)/host/tests/actors/fwcheck/fwcheck.o \
                       $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm
ALL_TARGETS += $(BIN)/gadpp-fw-check
