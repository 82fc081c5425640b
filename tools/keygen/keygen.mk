# tools/keygen - gadpp-keygen: a deployment's master key and the role key files
# derived from it (--robot, --node, --deploy SCENARIO DIR).

KEYGEN_BIN := $(BIN)/gadpp-keygen

$(KEYGEN_BIN): $(BUILD)/host/tools/keygen/keygen.o $(HOSTLIB) $(LIB_HOST)
	@mkdir -p $(@D)
	$(CC) -o $@ $^ -lm

ALL_TARGETS += $(KEYGEN_BIN)
