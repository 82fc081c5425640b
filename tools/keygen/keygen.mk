# tools/keygen - gadpp-keygen OUT: a new per-deployment message key file.

KEYGEN_BIN := $(BIN)/gadpp-keygen

$(KEYGEN_BIN): $(BUILD)/host/tools/keygen/keygen.o $(HOSTLIB) $(LIB_HOST)
	@mkdir -p $(@D)
	$(CC) -o $@ $^

ALL_TARGETS += $(KEYGEN_BIN)
