# host/ - host-side support shared by tools and processes: file loaders
# (maps, scenarios), polygon geometry (polygon.c: no heap, no I/O), SVG and
# JSON output, the simulation clock, key files. Uses libc and the heap freely; the core
# never depends on it.

HOST_SRCS := $(sort $(wildcard host/src/*.c))
HOSTLIB := $(BUILD)/host/libgadpp_host.a
HOSTLIB_SAN := $(BUILD)/san/libgadpp_host.a

$(HOSTLIB): $(patsubst %.c,$(BUILD)/host/%.o,$(HOST_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(HOSTLIB_SAN): $(patsubst %.c,$(BUILD)/san/%.o,$(HOST_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^

# --version's text (see cli.c): the library's version, without the core's headers.
$(BUILD)/host/host/src/cli.o $(BUILD)/san/host/src/cli.o: EXTRA_CFLAGS += -DGADPP_HOST_VERSION='"$(GADPP_VERSION)"'

ALL_TARGETS += $(HOSTLIB)

# Fuzzing (make fuzz): libFuzzer harnesses for every loader, built with clang
# against the host and core sources, run FUZZ_SECONDS each from a corpus of
# the shipped maps, scenarios and test files. Crashes land in build/fuzz/.
FUZZ_SECONDS ?= 60
HOST_FUZZERS := map scenario json pgm
HOST_FUZZ_BINS := $(patsubst %,$(BUILD)/fuzz/fuzz_%,$(HOST_FUZZERS))
HOST_FUZZ_FLAGS := -std=c99 -D_POSIX_C_SOURCE=200809L -O1 -g -fsanitize=fuzzer,address,undefined \
                   -fno-sanitize-recover=undefined $(REAL_DEF) -Ilib/include -I$(CONFIG_HOST) -Ihost/include -Imsgs/include \
                   -DGADPP_FUZZ_MAPDIR='"$(CURDIR)/tests/data/maps"' -DGADPP_HOST_VERSION='"$(GADPP_VERSION)"'

# The loaders need no LCM (the wire contract lives in msgs/).
HOST_FUZZ_SRCS := $(HOST_SRCS)
$(BUILD)/fuzz/fuzz_%: host/fuzz/fuzz_%.c $(HOST_FUZZ_SRCS) $(LIB_SRCS)
	@mkdir -p $(@D)
	clang $(HOST_FUZZ_FLAGS) -o $@ $< $(HOST_FUZZ_SRCS) $(LIB_SRCS) -lm

# Seeds: map files get the format byte the harness expects in front.
.PHONY: fuzz-host
fuzz-host: $(HOST_FUZZ_BINS)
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
	for z in $(HOST_FUZZERS); do \
	  echo "fuzz-host: $$z for $(FUZZ_SECONDS) s"; \
	  (cd $(BUILD)/fuzz && ./fuzz_$$z -max_total_time=$(FUZZ_SECONDS) -max_len=65536 -timeout=10 \
	      -artifact_prefix=crash_$$z- corpus/$$z 2>&1 | tail -n 3); \
	done

FUZZ_STEPS += fuzz-host
