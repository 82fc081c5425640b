# gadpp-captured: a captured sensor node's forgeries on a live run
# (tests/sim/attack_captured_node.sh, attack_flood.sh, SECURITY.md; the
# steps are in tests/fuzz/fuzz.mk).
CAPTURED_BIN := $(BIN)/gadpp-captured
$(BUILD)/host/tests/actors/captured/captured.o: | $(MSGS_STAMP)
$(CAPTURED_BIN): $(BUILD)/host/tests/actors/captured/captured.o $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm
ALL_TARGETS += $(CAPTURED_BIN)
