# host/ - host-side support shared by tools and processes: file loaders
# (maps, scenarios), SVG and JSON output, the simulation clock. Uses libc
# and the heap freely; the core never depends on it.

HOST_SRCS := $(sort $(wildcard host/src/*.c))
HOSTLIB := $(BUILD)/host/libgadpp_host.a
HOSTLIB_SAN := $(BUILD)/san/libgadpp_host.a

$(HOSTLIB): $(patsubst %.c,$(BUILD)/host/%.o,$(HOST_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(HOSTLIB_SAN): $(patsubst %.c,$(BUILD)/san/%.o,$(HOST_SRCS))
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^

ALL_TARGETS += $(HOSTLIB)
