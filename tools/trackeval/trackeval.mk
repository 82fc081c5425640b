# tools/trackeval - gadpp-trackeval RUN_DIR: the robot's own lidar tracks of
# a logged run against the world's truth (coverage, errors, false tracks,
# fragmentation), on the viewer's log reader.
TRACKEVAL := $(BIN)/gadpp-trackeval
$(BUILD)/host/tools/trackeval/trackeval.o: EXTRA_CFLAGS = -Itools/viewer
$(BUILD)/host/tools/trackeval/trackeval.o: | $(MSGS_STAMP)
# The viewer's library by name: tools/viewer/viewer.mk, which defines
# VW_LIB, is read after this fragment (tools.mk includes them sorted).
$(TRACKEVAL): $(BUILD)/host/tools/trackeval/trackeval.o $(BUILD)/host/libgadpp_viewer.a $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm
ALL_TARGETS += $(TRACKEVAL)
