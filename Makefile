# GADPP - top-level build.
#
#   make            install missing packages, build everything for the host
#   make test       unit tests (ASan+UBSan), Cortex-M4F cross build and QEMU
#                   vectors, multi-process simulations in private namespaces
#   make sim        run the default dynamic scenario end to end
#   make cross      build the core (and firmware) for Cortex-M4F, print sizes
#   make bench      benchmarks: tables like the paper's, scaling, MCU counts
#   make maps-svg   draw every map in maps/ to build/maps/*.svg
#   make fuzz       long fuzzing runs of every loader and decoder
#   make deps       only install the Debian packages (idempotent)
#
# Each part of the tree brings its own fragment (lib/lib.mk, host/host.mk,
# ...); they add to the lists below and define their own rules.

.DEFAULT_GOAL := all
# Keep intermediate objects (tests are built through pattern chains).
.SECONDARY:
SHELL := /bin/bash

BUILD ?= build
BIN := $(BUILD)/bin
GEN := $(BUILD)/gen

# REAL=double builds the core with double; the default float is what a
# Cortex-M4F runs, and what the bit-for-bit host/target comparison uses.
REAL ?= float
ifeq ($(REAL),double)
REAL_DEF := -DGADPP_DOUBLE
else
REAL_DEF :=
endif

CC := gcc
CXX := g++
OPT ?= -O2 -g
DEPFLAGS = -MMD -MP
INCLUDES := -Ilib/include -I$(BUILD)/config/host -Ihost/include -Imsgs/include -I$(GEN)
# The portable core's promise: clean C99 under every warning we can name.
CORE_WARN := -std=c99 -pedantic -Wall -Wextra -Wmissing-prototypes -Wshadow \
             -Wstrict-prototypes -Wdouble-promotion -Werror
# Host code (processes, tools, tests) is C99 with POSIX, warning-free too.
HOST_WARN := -std=c99 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Werror
SAN := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer

LCM_LIBS := $(shell PKG_CONFIG_PATH=$(CURDIR)/msgs/pkgconfig pkg-config --libs lcm 2>/dev/null || echo -llcm)

# Lists the fragments add to.
ALL_TARGETS :=      # built by `make`
UNIT_TESTS :=       # cmocka binaries, run by test-unit
TEST_STEPS :=       # phony targets `make test` runs after the unit tests, in order
CROSS_TARGETS :=    # built by `make cross`
BENCH_STEPS :=      # phony targets `make bench` runs
FUZZ_STEPS :=       # phony targets `make fuzz` runs

# Two host variants of every object: release ($(BUILD)/host) for tools and
# processes, sanitized ($(BUILD)/san) for the unit tests.
$(BUILD)/host/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(HOST_WARN) $(OPT) $(REAL_DEF) $(INCLUDES) $(EXTRA_CFLAGS) $(DEPFLAGS) -c $< -o $@
$(BUILD)/san/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(HOST_WARN) -O1 -g $(SAN) $(REAL_DEF) $(INCLUDES) $(EXTRA_CFLAGS) $(DEPFLAGS) -c $< -o $@
$(BUILD)/host/%.o: %.cpp
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -Wall -Wextra -Werror $(OPT) $(REAL_DEF) $(INCLUDES) $(EXTRA_CFLAGS) $(DEPFLAGS) -c $< -o $@
$(BUILD)/san/%.o: %.cpp
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -Wall -Wextra -Werror -O1 -g $(SAN) $(REAL_DEF) $(INCLUDES) $(EXTRA_CFLAGS) $(DEPFLAGS) -c $< -o $@

# First: the dependency check (scripts/check_deps.py) leads TEST_STEPS.
-include scripts/scripts.mk
include msgs/msgs.mk
include lib/lib.mk
include host/host.mk
-include firmware/firmware.mk
-include basestation/basestation.mk
-include robot/robot.mk
# Tools last: the system runs in tools/sim come after each part's own tests.
-include tools/tools.mk
-include bench/bench.mk
-include tests/tests.mk
# Installing for users (make install, test-install) needs every binary's rule.
-include pkg/pkg.mk

.PHONY: all build-all deps test test-run test-unit cross bench fuzz clean help

# `make` and `make test` install what is missing first, in their own step,
# so that nothing compiles against a half-installed system.
all: deps
	@$(MAKE) --no-print-directory build-all
build-all: $(ALL_TARGETS)

deps:
	@./scripts/deps.sh

test: deps
	@$(MAKE) --no-print-directory test-run

# Every step runs even after one fails, so one run shows every failure;
# the closing line counts the steps.
test-run: build-all
	@pass=0; fail=0; failed=""; t0=$$(date +%s); \
	for s in test-unit $(TEST_STEPS); do \
	  echo "==== $$s"; s0=$$(date +%s); \
	  if $(MAKE) --no-print-directory $$s; then pass=$$((pass+1)); r=ok; \
	  else fail=$$((fail+1)); failed="$$failed $$s"; r=FAILED; fi; \
	  echo "==== $$s: $$r in $$(( $$(date +%s) - s0 )) s"; \
	done; \
	echo "make test: $$(( $$(date +%s) - t0 )) s"; \
	[ $$fail -eq 0 ] || echo "failed steps:$$failed"; \
	echo "steps: $$pass passed, $$fail failed"; \
	[ $$fail -eq 0 ]

# Runs every cmocka binary, all of them even after a failure, and closes
# with the plain "N passed, N failed" line over the test binaries.
test-unit: $(UNIT_TESTS)
	@pass=0; fail=0; failed=""; \
	for t in $(UNIT_TESTS); do \
	  echo "== $$t"; \
	  if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ./$$t 2>&1; then pass=$$((pass+1)); \
	  else fail=$$((fail+1)); failed="$$failed $$t"; fi; \
	done; \
	echo "unit: $$pass passed, $$fail failed"; \
	[ $$fail -eq 0 ] || { echo "failed:$$failed"; exit 1; }

cross: deps
	@$(MAKE) --no-print-directory $(CROSS_TARGETS)

bench: deps
	@$(MAKE) --no-print-directory build-all
	@set -e; for s in $(BENCH_STEPS); do $(MAKE) --no-print-directory $$s; done

fuzz: deps
	@set -e; for s in $(FUZZ_STEPS); do $(MAKE) --no-print-directory $$s; done

clean:
	rm -rf $(BUILD)

help:
	@sed -n '3,13p' Makefile

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
