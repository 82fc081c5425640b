# tools/viewer - gadpp-viewer RUN_DIR: a run's LCM log replayed as one
# self-contained HTML page (run.html beside the log). The log reading and
# the data model (viewlog.c) and the page writer (viewpage.c) are one
# library, built release and sanitized so test_viewer checks what the tool
# runs; page.html, the page's template, is compiled in (turned into C
# string arrays), so the binary needs no file beside it.
#
#   make test-viewer    the page from a short real run, in headless Chromium

VW_SRCS := tools/viewer/viewlog.c tools/viewer/viewpage.c
VW_PAGE_C := $(BUILD)/gen-viewer/viewer_page.c
VW_LIB := $(BUILD)/host/libgadpp_viewer.a
VW_LIB_SAN := $(BUILD)/san/libgadpp_viewer.a
VW_OBJS := $(patsubst %.c,$(BUILD)/host/%.o,$(VW_SRCS)) $(BUILD)/host/gen-viewer/viewer_page.o
VW_OBJS_SAN := $(patsubst %.c,$(BUILD)/san/%.o,$(VW_SRCS)) $(BUILD)/san/gen-viewer/viewer_page.o
VIEWER := $(BIN)/gadpp-viewer

# Lines before the marker are vw_page_head, lines after it vw_page_tail;
# each becomes one C string ('\', '"' and '?' escaped: no trigraphs).
$(VW_PAGE_C): tools/viewer/page.html tools/viewer/viewer.mk
	@mkdir -p $(@D)
	@awk 'BEGIN { print "/* Generated from tools/viewer/page.html by tools/viewer/viewer.mk. */"; \
	              print "#include <stddef.h>"; \
	              print "extern const char *const vw_page_head[];"; \
	              print "extern const char *const vw_page_tail[];"; \
	              print "const char *const vw_page_head[] = {"; seen = 0 } \
	      /^\/\/GADPP_RUN_DATA$$/ { print "NULL};"; print "const char *const vw_page_tail[] = {"; seen = 1; next } \
	      { gsub(/\\/, "\\\\"); gsub(/"/, "\\\""); gsub(/\?/, "\\?"); print "\"" $$0 "\"," } \
	      END { print "NULL};"; if (!seen) { print "page.html has no //GADPP_RUN_DATA line" > "/dev/stderr"; exit 1 } }' \
	    $< > $@.tmp && mv $@.tmp $@
$(BUILD)/host/gen-viewer/viewer_page.o: $(VW_PAGE_C)
	@mkdir -p $(@D)
	$(CC) $(HOST_WARN) $(OPT) -c $< -o $@
$(BUILD)/san/gen-viewer/viewer_page.o: $(VW_PAGE_C)
	@mkdir -p $(@D)
	$(CC) $(HOST_WARN) -O1 -g $(SAN) -c $< -o $@

$(VW_OBJS) $(VW_OBJS_SAN) $(BUILD)/host/tools/viewer/viewer.o: | $(MSGS_STAMP)

$(VW_LIB): $(VW_OBJS)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^
$(VW_LIB_SAN): $(VW_OBJS_SAN)
	@mkdir -p $(@D); rm -f $@; ar rcs $@ $^

$(VIEWER): $(BUILD)/host/tools/viewer/viewer.o $(VW_LIB) $(HOSTLIB) $(LIB_HOST) $(MSGS_LIB)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ $(LCM_LIBS) -lm

ALL_TARGETS += $(VIEWER)
TEST_LIBS += $(VW_LIB_SAN)
$(BUILD)/san/tests/unit/test_viewer.o: INCLUDES += -Itools/viewer

# The page in a real browser: a short run through gadpp-sim (under the
# machine's simulation lock when it has one), the page checked in headless
# Chromium against the log (tools/viewer/test_viewer.sh).
.PHONY: test-viewer
test-viewer: $(VIEWER) $(SIM_DEPS) $(GADPP_JAR)
	@timeout 300 tools/viewer/test_viewer.sh

TEST_STEPS += test-viewer
