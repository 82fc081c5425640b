# tests/vectors/vectors.mk - the core's test vectors, built for the host and
# for the Cortex-M4F, run (the ELF under QEMU mps2-an386) and compared line
# by line: make test-qemu. Included from lib/port/cortex-m4/port.mk.
#
#   make test-qemu   host vs target, bit for bit; fails on any difference
#   make bench-mcu   flash/RAM of the core and of vectors.elf, and the RAM
#                    and instruction count of the 100 x 100 m, P = 32 plan
#   make cross       also builds vectors.elf and prints its size

VEC_DIR := tests/vectors
VEC_HOST := $(BUILD)/host/vectors
VEC_M4 := $(BUILD)/cortex-m4/vectors.elf
VEC_OUT := $(BUILD)/vectors

# Which modules of the core are finished: $(VEC_HAVE) says which groups of
# functions the host library defines (gen_have.sh); the vectors of the rest
# are skipped with an "info skipped" line. Both builds use the same header,
# and both libraries come from the same sources.
VEC_HAVE := $(VEC_OUT)/have.h
$(VEC_HAVE): $(LIB_HOST) $(VEC_DIR)/gen_have.sh
	@mkdir -p $(@D)
	@$(VEC_DIR)/gen_have.sh nm $(LIB_HOST) $@
# (It runs whenever the library is newer, but rewrites the header only when
# the set of groups changes: only then is vectors.o rebuilt.)
VEC_DEFS := -include $(VEC_HAVE)

# The vector program computes inputs in float too, so it gets the core's
# warnings and floating-point flags on both machines; and no
# auto-vectorization on the host, because GCC's vectorizer can fuse
# multiply-adds in spite of -ffp-contract=off (see check_nofma.sh).
VEC_HOST_CFLAGS := $(CORE_WARN) $(OPT) $(LIB_FPFLAGS) -fno-tree-vectorize $(REAL_DEF) -Ilib/include -I$(CONFIG_HOST)
VEC_M4_CFLAGS := $(ARM_CFLAGS) $(LIB_FPFLAGS) $(REAL_DEF) -Ilib/include -I$(PORT_M4_DIR) $(VEC_DEFS)

$(BUILD)/host/tests/vectors/vectors.o: $(VEC_DIR)/vectors.c $(VEC_HAVE)
	@mkdir -p $(@D)
	$(CC) $(VEC_HOST_CFLAGS) $(VEC_DEFS) $(DEPFLAGS) -c $< -o $@
$(BUILD)/host/tests/vectors/measure_none.o: $(VEC_DIR)/measure_none.c
	@mkdir -p $(@D)
	$(CC) $(VEC_HOST_CFLAGS) $(DEPFLAGS) -c $< -o $@
$(VEC_HOST): $(BUILD)/host/tests/vectors/vectors.o $(BUILD)/host/tests/vectors/measure_none.o $(LIB_HOST)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ -lm

# The same program under ASan and UBSan at -O1: undefined behaviour in the
# core or here would make results compiler-dependent, so it runs too, and
# must print the same lines.
VEC_SAN := $(BUILD)/san/vectors
$(VEC_SAN): $(VEC_DIR)/vectors.c $(VEC_DIR)/measure_none.c $(VEC_HAVE) $(LIB_SAN)
	@mkdir -p $(@D)
	$(CC) $(CORE_WARN) -O1 -g $(SAN) $(LIB_FPFLAGS) -fno-tree-vectorize $(REAL_DEF) -Ilib/include -I$(CONFIG_HOST) \
	  $(VEC_DEFS) -o $@ $(VEC_DIR)/vectors.c $(VEC_DIR)/measure_none.c $(LIB_SAN) -lm

$(BUILD)/cortex-m4/tests/vectors/%.o: $(VEC_DIR)/%.c $(VEC_HAVE)
	@mkdir -p $(@D)
	$(ARM_CC) $(VEC_M4_CFLAGS) $(DEPFLAGS) -c $< -o $@
VEC_M4_OBJS := $(BUILD)/cortex-m4/tests/vectors/vectors.o $(BUILD)/cortex-m4/tests/vectors/measure_m4.o
# A stack far above what a plan should need, so that the meter measures
# the plan's real use instead of running off the end of the region.
VEC_M4_STACK := 262144
$(VEC_M4): $(VEC_M4_OBJS) $(PORT_M4_OBJS) $(LIB_M4) $(PORT_M4_LD)
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -o $@ $(VEC_M4_OBJS) $(PORT_M4_OBJS) $(LIB_M4) $(PORT_M4_LDFLAGS) \
	  -Wl,--defsym=__stack_size=$(VEC_M4_STACK)

.PHONY: test-qemu bench-mcu vectors-m4-size

# First checks that the core calls no libm function that may differ between
# glibc and newlib and that no object holds a fused multiply-add, then runs
# both and compares every line but the "info" ones; the QEMU run's wall
# time goes on the last line.
test-qemu: $(VEC_HOST) $(VEC_SAN) $(VEC_M4)
	@mkdir -p $(VEC_OUT)
	@$(VEC_DIR)/check_libcalls.sh arm-none-eabi-nm $(LIB_M4)
	@$(VEC_DIR)/check_libcalls.sh nm $(LIB_HOST)
	@$(VEC_DIR)/check_nofma.sh arm-none-eabi-objdump $(LIB_M4) $(VEC_M4_OBJS)
	@$(VEC_DIR)/check_nofma.sh objdump $(LIB_HOST) $(BUILD)/host/tests/vectors/vectors.o
	@rc=0; $(VEC_HOST) > $(VEC_OUT)/host.txt || rc=$$?; \
	  [ $$rc -eq 0 ] || { echo "test-qemu: host vectors exited $$rc"; exit 1; }
	@t0=$$(date +%s.%N); rc=0; \
	  $(QEMU_M4) $(VEC_M4) < /dev/null > $(VEC_OUT)/m4.txt 2> $(VEC_OUT)/m4.err || rc=$$?; \
	  t1=$$(date +%s.%N); \
	  echo "$$t0 $$t1" | awk '{printf "%.2f\n", $$2 - $$1}' > $(VEC_OUT)/m4.seconds; \
	  cat $(VEC_OUT)/m4.err; \
	  case $$rc in 0) ;; 124) echo "test-qemu: QEMU timed out after $(QEMU_M4_TIMEOUT) s"; exit 1;; \
	    99) echo "test-qemu: the target faulted (see above)"; exit 1;; \
	    *) echo "test-qemu: target vectors exited $$rc"; exit 1;; esac
	@$(VEC_DIR)/compare.sh $(VEC_OUT)/host.txt $(VEC_OUT)/m4.txt
	@rc=0; $(VEC_SAN) > $(VEC_OUT)/san.txt || rc=$$?; \
	  [ $$rc -eq 0 ] || { echo "test-qemu: the sanitized host vectors exited $$rc"; exit 1; }
	@cmp -s $(VEC_OUT)/host.txt $(VEC_OUT)/san.txt || \
	  { echo "test-qemu: the ASan+UBSan -O1 host build prints other lines than the -O2 one:"; \
	    diff $(VEC_OUT)/host.txt $(VEC_OUT)/san.txt | head -n 20; exit 1; }
	@echo "test-qemu: the ASan+UBSan -O1 host build ran clean and printed the same lines"
	@echo "test-qemu: QEMU run $$(cat $(VEC_OUT)/m4.seconds) s wall"

vectors-m4-size: $(VEC_M4)
	@echo "vectors.elf for Cortex-M4F (flash = text + data, static RAM = data + bss):"
	@$(ARM_SIZE) $(VEC_M4) | tail -n 1 | awk '{printf "  flash %d B, static RAM %d B", $$1+$$2, $$2+$$3}'
	@echo " (+ stack region $(VEC_M4_STACK) B; the test program's buffers are sized for the 100 x 100 field)"

# Static stack use per function of the core on the target (GCC's
# -fstack-usage, same flags as $(LIB_M4)): where the measured stack goes.
VEC_SU := $(patsubst lib/src/%.c,$(VEC_OUT)/su/%.su,$(LIB_SRCS))
$(VEC_OUT)/su/%.su: lib/src/%.c
	@mkdir -p $(@D)
	@$(ARM_CC) $(ARM_CFLAGS) $(if $(filter $<,$(LIB_M4_O2)),-O2) $(LIB_FPFLAGS) $(REAL_DEF) -Ilib/include -fstack-usage \
	  -c $< -o $(VEC_OUT)/su/$*.o

bench-mcu: lib-m4-size vectors-m4-size test-qemu $(VEC_SU)
	@$(VEC_DIR)/bench_mcu.sh $(ARM_SIZE) $(LIB_M4) $(VEC_OUT)/m4.txt $(VEC_DIR)/bench_mcu_before.txt
	@echo "largest stack frames of the core on Cortex-M4F (bytes, -fstack-usage):"
	@cat $(VEC_SU) | sort -t$$'\t' -k2 -n -r | head -n 6 | \
	  awk -F'\t' '{ n = split($$1, a, ":"); printf "  %6d  %s (%s)\n", $$2, a[n], a[1] }'

# 40 warm replans on the 100 m field, their lengths (replan_trials.c): run
# at two commits to see what a change to the replan costs in length.
VEC_TRIALS := $(BUILD)/host/replan-trials
$(VEC_TRIALS): $(VEC_DIR)/replan_trials.c $(VEC_DIR)/vectors.c $(VEC_DIR)/measure_none.c $(VEC_HAVE) $(LIB_HOST)
	@mkdir -p $(@D)
	$(CC) $(VEC_HOST_CFLAGS) $(VEC_DEFS) -o $@ $(VEC_DIR)/replan_trials.c $(VEC_DIR)/measure_none.c $(LIB_HOST) -lm
.PHONY: replan-trials
replan-trials: $(VEC_TRIALS)
	@$(VEC_TRIALS) > /dev/null

# Where the instructions of the measured plans go, per function: the
# Cortex-M4F run traced by QEMU (some minutes: every executed block goes
# through a FIFO) and the host vectors under callgrind. By hand, not in
# make bench; docs/profile.md is a copy of its output.
.PHONY: profile-mcu
profile-mcu: $(VEC_M4) $(VEC_HOST)
	@mkdir -p $(VEC_OUT)
	@QEMU_M4_TIMEOUT=1800 $(VEC_DIR)/profile_m4.sh $(VEC_M4) $(VEC_OUT)/profile-m4.md
	@$(VEC_DIR)/profile_host.sh $(VEC_HOST) $(VEC_OUT)/profile-host.md
	@cat $(VEC_OUT)/profile-m4.md $(VEC_OUT)/profile-host.md > $(VEC_OUT)/profile.md
	@echo "profile-mcu: $(VEC_OUT)/profile.md"

TEST_STEPS += test-qemu
BENCH_STEPS += bench-mcu
CROSS_TARGETS += vectors-m4-size
