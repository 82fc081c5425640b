# bench/ - the planning benchmark: gadpp-bench-plan and `make bench-plan` (a
# BENCH_STEPS entry): the paper's Tables 2-4 on the ten maps, MovingAI
# samples against their optima, scaling, warm replans, and the baselines it
# compares the planner with (baseline_anyangle.c: A*, Theta*, the
# visibility-graph optimum). Outputs in build/bench/ (summary.md first).

# The baselines, a library of their own so that tests/unit/test_baseline.c
# links exactly what the bench runs.
BENCH_BASE_SRCS := bench/baseline_anyangle.c
BENCH_BASE_LIB := $(BUILD)/host/libgadpp_bench.a
BENCH_BASE_LIB_SAN := $(BUILD)/san/libgadpp_bench.a
$(BENCH_BASE_LIB): $(patsubst %.c,$(BUILD)/host/%.o,$(BENCH_BASE_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(BENCH_BASE_LIB_SAN): $(patsubst %.c,$(BUILD)/san/%.o,$(BENCH_BASE_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
TEST_LIBS += $(BENCH_BASE_LIB_SAN)
$(BUILD)/san/tests/unit/test_baseline.o: INCLUDES += -Ibench

BENCH_PLAN := $(BIN)/gadpp-bench-plan
BENCH_PLAN_OBJS := $(BUILD)/host/bench/bench_plan.o $(BUILD)/host/bench/ompl_log.o \
                   $(BUILD)/host/tools/plan/plan_job.o
BENCH_OUT := $(BUILD)/bench

$(BENCH_PLAN): $(BENCH_PLAN_OBJS) $(BENCH_BASE_LIB) $(HOSTLIB) $(LIB_HOST)
	@mkdir -p $(@D)
	$(CC) -o $@ $(BENCH_PLAN_OBJS) $(BENCH_BASE_LIB) $(HOSTLIB) $(LIB_HOST) -lm

ALL_TARGETS += $(BENCH_PLAN)

.PHONY: bench-plan
bench-plan: $(BENCH_PLAN)
	@bench/bench_plan.sh $(BENCH_PLAN) $(BENCH_OUT)

BENCH_STEPS += bench-plan

# make test-ompl-log: --ompl-log's files read the way OMPL's
# ompl_benchmark_statistics.py reads them (bench/check_ompl_log.py).
.PHONY: test-ompl-log
test-ompl-log: $(BENCH_PLAN)
	@timeout 120 bench/test_ompl_log.sh $(BENCH_PLAN)

TEST_STEPS += test-ompl-log
