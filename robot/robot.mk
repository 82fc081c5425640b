# robot/ - the robot and world process on Box2D: a C++ world module, a C
# controller, C path-acceptance rules and the LCM-free run logic (sim.c) in
# one library (release and sanitized, so the unit tests exercise exactly what
# the process runs), and a thin main.

ROBOT_C_SRCS := $(filter-out robot/main.c,$(sort $(wildcard robot/*.c)))
ROBOT_CXX_SRCS := $(sort $(wildcard robot/*.cpp))
ROBOT_OBJS := $(patsubst %.c,$(BUILD)/host/%.o,$(ROBOT_C_SRCS)) \
              $(patsubst %.cpp,$(BUILD)/host/%.o,$(ROBOT_CXX_SRCS))
ROBOT_OBJS_SAN := $(patsubst %.c,$(BUILD)/san/%.o,$(ROBOT_C_SRCS)) \
                  $(patsubst %.cpp,$(BUILD)/san/%.o,$(ROBOT_CXX_SRCS))
ROBOT_LIB := $(BUILD)/host/libgadpp_robot.a
ROBOT_LIB_SAN := $(BUILD)/san/libgadpp_robot.a
ROBOT_BIN := $(BIN)/gadpp-robot

# path_accept.h and sim.h include the generated LCM headers.
$(ROBOT_OBJS) $(ROBOT_OBJS_SAN) $(BUILD)/host/robot/main.o: | $(MSGS_STAMP)

$(ROBOT_LIB): $(ROBOT_OBJS)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(ROBOT_LIB_SAN): $(ROBOT_OBJS_SAN)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^

# Linked by g++: the world is C++ (Box2D).
$(ROBOT_BIN): $(BUILD)/host/robot/main.o $(ROBOT_LIB) $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CXX) -o $@ $^ -lbox2d $(LCM_LIBS) -lm

ALL_TARGETS += $(ROBOT_BIN)
TEST_LIBS += $(ROBOT_LIB_SAN)

.PHONY: test-robot-lcm
test-robot-lcm: $(ROBOT_BIN) $(BIN)/gadpp-path-send
	@timeout 90 tests/sim/robot_lcm.sh

TEST_STEPS += test-robot-lcm

# The world's speed: each paper scenario driven on a straight path (no base
# station, so the robot holds where an obstacle blocks the line), stepped as
# fast as it goes, in-process LCM (memq://: no network needed).
.PHONY: bench-robot
bench-robot: $(ROBOT_BIN)
	@mkdir -p $(BUILD)/bench
	@for s in paper-50 paper-100 paper-100-static; do \
	  timeout 60 $(ROBOT_BIN) --scenario maps/scenarios/$$s.scn --straight --free-run \
	    --lcm-url memq:// --quiet --summary $(BUILD)/bench/robot-$$s.json 2>/dev/null; \
	  printf 'robot world %-18s' $$s; \
	  grep -E '"(steps|steps_per_wall_s|collisions|status)"' $(BUILD)/bench/robot-$$s.json | \
	    sed 's/[",]//g' | awk '{printf "  %s %s", $$1, $$2} END {print ""}'; \
	done

BENCH_STEPS += bench-robot
