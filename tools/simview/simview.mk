# tools/simview - a run seen through its LCM traffic: gadpp-simview reads a
# run's event log (the picture, summary.json, the pass/fail verdict) and
# gadpp-simmon prints the run live. Both decode through one module
# (runlog.c), built release and sanitized so test_simview checks exactly
# what the tools run.

SV_SRCS := tools/simview/runlog.c tools/simview/runsvg.c tools/simview/summary.c
SV_LIB := $(BUILD)/host/libgadpp_simview.a
SV_LIB_SAN := $(BUILD)/san/libgadpp_simview.a
SV_OBJS := $(patsubst %.c,$(BUILD)/host/%.o,$(SV_SRCS))
SV_OBJS_SAN := $(patsubst %.c,$(BUILD)/san/%.o,$(SV_SRCS))

$(SV_OBJS) $(SV_OBJS_SAN) $(BUILD)/host/tools/simview/simview.o \
    $(BUILD)/host/tools/simview/simmon.o: | $(MSGS_STAMP)

$(SV_LIB): $(SV_OBJS)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(SV_LIB_SAN): $(SV_OBJS_SAN)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^

$(BIN)/gadpp-simview: $(BUILD)/host/tools/simview/simview.o $(SV_LIB) $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm
$(BIN)/gadpp-simmon: $(BUILD)/host/tools/simview/simmon.o $(SV_LIB) $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm

ALL_TARGETS += $(BIN)/gadpp-simview $(BIN)/gadpp-simmon
TEST_LIBS += $(SV_LIB_SAN)
$(BUILD)/san/tests/unit/test_simview.o: INCLUDES += -Itools/simview
