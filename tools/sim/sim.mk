# tools/sim - the whole system, end to end: tools/sim/gadpp-sim runs the
# sensor-node processes, the base station and the robot over LCM in private
# network namespaces and judges the run; `make sim` is the README's main
# command, `make tables` the paper's Tables 5-7; the system tests check the
# launcher's own verdict and cleanup, then run one full multi-process run
# per paper field and one across three namespaces.
#
#   make sim [SCENARIO=maps/scenarios/paper-100.scn] [SEED=3] [SPEEDUP=4] [BS=m4]
#            BS=m4: the base station plans on the emulated Cortex-M4F
#            (gadpp-sim --bs m4; basestation/README.md)
#   make tables [TABLES_SPEEDUP=6] [TABLES_SEEDS=10]

SCENARIO ?= maps/scenarios/paper-50.scn
SEED ?= 1
SPEEDUP ?= 1
BS ?= host
TABLES_SPEEDUP ?= 6
TABLES_SEEDS ?= 10
SIM_DEPS := $(BIN)/gadpp-bs-replay $(BIN)/gadpp-robot-replay $(BIN)/gadpp-node $(BIN)/gadpp-field $(BIN)/gadpp-basestation $(BIN)/gadpp-robot \
            $(BIN)/gadpp-simview $(BIN)/gadpp-simmon $(BIN)/gadpp-viewer $(BIN)/gadpp-keygen

.PHONY: sim sim-run tables tables-run test-system-paper50 test-system-paper100 \
        test-system-three-hosts test-system-verdict test-tables-count

sim: deps
	@$(MAKE) --no-print-directory sim-run
sim-run: $(SIM_DEPS) $(if $(filter m4,$(BS)),$(BS_M4_ELF))
	@tools/sim/gadpp-sim --scenario $(SCENARIO) --seed $(SEED) --speedup $(SPEEDUP) --bs $(BS)

tables: deps
	@$(MAKE) --no-print-directory tables-run
tables-run: $(SIM_DEPS)
	@tools/sim/paper-tables --speedup $(TABLES_SPEEDUP) --seeds $(TABLES_SEEDS) --out $(BUILD)/tables

test-system-paper50: $(SIM_DEPS)
	@timeout 110 tests/sim/system_paper50.sh
# The outer timeouts stay above the launcher's own limit for the robot (the
# scenario's duration / speed-up + 20 s) plus setup and judging: paper-100
# may take 240 s at speed-up 2, so 140 s wall, and a run that arrives late
# but in time must be judged, not killed (it was, at 110 s).
test-system-paper100: $(SIM_DEPS)
	@timeout 180 tests/sim/system_paper100.sh
test-system-three-hosts: $(SIM_DEPS)
	@timeout 110 tests/sim/system_three_hosts.sh
# paper-tables' counting on made-up runs (no processes, no network).
test-tables-count:
	@timeout 30 tests/sim/tables_count.sh
test-system-verdict: $(SIM_DEPS)
	@timeout 90 tests/sim/system_verdict.sh

# The base station planning on the emulated Cortex-M4F: host vs board on a
# fixed request set, the link's failures, one paper-50 run with --bs m4.
.PHONY: test-bs-m4
test-bs-m4: $(SIM_DEPS) $(BS_M4_ELF) $(BS_M4_COMPARE)
	@timeout 300 tests/sim/bs_m4.sh

TEST_STEPS += test-tables-count test-system-verdict test-system-paper50 test-system-paper100 test-system-three-hosts test-bs-m4
