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
