# tools/report - figures that are measured, not typed: `make flaky` runs
# one `make test` step K times and counts its passes; `make report` writes
# docs/results.md from what the bench, the tables, the soak, the faults,
# the flake counts and the ablation left in build/, with the commit and the
# machine, for the README to link to.
#
#   make flaky STEP=test-system-paper50 N=10   (build/flaky/STEP.txt)
#   make report                                (docs/results.md)

STEP ?=
N ?= 10

.PHONY: flaky report

flaky: build-all
	@tools/report/flaky --step "$(STEP)" --runs "$(N)" --out $(BUILD)/flaky \
	    --steps "test-unit $(TEST_STEPS)"

report:
	@tools/report/make-report --build $(BUILD) --out docs/results.md \
	    --mcu "$(ARM_SIZE) $(LIB_M4) $(VEC_OUT)/m4.txt"
