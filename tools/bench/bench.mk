# tools/bench - gadpp-bench-plan and `make bench-plan` (a BENCH_STEPS entry):
# the paper's Tables 2-4 on the ten maps, MovingAI samples against their
# optima, scaling, warm replans. Outputs in build/bench/ (summary.md first).

BENCH_PLAN := $(BIN)/gadpp-bench-plan
BENCH_PLAN_OBJS := $(BUILD)/host/tools/bench/bench_plan.o $(BUILD)/host/tools/bench/ompl_log.o \
                   $(BUILD)/host/tools/plan/plan_job.o
BENCH_OUT := $(BUILD)/bench

$(BENCH_PLAN): $(BENCH_PLAN_OBJS) $(HOSTLIB) $(LIB_HOST)
	@mkdir -p $(@D)
	$(CC) -o $@ $(BENCH_PLAN_OBJS) $(HOSTLIB) $(LIB_HOST) -lm

ALL_TARGETS += $(BENCH_PLAN)

.PHONY: bench-plan
bench-plan: $(BENCH_PLAN)
	@tools/bench/bench_plan.sh $(BENCH_PLAN) $(BENCH_OUT)

BENCH_STEPS += bench-plan

# make test-ompl-log: --ompl-log's files read the way OMPL's
# ompl_benchmark_statistics.py reads them (tools/bench/check_ompl_log.py).
.PHONY: test-ompl-log
test-ompl-log: $(BENCH_PLAN)
	@timeout 120 tools/bench/test_ompl_log.sh $(BENCH_PLAN)

TEST_STEPS += test-ompl-log
