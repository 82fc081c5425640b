# tools/soak - robustness of the whole system: fault injection (message
# loss, delay and duplication, kill -9 of nodes, heads and the base station),
# soak runs over randomized dynamic scenarios, and valgrind over one full
# simulation.
#
#   make test-faults     the quick fault scenarios (part of make test)
#   make faults          every fault scenario in tests/sim/fault_*.sh
#   make soak [SOAK_SEEDS=1..100] [SOAK_SPEEDUP=5]
#                        randomized scenarios -> build/soak/summary.{md,csv}
#   make test-soak-smoke three seeds of the soak (part of make test)
#   make ablation [ABLATION_SEEDS=1..100] [ABLATION_MODES="off net scan both oracle"]
#                        the soak and the fast scenarios under each safety
#                        configuration -> build/ablation/summary.md, chart.svg
#   make valgrind-sim    base station, robot and two nodes under valgrind
#
# gadpp-netem stands in for the netem qdisc, which this kernel lacks: an
# NFQUEUE rule gives it the packets, it drops, delays and repeats them.

SOAK_SEEDS ?= 1..100
SOAK_SPEEDUP ?= 5
SOAK_LIB_SRCS := tools/soak/impair.c tools/soak/soakgen.c tools/soak/faultlog.c
SOAK_LIB := $(BUILD)/host/libgadpp_soak.a
SOAK_LIB_SAN := $(BUILD)/san/libgadpp_soak.a
SOAK_BINS := $(BIN)/gadpp-netem $(BIN)/gadpp-soakgen $(BIN)/gadpp-faultcheck

$(SOAK_LIB): $(patsubst %.c,$(BUILD)/host/%.o,$(SOAK_LIB_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(SOAK_LIB_SAN): $(patsubst %.c,$(BUILD)/san/%.o,$(SOAK_LIB_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^

$(BIN)/gadpp-netem: $(BUILD)/host/tools/soak/netem_main.o $(SOAK_LIB) $(HOSTLIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ -lnetfilter_queue -lnfnetlink -lm
$(BIN)/gadpp-soakgen: $(BUILD)/host/tools/soak/soakgen_main.o $(SOAK_LIB) $(HOSTLIB) $(LIB_HOST)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ -lm
# faultlog and faultcheck read run logs through simview's decoder.
SOAK_SV_OBJS := $(BUILD)/host/tools/soak/faultcheck.o $(BUILD)/host/tools/soak/faultlog.o \
                $(BUILD)/san/tools/soak/faultlog.o
$(SOAK_SV_OBJS): EXTRA_CFLAGS += -Itools/simview
$(SOAK_SV_OBJS): | $(MSGS_STAMP)
$(BIN)/gadpp-faultcheck: $(BUILD)/host/tools/soak/faultcheck.o $(SOAK_LIB) $(SV_LIB) $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm

ALL_TARGETS += $(SOAK_BINS)
TEST_LIBS += $(SOAK_LIB_SAN)
$(BUILD)/san/tests/unit/test_soak.o: INCLUDES += -Itools/soak -Itools/simview

FAULT_DEPS := $(SIM_DEPS) $(SOAK_BINS)
# The quick set: each well under a minute at its speed-up.
FAULT_QUICK := fault_loss fault_kill_head fault_kill_basestation
FAULT_ALL := $(patsubst tests/sim/%.sh,%,$(sort $(wildcard tests/sim/fault_*.sh)))
FAULT_ALL := $(filter-out fault_lib fault_valgrind,$(FAULT_ALL))

.PHONY: test-faults faults soak soak-run test-soak-smoke valgrind-sim ablation ablation-run
# Every script runs even after a failure; the step fails at the end. The
# processes run from a copy of build/bin taken first, so that a relink
# during the series (another make) cannot remove a binary under a run.
FAULT_SNAP = rm -rf $(BUILD)/fault-bin && cp -a $(BIN) $(BUILD)/fault-bin && \
             export GADPP_SIM_BIN=$(CURDIR)/$(BUILD)/fault-bin
test-faults: $(FAULT_DEPS)
	@$(FAULT_SNAP); fail=0; \
	for f in $(FAULT_QUICK); do timeout 150 tests/sim/$$f.sh || fail=1; done; [ $$fail -eq 0 ]
faults: $(FAULT_DEPS)
	@$(FAULT_SNAP); fail=0; \
	for f in $(FAULT_ALL); do timeout 300 tests/sim/$$f.sh || fail=1; done; [ $$fail -eq 0 ]

soak: deps
	@$(MAKE) --no-print-directory soak-run
soak-run: $(FAULT_DEPS)
	@tools/soak/soak-run --seeds $(SOAK_SEEDS) --speedup $(SOAK_SPEEDUP) --out $(BUILD)/soak
test-soak-smoke: $(FAULT_DEPS)
	@timeout 300 tools/soak/soak-run --seeds 1..3 --speedup $(SOAK_SPEEDUP) \
	    --out $(BUILD)/soak-smoke --strict

# What each part of the robot's safety prevents: the soak's seeds and the
# fast scenarios under each --safety configuration (tools/sim/ablation;
# about 25 min of wall time per configuration at the defaults).
ABLATION_SEEDS ?= 1..100
ABLATION_FAST_SEEDS ?= 1..5
ABLATION_MODES ?= off net scan both oracle
ablation: deps
	@$(MAKE) --no-print-directory ablation-run
ablation-run: $(FAULT_DEPS)
	@tools/sim/ablation --seeds $(ABLATION_SEEDS) --fast-seeds $(ABLATION_FAST_SEEDS) \
	    --modes "$(ABLATION_MODES)" --speedup $(SOAK_SPEEDUP) --out $(BUILD)/ablation

valgrind-sim: $(FAULT_DEPS)
	@timeout 600 tests/sim/fault_valgrind.sh

# In `make test`: the quick faults and three soak seeds. They were out of it
# while killing the base station or a head could end in a collision (the
# robot drove on along its last path with nobody replanning); since the base
# station re-sends the plan in use and the robot holds when its path goes
# stale, and movers are drawn swept along their velocity, every fault
# scenario passes (`make faults`) and the soak has had no collision
# (tools/soak/README.md has the figures).
TEST_STEPS += test-faults test-soak-smoke
