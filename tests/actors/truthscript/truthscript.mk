# gadpp-truth-script: publishes a scenario's scripted obstacles on
# GADPP_TRUTH (a stand-in for the robot/world process in firmware tests), and
# optionally injects garbage, truncated, version-bumped and replayed frames.
$(BUILD)/host/tests/actors/truthscript/%.o: | $(MSGS_STAMP)
$(BIN)/gadpp-truth-script: $(BUILD)/host/tests/actors/truthscript/truthscript.o \
                           $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm
ALL_TARGETS += $(BIN)/gadpp-truth-script
