# tools/render - gadpp-render (map, scenario and run drawings as SVG) and
# `make maps-svg`, which draws every map and scenario in maps/ into
# build/maps/*.svg.

RENDER := $(BIN)/gadpp-render
RENDER_OBJS := $(BUILD)/host/tools/render/render.o

$(RENDER): $(RENDER_OBJS) $(HOSTLIB) $(LIB_HOST)
	@mkdir -p $(@D)
	$(CC) -o $@ $(RENDER_OBJS) $(HOSTLIB) $(LIB_HOST) -lm

ALL_TARGETS += $(RENDER)

MAPS_SVG_SRCS := $(sort $(wildcard maps/*.map maps/movingai/*.map maps/scenarios/*.map maps/scenarios/*.scn))
MAPS_SVGS := $(patsubst %,$(BUILD)/maps/%.svg,$(basename $(notdir $(MAPS_SVG_SRCS))))

$(BUILD)/maps/%.svg: maps/%.map $(RENDER)
	@mkdir -p $(@D); $(RENDER) --map $< -o $@
$(BUILD)/maps/%.svg: maps/movingai/%.map $(RENDER)
	@mkdir -p $(@D); $(RENDER) --map $< -o $@
$(BUILD)/maps/%.svg: maps/scenarios/%.map $(RENDER)
	@mkdir -p $(@D); $(RENDER) --map $< -o $@
# Scenarios are drawn at t = 10 s, when most scripted obstacles are moving.
$(BUILD)/maps/%.svg: maps/scenarios/%.scn $(RENDER)
	@mkdir -p $(@D); $(RENDER) --map $< --t 10 -o $@

.PHONY: maps-svg
maps-svg: $(MAPS_SVGS)
	@echo "maps-svg: $(words $(MAPS_SVGS)) drawings in $(BUILD)/maps/"

# End-to-end checks of gadpp-render and gadpp-mapconv (run by `make test`).
.PHONY: test-host-tools
test-host-tools: $(RENDER) $(BIN)/gadpp-mapconv
	@./tests/tools/test_tools.sh $(BIN)

TEST_STEPS += test-host-tools
