# tools/ - command-line tools, one folder each with its own fragment
# (tools/<name>/<name>.mk), built to build/bin/.
include $(sort $(wildcard tools/*/*.mk))
