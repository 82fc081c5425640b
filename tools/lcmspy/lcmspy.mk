# tools/lcmspy - the message types for Java, so that LCM's own lcm-spy can
# show GADPP traffic: lcm-gen --java from msgs/gadpp.lcm, compiled against
# Debian's lcm.jar (liblcm-java) into build/java/gadpp-lcm.jar, with
# LogDecode (every event of a log decoded the way lcm-spy finds its types,
# headless). tools/lcmspy/gadpp-lcm-spy replays a run's log to lcm-spy in
# a private network namespace (tools/lcmspy/README.md).

JAVA_DIR := $(BUILD)/java
GADPP_JAR := $(JAVA_DIR)/gadpp-lcm.jar
LCM_JAR := /usr/share/java/lcm.jar
LCM_JAVA_CP := $(LCM_JAR):/usr/share/java/jchart2d.jar:$(CURDIR)/$(GADPP_JAR)

$(GADPP_JAR): $(MSGS_LCM) tools/lcmspy/LogDecode.java
	@rm -rf $(JAVA_DIR)/src $(JAVA_DIR)/classes; mkdir -p $(JAVA_DIR)/src $(JAVA_DIR)/classes
	lcm-gen -j --jpath $(JAVA_DIR)/src $(MSGS_LCM)
	javac -nowarn -encoding UTF-8 -cp $(LCM_JAR) -d $(JAVA_DIR)/classes \
	    $$(find $(JAVA_DIR)/src -name '*.java' | sort) tools/lcmspy/LogDecode.java
	jar cf $@.tmp -C $(JAVA_DIR)/classes . && mv $@.tmp $@

ALL_TARGETS += $(GADPP_JAR)
