# basestation/ - the base-station process: alerts -> world model -> GADPP
# replanning -> paths over LCM. Its modules form one library (release and
# sanitized) so the unit tests exercise exactly what the process runs.

BS_SRCS := $(filter-out basestation/main.c,$(sort $(wildcard basestation/*.c)))
BS_LIB := $(BUILD)/host/libgadpp_bs.a
BS_LIB_SAN := $(BUILD)/san/libgadpp_bs.a
BS_BIN := $(BIN)/gadpp-basestation
BS_OBJS := $(patsubst %.c,$(BUILD)/host/%.o,$(BS_SRCS))
BS_OBJS_SAN := $(patsubst %.c,$(BUILD)/san/%.o,$(BS_SRCS))

# The modules include the generated LCM headers.
$(BS_OBJS) $(BS_OBJS_SAN) $(BUILD)/host/basestation/main.o: | $(MSGS_STAMP)

$(BS_LIB): $(BS_OBJS)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(BS_LIB_SAN): $(BS_OBJS_SAN)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^

$(BS_BIN): $(BUILD)/host/basestation/main.o $(BS_LIB) $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lccd -lm

ALL_TARGETS += $(BS_BIN)
TEST_LIBS += $(BS_LIB_SAN)

.PHONY: test-basestation-lcm bench-basestation
test-basestation-lcm: $(BS_BIN) $(BIN)/gadpp-alert-script $(BIN)/gadpp-path-check
	@timeout 90 tests/sim/basestation_lcm.sh

bench-basestation: $(BS_BIN) $(BIN)/gadpp-alert-script $(BIN)/gadpp-path-check
	@timeout 100 tests/sim/basestation_bench.sh

TEST_STEPS += test-basestation-lcm
BENCH_STEPS += bench-basestation
