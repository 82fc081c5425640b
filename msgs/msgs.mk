# msgs/ - LCM message types, generated at build time into $(GEN) and built
# into one library every process links (never committed: see .gitignore).

MSGS_LCM := msgs/gadpp.lcm
MSGS_STAMP := $(GEN)/.msgs-stamp
MSGS_TYPES := header obstacle ground_truth detection report heartbeat track_event alert robot_state path scan track tracks
MSGS_SRCS := $(patsubst %,$(GEN)/gadpp_%_t.c,$(MSGS_TYPES))
MSGS_LIB := $(BUILD)/host/libgadpp_msgs.a
MSGS_LIB_SAN := $(BUILD)/san/libgadpp_msgs.a

$(MSGS_STAMP): $(MSGS_LCM)
	@mkdir -p $(GEN)
	lcm-gen -c --c-cpath $(GEN) --c-hpath $(GEN) $(MSGS_LCM)
	@touch $@
$(MSGS_SRCS): $(MSGS_STAMP)

# lcm-gen's C casts function pointers to void* in its hash code, which
# -pedantic rejects; it is compiled as generated code, warnings off.
$(BUILD)/host/gen/%.o: $(GEN)/%.c $(MSGS_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=gnu99 $(OPT) -I$(GEN) -c $< -o $@
$(BUILD)/san/gen/%.o: $(GEN)/%.c $(MSGS_STAMP)
	@mkdir -p $(@D)
	$(CC) -std=gnu99 -O1 -g $(SAN) -I$(GEN) -c $< -o $@

$(MSGS_LIB): $(patsubst $(GEN)/%.c,$(BUILD)/host/gen/%.o,$(MSGS_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(MSGS_LIB_SAN): $(patsubst $(GEN)/%.c,$(BUILD)/san/gen/%.o,$(MSGS_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^

ALL_TARGETS += $(MSGS_LIB)
