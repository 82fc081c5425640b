# tools/plan - gadpp-plan: one GA plan on a map file, reported as text or
# JSON (and SVG). plan_job.c is shared with the benchmark (bench/).

PLAN := $(BIN)/gadpp-plan
PLAN_JOB_OBJ := $(BUILD)/host/tools/plan/plan_job.o
PLAN_OBJS := $(BUILD)/host/tools/plan/plan.o $(PLAN_JOB_OBJ)

$(PLAN): $(PLAN_OBJS) $(HOSTLIB) $(LIB_HOST)
	@mkdir -p $(@D)
	$(CC) -o $@ $(PLAN_OBJS) $(HOSTLIB) $(LIB_HOST) -lm

ALL_TARGETS += $(PLAN)

# The CLI on good and bad arguments: outputs and exit codes.
.PHONY: test-plan-cli
test-plan-cli: $(PLAN)
	@timeout 300 tests/sim/plan_cli.sh $(PLAN)

TEST_STEPS += test-plan-cli
