# msgs/ - the wire contract: LCM message types (gadpp.lcm, generated at build
# time into $(GEN), never committed: see .gitignore), their channel names and
# sender ids (include/gadpp_msgs/channels.h), and the byte pre-check every
# receiver runs before LCM's decoder (msg_wire.c, include/gadpp_msgs/msg_wire.h).
# One library every process links.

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

# The pre-check is our code (warnings on, the generic rules); it includes
# the generated headers, so it waits for them.
MSGS_WIRE_SRCS := msgs/msg_wire.c
$(patsubst %.c,$(BUILD)/host/%.o,$(MSGS_WIRE_SRCS)) $(patsubst %.c,$(BUILD)/san/%.o,$(MSGS_WIRE_SRCS)): | $(MSGS_STAMP)

$(MSGS_LIB): $(patsubst $(GEN)/%.c,$(BUILD)/host/gen/%.o,$(MSGS_SRCS)) \
             $(patsubst %.c,$(BUILD)/host/%.o,$(MSGS_WIRE_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(MSGS_LIB_SAN): $(patsubst $(GEN)/%.c,$(BUILD)/san/gen/%.o,$(MSGS_SRCS)) \
                 $(patsubst %.c,$(BUILD)/san/%.o,$(MSGS_WIRE_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^

ALL_TARGETS += $(MSGS_LIB)
