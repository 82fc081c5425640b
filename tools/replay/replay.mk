# tools/replay - runs replayed offline from their LCM logs: gadpp-bs-replay
# asks the base station's planner again at every logged robot pose (true
# obstacles), gadpp-robot-replay drives the robot again with the logged
# paths. Both link the processes' own libraries, so they replay exactly
# what runs (tests/sim/system_paper50.sh checks them on its run).

BS_REPLAY_BIN := $(BIN)/gadpp-bs-replay
ROBOT_REPLAY_BIN := $(BIN)/gadpp-robot-replay
REPLAY_OBJS := $(BUILD)/host/tools/replay/bs_replay.o $(BUILD)/host/tools/replay/robot_replay.o

$(REPLAY_OBJS): | $(MSGS_STAMP)
$(BUILD)/host/tools/replay/bs_replay.o: EXTRA_CFLAGS += -Ibasestation -Itools/simview
$(BUILD)/host/tools/replay/robot_replay.o: EXTRA_CFLAGS += -Irobot

# simview.mk comes later in tools/*.mk: its library by name.
$(BS_REPLAY_BIN): $(BUILD)/host/tools/replay/bs_replay.o $(BS_LIB) $(BUILD)/host/libgadpp_simview.a $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lccd -lm
$(ROBOT_REPLAY_BIN): $(BUILD)/host/tools/replay/robot_replay.o $(ROBOT_LIB) $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CXX) -o $@ $^ $(LCM_LIBS) -lbox2d -lm

ALL_TARGETS += $(BS_REPLAY_BIN) $(ROBOT_REPLAY_BIN)
