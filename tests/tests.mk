# tests/ - one cmocka binary per module (tests/unit/test_*.c), built with
# ASan and UBSan against the sanitized libraries, the shell harness for
# multi-process runs (tests/sim/, registered by each part in TEST_STEPS)
# and the test actors those runs start (tests/actors/).
#
# Parts that own modules add their sanitized libraries to TEST_LIBS (most
# dependent first), e.g. `TEST_LIBS += $(BS_LIB_SAN)` in basestation.mk.

UNIT_SRCS := $(sort $(wildcard tests/unit/test_*.c))
UNIT_BINS := $(patsubst tests/unit/%.c,$(BUILD)/tests/%,$(UNIT_SRCS))
TEST_LIBS += $(HOSTLIB_SAN) $(LIB_SAN) $(MSGS_LIB_SAN)
TEST_SYSLIBS := -lcmocka $(LCM_LIBS) -lccd -lbox2d -lm -lpthread

$(BUILD)/san/tests/%.o: tests/%.c | $(MSGS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HOST_WARN) -O1 -g $(SAN) $(REAL_DEF) $(INCLUDES) -Itests/unit -DGADPP_TEST_DATA='"$(CURDIR)/tests/data"' -DGADPP_SRC_ROOT='"$(CURDIR)"' $(DEPFLAGS) -c $< -o $@

# Linked by the C++ driver so that parts written in C++ (the Box2D robot)
# can be tested the same way.
$(BUILD)/tests/%: $(BUILD)/san/tests/unit/%.o $(TEST_LIBS)
	@mkdir -p $(@D)
	$(CXX) $(SAN) -o $@ $< $(TEST_LIBS) $(TEST_SYSLIBS)

UNIT_TESTS += $(UNIT_BINS)

# Test actors: the scripted participants only tests/sim/*.sh run (stand-in
# heads and robot, checkers, injectors), one folder each with its fragment.
# Before fuzz.mk, whose steps name their binaries.
include $(sort $(wildcard tests/actors/*/*.mk))

# Fuzzing: message decoders, handlers and loaders (test-fuzz-short, fuzz-msgs).
-include tests/fuzz/fuzz.mk
