# gadpp-inject: malformed, truncated, replayed and spoofed messages on every
# channel of a live run (tests/sim/reliability_inject.sh; its steps are in
# tests/fuzz/fuzz.mk, beside the fuzzers of the same handlers).
INJECT_BIN := $(BIN)/gadpp-inject
$(BUILD)/host/tests/actors/inject/inject.o: | $(MSGS_STAMP)
$(INJECT_BIN): $(BUILD)/host/tests/actors/inject/inject.o $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm
ALL_TARGETS += $(INJECT_BIN)
