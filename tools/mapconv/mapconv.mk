# tools/mapconv - gadpp-mapconv: MovingAI or CTU .tri maps to the native format.

MAPCONV := $(BIN)/gadpp-mapconv
MAPCONV_OBJS := $(BUILD)/host/tools/mapconv/mapconv.o

$(MAPCONV): $(MAPCONV_OBJS) $(HOSTLIB) $(LIB_HOST)
	@mkdir -p $(@D)
	$(CC) -o $@ $(MAPCONV_OBJS) $(HOSTLIB) $(LIB_HOST) -lm

ALL_TARGETS += $(MAPCONV)
