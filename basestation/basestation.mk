# basestation/ - the base-station process: alerts -> world model -> GADPP
# replanning -> paths over LCM. Its modules form one library (release and
# sanitized) so the unit tests exercise exactly what the process runs.

BS_SRCS := $(filter-out basestation/main.c,$(sort $(wildcard basestation/*.c)))
BS_LIB := $(BUILD)/host/libgadpp_bs.a
BS_LIB_SAN := $(BUILD)/san/libgadpp_bs.a
BS_BIN := $(BIN)/gadpp-basestation
BS_OBJS := $(patsubst %.c,$(BUILD)/host/%.o,$(BS_SRCS))
BS_OBJS_SAN := $(patsubst %.c,$(BUILD)/san/%.o,$(BS_SRCS))

# The modules include the generated LCM headers.
$(BS_OBJS) $(BS_OBJS_SAN) $(BUILD)/host/basestation/main.o: | $(MSGS_STAMP)

$(BS_LIB): $(BS_OBJS)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(BS_LIB_SAN): $(BS_OBJS_SAN)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^

$(BS_BIN): $(BUILD)/host/basestation/main.o $(BS_LIB) $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lccd -lm

ALL_TARGETS += $(BS_BIN)
TEST_LIBS += $(BS_LIB_SAN)

.PHONY: test-basestation-lcm bench-basestation
test-basestation-lcm: $(BS_BIN) $(BIN)/gadpp-alert-script $(BIN)/gadpp-path-check
	@timeout 90 tests/sim/basestation_lcm.sh

bench-basestation: $(BS_BIN) $(BIN)/gadpp-alert-script $(BIN)/gadpp-path-check
	@timeout 100 tests/sim/basestation_bench.sh

TEST_STEPS += test-basestation-lcm
BENCH_STEPS += bench-basestation

# The planner on the emulated Cortex-M4F (basestation/m4/bs_m4_main.c): the
# core and the serial link's codec (bs_link.c, the same file the host side
# links), nothing else of the base station. make sim BS=m4 runs it under
# QEMU mps2-an386 with -icount shift=0 and gadpp-basestation --m4-planner
# talks to its UART0 (tools/sim/gadpp-sim --bs m4).
BS_M4_ELF := $(BUILD)/cortex-m4/gadpp-bs-m4.elf
BS_M4_OBJS := $(BUILD)/cortex-m4/basestation/m4/bs_m4_main.o $(BUILD)/cortex-m4/basestation/bs_link.o
$(BUILD)/cortex-m4/basestation/%.o: basestation/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CFLAGS) $(REAL_DEF) -Ilib/include -I$(PORT_M4_DIR) $(DEPFLAGS) -c $< -o $@
$(BS_M4_ELF): $(BS_M4_OBJS) $(PORT_M4_OBJS) $(LIB_M4) $(PORT_M4_LD)
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_ARCH) -o $@ $(BS_M4_OBJS) $(PORT_M4_OBJS) $(LIB_M4) $(PORT_M4_LDFLAGS) \
	  -Wl,--defsym=__stack_size=65536

.PHONY: bs-m4-size test-bs-m4
bs-m4-size: $(BS_M4_ELF)
	@echo "gadpp-bs-m4.elf for Cortex-M4F (flash = text + data, static RAM = data + bss):"
	@$(ARM_SIZE) $(BS_M4_ELF) | tail -n 1 | \
	  awk '{printf "  whole image: flash %d B, static RAM %d B (+ 65536 B stack; sized for the 540 x 540 sim fields)\n", $$1+$$2, $$2+$$3}'
CROSS_TARGETS += bs-m4-size

# The M4F planner against the host's on a fixed request set, and the link's
# failures (tests/bs_m4/bs_m4_compare.c, run by tests/sim/bs_m4.sh).
BS_M4_COMPARE := $(BUILD)/tests/bs_m4_compare
$(BUILD)/host/tests/bs_m4/bs_m4_compare.o: | $(MSGS_STAMP)
$(BS_M4_COMPARE): $(BUILD)/host/tests/bs_m4/bs_m4_compare.o $(BS_LIB) $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lccd -lm
# make test-bs-m4 (tests/sim/bs_m4.sh) is in tools/sim/sim.mk, beside the
# other whole-system runs whose binaries it needs.
