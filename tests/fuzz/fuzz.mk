# tests/fuzz/ - libFuzzer targets for everything that reads bytes from
# outside: the loaders (fuzz_map.c etc.: native, MovingAI, .scen and .tri maps,
# scenarios, JSON), every LCM type's generated decoder (fuzz_decode.c, one
# binary per type), and the handlers the processes run on received bytes
# (firmware node and UART framing, base station and its M4F planner link,
# robot path and tracks rules, the robot's lidar tracker).
#
#   make test-fuzz-short   replays tests/fuzz/regress/<target>/ and fuzzes
#                          every target FUZZ_SHORT_SECONDS (in `make test`)
#   make fuzz-msgs         the message targets FUZZ_SECONDS each (`make fuzz`,
#                          after fuzz-host for the loaders, below)
#
# Everything is built with clang: sources once into objects with
# -fsanitize=fuzzer-no-link (so coverage reaches into the code under test),
# then linked per target with -fsanitize=fuzzer. Corpora grow in
# build/fuzz/corpora/<target> (fuzz-host empties build/fuzz/corpus),
# crashes land in build/fuzz/crashes/<target>/.

FUZZ_DIR := $(BUILD)/fuzz
FUZZ_SHORT_SECONDS ?= 4
# make fuzz means long runs: 10 minutes a target unless FUZZ_SECONDS is given.
FUZZ_SECONDS ?= 600

FZ_CC := clang
FZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FZ_CFLAGS := -std=c99 -D_POSIX_C_SOURCE=200809L -O1 -g $(FZ_SAN) $(REAL_DEF) -DGADPP_HOST_VERSION='"$(GADPP_VERSION)"' \
             -Ilib/include -I$(CONFIG_HOST) -Ihost/include -Imsgs/include -Ifirmware/include -Ibasestation -Irobot -Itests/fuzz -I$(GEN)

$(FUZZ_DIR)/obj/%.o: %.c | $(MSGS_STAMP)
	@mkdir -p $(@D)
	$(FZ_CC) $(FZ_CFLAGS) -fsanitize=fuzzer-no-link $(DEPFLAGS) -c $< -o $@
# lcm-gen's code: gnu99 and no warnings, as msgs.mk builds it.
$(FUZZ_DIR)/obj/$(GEN)/%.o: $(GEN)/%.c $(MSGS_STAMP)
	@mkdir -p $(@D)
	$(FZ_CC) -std=gnu99 -w -O1 -g $(FZ_SAN) -fsanitize=fuzzer-no-link -I$(GEN) -c $< -o $@

# The decoder targets' copy records the generated code's mallocs (fuzz_alloc.h).
$(FUZZ_DIR)/obj-dec/%.o: $(GEN)/%.c tests/fuzz/fuzz_alloc.h $(MSGS_STAMP)
	@mkdir -p $(@D)
	$(FZ_CC) -std=gnu99 -w -O1 -g $(FZ_SAN) -fsanitize=fuzzer-no-link -I$(GEN) \
	    -include tests/fuzz/fuzz_alloc.h -c $< -o $@

fz_objs = $(patsubst %.c,$(FUZZ_DIR)/obj/%.o,$(1))
FZ_LIB_OBJS := $(call fz_objs,$(LIB_SRCS))
FZ_MSG_OBJS := $(call fz_objs,$(MSGS_SRCS) $(MSGS_WIRE_SRCS))
FZ_HOST_OBJS := $(call fz_objs,$(HOST_SRCS))
FZ_FW_OBJS := $(call fz_objs,$(FW_SRCS))
FZ_BS_OBJS := $(call fz_objs,$(BS_SRCS))
FZ_ROBOT_OBJS := $(call fz_objs,robot/path_accept.c robot/boot_window.c robot/controller.c)
FZ_TRACKS_OBJS := $(call fz_objs,robot/tracks_accept.c robot/boot_window.c)
FZ_TRACKER_OBJS := $(call fz_objs,robot/tracker.c robot/scan_wire.c)
FZ_LINK = $(FZ_CC) $(FZ_SAN) -fsanitize=fuzzer -o $@ $^

FZ_DECODE_TARGETS := $(patsubst %,decode_%,$(MSGS_TYPES))
FZ_DECODE_BINS := $(patsubst %,$(FUZZ_DIR)/fuzz_%,$(FZ_DECODE_TARGETS))
FZ_DEC_OBJS := $(patsubst $(GEN)/%.c,$(FUZZ_DIR)/obj-dec/%.o,$(MSGS_SRCS)) \
               $(FUZZ_DIR)/obj/tests/fuzz/fuzz_alloc.o
$(FZ_DECODE_BINS): $(FUZZ_DIR)/fuzz_decode_%: tests/fuzz/fuzz_decode.c tests/fuzz/fuzz_records.h \
                   tests/fuzz/fuzz_alloc.h $(FZ_DEC_OBJS) | $(MSGS_STAMP)
	@mkdir -p $(@D)
	$(FZ_CC) $(FZ_CFLAGS) -fsanitize=fuzzer -DFUZZ_TYPE=$* $(if $(filter path,$*),-DFUZZ_PATH_T) \
	    -o $@ $< $(FZ_DEC_OBJS) $(LCM_LIBS)

$(FUZZ_DIR)/fuzz_fw_node: $(FUZZ_DIR)/obj/tests/fuzz/fuzz_fw_node.o $(FZ_FW_OBJS) $(FZ_LIB_OBJS) $(FZ_MSG_OBJS)
	$(FZ_LINK) $(LCM_LIBS) -lm
$(FUZZ_DIR)/fuzz_fw_frame: $(FUZZ_DIR)/obj/tests/fuzz/fuzz_fw_frame.o $(FZ_FW_OBJS) $(FZ_LIB_OBJS) $(FZ_MSG_OBJS)
	$(FZ_LINK) $(LCM_LIBS) -lm
$(FUZZ_DIR)/fuzz_bs_node: $(FUZZ_DIR)/obj/tests/fuzz/fuzz_bs_node.o $(FZ_BS_OBJS) $(FZ_HOST_OBJS) $(FZ_LIB_OBJS) $(FZ_MSG_OBJS)
	$(FZ_LINK) $(LCM_LIBS) -lccd -lm
# The base station's serial link to its M4F planner: the codec alone.
$(FUZZ_DIR)/fuzz_bs_link: $(FUZZ_DIR)/obj/tests/fuzz/fuzz_bs_link.o $(FUZZ_DIR)/obj/basestation/bs_link.o $(FZ_LIB_OBJS)
	$(FZ_LINK) -lm
$(FUZZ_DIR)/fuzz_robot_accept: $(FUZZ_DIR)/obj/tests/fuzz/fuzz_robot_accept.o $(FZ_ROBOT_OBJS) $(FZ_HOST_OBJS) $(FZ_LIB_OBJS) $(FZ_MSG_OBJS)
	$(FZ_LINK) $(LCM_LIBS) -lm

$(FUZZ_DIR)/fuzz_robot_tracker: $(FUZZ_DIR)/obj/tests/fuzz/fuzz_robot_tracker.o $(FZ_TRACKER_OBJS) $(FZ_HOST_OBJS) $(FZ_LIB_OBJS) $(FZ_MSG_OBJS)
	$(FZ_LINK) $(LCM_LIBS) -lm

# The wire pre-check against the decoders (fuzz_msg_wire.c): it links the
# malloc-recording copy of the generated code, as the decode targets do.
$(FUZZ_DIR)/fuzz_msg_wire: $(FUZZ_DIR)/obj/tests/fuzz/fuzz_msg_wire.o \
                           $(FUZZ_DIR)/obj/msgs/msg_wire.o $(FZ_DEC_OBJS)
	$(FZ_LINK) $(LCM_LIBS)

$(FUZZ_DIR)/fuzz_robot_tracks: $(FUZZ_DIR)/obj/tests/fuzz/fuzz_robot_tracks.o $(FZ_TRACKS_OBJS) $(FZ_HOST_OBJS) $(FZ_LIB_OBJS) $(FZ_MSG_OBJS)
	$(FZ_LINK) $(LCM_LIBS) -lm

FZ_MSG_TARGETS := $(FZ_DECODE_TARGETS) msg_wire fw_node fw_frame bs_node bs_link robot_accept \
                  robot_tracks robot_tracker
FZ_MSG_BINS := $(patsubst %,$(FUZZ_DIR)/fuzz_%,$(FZ_MSG_TARGETS))
# fuzz-host's targets (below); the short run covers them too.
FZ_LOADER_TARGETS := map scenario json pgm
FZ_LOADER_BINS := $(patsubst %,$(FUZZ_DIR)/fuzz_%,$(FZ_LOADER_TARGETS))

# Seeds: valid encoded messages and episodes, written by a host program.
FZ_SEEDS_BIN := $(FUZZ_DIR)/gadpp-fuzz-seeds
$(BUILD)/host/tests/fuzz/seeds.o: | $(MSGS_STAMP)
$(BUILD)/host/tests/fuzz/seeds.o: EXTRA_CFLAGS = -Ifirmware/include
$(FZ_SEEDS_BIN): $(BUILD)/host/tests/fuzz/seeds.o $(BUILD)/host/basestation/bs_link.o $(FW_LIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm

# The loaders (make fuzz-host, in make fuzz): libFuzzer harnesses for every
# host loader (tests/fuzz/fuzz_{map,scenario,json,pgm}.c), built with clang
# against the host and core sources in one step, run FUZZ_SECONDS each from
# a corpus of the shipped maps, scenarios and test files. Crashes land in
# build/fuzz/.
FZ_LOADER_FLAGS := -std=c99 -D_POSIX_C_SOURCE=200809L -O1 -g -fsanitize=fuzzer,address,undefined \
                   -fno-sanitize-recover=undefined $(REAL_DEF) -Ilib/include -I$(CONFIG_HOST) -Ihost/include -Imsgs/include \
                   -DGADPP_FUZZ_MAPDIR='"$(CURDIR)/tests/data/maps"' -DGADPP_HOST_VERSION='"$(GADPP_VERSION)"'

# The loaders need no LCM (the wire contract lives in msgs/).
$(FZ_LOADER_BINS): $(FUZZ_DIR)/fuzz_%: tests/fuzz/fuzz_%.c $(HOST_SRCS) $(LIB_SRCS)
	@mkdir -p $(@D)
	clang $(FZ_LOADER_FLAGS) -o $@ $< $(HOST_SRCS) $(LIB_SRCS) -lm

# Seeds: map files get the format byte the harness expects in front.
.PHONY: fuzz-host
fuzz-host: $(FZ_LOADER_BINS)
	@set -e; c=$(BUILD)/fuzz/corpus; rm -rf $$c; mkdir -p $$c/map $$c/scenario $$c/json; \
	for f in maps/*.map maps/scenarios/*.map tests/data/maps/*.map; do \
	  { printf '\0'; cat $$f; } > $$c/map/n_$$(basename $$f); done; \
	{ printf '\1'; cat maps/movingai/arena.map; } > $$c/map/m_arena; \
	{ printf '\1'; cat tests/data/maps/small-grid.map; } > $$c/map/m_small; \
	{ printf '\2'; cat tests/data/maps/two.tri; } > $$c/map/t_two; \
	{ printf '\3'; head -n 40 maps/movingai/arena.map.scen; } > $$c/map/s_arena; \
	cp maps/scenarios/*.scn $$c/scenario/; \
	mkdir -p $$c/pgm; printf 'P5\n# s\n3 2\n255\n\376\000\200\376\376\000' > $$c/pgm/p5; \
	printf 'P2\n3 2\n15\n0 15 7\n15 15 0\n' > $$c/pgm/p2; \
	printf '{"path": [[0,0],[1,2.5e0]], "control_points": [{"x": 1, "y": -2}], "t": [true, false, null, "\\u00e9"]}' > $$c/json/run.json; \
	for z in $(FZ_LOADER_TARGETS); do \
	  echo "fuzz-host: $$z for $(FUZZ_SECONDS) s"; \
	  (cd $(BUILD)/fuzz && ./fuzz_$$z -max_total_time=$(FUZZ_SECONDS) -max_len=65536 -timeout=10 \
	      -artifact_prefix=crash_$$z- corpus/$$z 2>&1 | tail -n 3); \
	done

FUZZ_STEPS += fuzz-host

.PHONY: fuzz-build test-fuzz-short fuzz-msgs
fuzz-build: $(FZ_MSG_BINS) $(FZ_LOADER_BINS) $(FZ_SEEDS_BIN)

test-fuzz-short: fuzz-build
	@timeout 600 tests/fuzz/run.sh $(FUZZ_DIR) $(FUZZ_SHORT_SECONDS) $(FZ_LOADER_TARGETS) $(FZ_MSG_TARGETS)

fuzz-msgs: fuzz-build
	@tests/fuzz/run.sh $(FUZZ_DIR) $(FUZZ_SECONDS) $(FZ_MSG_TARGETS)

TEST_STEPS += test-fuzz-short
FUZZ_STEPS += fuzz-msgs

# The processes under injection (gadpp-inject, tests/actors/inject/), with a
# deployment key; the second run also loses 20 % of all datagrams
# (gadpp-netem, as tests/sim/fault_loss.sh).
.PHONY: test-reliability-inject test-reliability-loss
test-reliability-inject: $(INJECT_BIN) $(BIN)/gadpp-keygen
	@timeout 300 tests/sim/reliability_inject.sh
test-reliability-loss: $(INJECT_BIN) $(BIN)/gadpp-keygen
	@RELIABILITY_LOSS=0.2 timeout 300 tests/sim/reliability_inject.sh
TEST_STEPS += test-reliability-inject test-reliability-loss

# The captured-node attack of SECURITY.md (gadpp-captured,
# tests/actors/captured/): one node's keys forge paths and another
# cluster's alerts, reports and heartbeats; all refused and counted.
.PHONY: test-attack-captured
test-attack-captured: $(CAPTURED_BIN) $(BIN)/gadpp-keygen
	@timeout 300 tests/sim/attack_captured_node.sh
TEST_STEPS += test-attack-captured

# The flood of SECURITY.md: the same node's keys at 100x a sender's normal
# rate per kind; the budgets drop it before the MAC, the robot arrives.
.PHONY: test-attack-flood
test-attack-flood: $(CAPTURED_BIN) $(BIN)/gadpp-keygen
	@timeout 300 tests/sim/attack_flood.sh
TEST_STEPS += test-attack-flood

# Key rotation during a run (SECURITY.md): epoch 2 installed at every
# process by SIGHUP, the switch, the end of the overlap; nothing genuine
# refused, paths kept flowing, a node captured before the rotation refused.
.PHONY: test-fault-rotate
test-fault-rotate: $(CAPTURED_BIN) $(BIN)/gadpp-keygen
	@timeout 300 tests/sim/fault_rotate.sh
TEST_STEPS += test-fault-rotate
