# pkg/ - installing the core for users: make install / uninstall, the
# shared library, pkg-config and CMake package files, and test-install,
# which builds a user's program against a temporary install and runs it.
#
#   make install PREFIX=/usr/local DESTDIR=   (both optional)
#   make uninstall PREFIX=... DESTDIR=...     (removes exactly what install wrote)
#
# What is installed: the core's public headers and the generated
# gadpp/config.h (include/gadpp/), libgadpp.a and libgadpp.so.MAJOR.MINOR.PATCH
# (SONAME libgadpp.so.MAJOR) with gadpp.pc and the CMake package
# (lib/cmake/gadpp/), the Cortex-M4F archive with its own config.h
# (lib/gadpp/cortex-m4/) and gadpp-cortex-m4.pc, the command-line tools
# (bin/) and their man pages (share/man/man1/, from --help by help2man),
# LICENSE (share/doc/gadpp/).
# The host support library (host/) stays inside the tree: it depends on
# LCM and its API is the tools', not a user's.

PREFIX ?= /usr/local
DESTDIR ?=
LIBREL ?= lib
INSTALL ?= install

GADPP_MAJOR := $(word 1,$(subst ., ,$(GADPP_VERSION)))
GADPP_MINOR := $(word 2,$(subst ., ,$(GADPP_VERSION)))
LIB_SO_NAME := libgadpp.so.$(GADPP_MAJOR)
LIB_SO := $(BUILD)/pic/libgadpp.so.$(GADPP_VERSION)

# The shared library's objects: the same sources and flags as $(LIB_HOST),
# position-independent.
$(BUILD)/pic/lib/%.o: lib/%.c
	@mkdir -p $(@D)
	$(CC) $(CORE_WARN) $(OPT) -fPIC $(LIB_FPFLAGS) $(REAL_DEF) -Ilib/include -I$(CONFIG_HOST) $(DEPFLAGS) -c $< -o $@
$(LIB_SO): $(patsubst %.c,$(BUILD)/pic/%.o,$(LIB_SRCS))
	@mkdir -p $(@D)
	$(CC) -shared -Wl,-soname,$(LIB_SO_NAME) -Wl,--no-undefined -o $@ $^ -lm

ALL_TARGETS += $(LIB_SO)

# The tools a user runs (the test actors of tests/ and tools/soak stay in
# build/bin).
INSTALL_TOOLS := gadpp-plan gadpp-mapconv gadpp-render gadpp-bench-plan gadpp-keygen \
                 gadpp-bs-replay gadpp-robot-replay gadpp-basestation gadpp-node gadpp-field \
                 gadpp-fw-uartdump gadpp-fw-keypage gadpp-robot gadpp-simview gadpp-simmon \
                 gadpp-viewer

# Man pages from each tool's --help (help2man): the help text is the one
# source, so the page cannot drift from the program. The first line of
# every --help is "PROG - summary", which becomes the page's NAME line.
MAN_DIR := $(BUILD)/man
MAN_PAGES := $(patsubst %,$(MAN_DIR)/%.1,$(INSTALL_TOOLS))
$(MAN_DIR)/%.1: $(BIN)/%
	@mkdir -p $(@D)
	@desc=$$($< --help 2>/dev/null | sed -n '1s/^[^ ]* - //p'); \
	help2man --no-info --no-discard-stderr --version-string=$(GADPP_VERSION) \
	  --name="$${desc:-a GADPP process}" --output=$@ $< || { rm -f $@; exit 1; }
ALL_TARGETS += $(MAN_PAGES)

PKG_GEN := $(BUILD)/pkg
PKG_EMPTY :=
PKG_SPACE := $(PKG_EMPTY) $(PKG_EMPTY)
# From <prefix>/$(LIBREL)/cmake/gadpp back up to <prefix>: ../../..
PKG_TOPREL := $(subst $(PKG_SPACE),/,$(patsubst %,..,$(subst /, ,$(LIBREL)/cmake/gadpp)))
M4_CTRL := $(or $(PLAN_MAX_CTRL),256)
HOST_CTRL := $(or $(PLAN_MAX_CTRL),2048)
PKG_SUBST = sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@LIBDIR@|$${prefix}/$(LIBREL)|g' \
  -e 's|@LIBREL@|$(LIBREL)|g' -e 's|@TOPREL@|$(PKG_TOPREL)|g' \
  -e 's|@VERSION@|$(GADPP_VERSION)|g' -e 's|@MAJOR@|$(GADPP_MAJOR)|g' -e 's|@MINOR@|$(GADPP_MINOR)|g' \
  -e 's|@REAL@|$(REAL)|g' -e 's|@HOST_CTRL@|$(HOST_CTRL)|g' -e 's|@M4_CTRL@|$(M4_CTRL)|g' \
  -e 's|@ARM_ARCH@|$(ARM_ARCH)|g' -e 's|@SIZEOF_VOID_P@|8|g'
PKG_FILES := $(PKG_GEN)/gadpp.pc $(PKG_GEN)/gadpp-cortex-m4.pc $(PKG_GEN)/gadppConfig.cmake \
             $(PKG_GEN)/gadppConfigVersion.cmake
# Rewritten on every run: PREFIX and the configuration are make variables.
.PHONY: pkg-files
$(PKG_FILES): pkg-files
pkg-files:
	@mkdir -p $(PKG_GEN)
	@for f in gadpp.pc gadpp-cortex-m4.pc gadppConfig.cmake gadppConfigVersion.cmake; do \
	  $(PKG_SUBST) pkg/$$f.in > $(PKG_GEN)/$$f.tmp && \
	  { cmp -s $(PKG_GEN)/$$f.tmp $(PKG_GEN)/$$f && rm -f $(PKG_GEN)/$$f.tmp || mv $(PKG_GEN)/$$f.tmp $(PKG_GEN)/$$f; }; done

I_PREFIX = $(DESTDIR)$(PREFIX)
I_INC = $(I_PREFIX)/include/gadpp
I_LIB = $(I_PREFIX)/$(LIBREL)
I_M4 = $(I_LIB)/gadpp/cortex-m4
I_MAN = $(I_PREFIX)/share/man/man1
PUBLIC_HEADERS := $(sort $(wildcard lib/include/gadpp/*.h))

.PHONY: install install-lib install-tools uninstall
install: install-lib install-tools
install-lib: $(LIB_HOST) $(LIB_SO) $(LIB_M4) $(PKG_FILES)
	$(INSTALL) -d $(I_INC) $(I_LIB)/pkgconfig $(I_LIB)/cmake/gadpp $(I_M4)/include/gadpp $(I_PREFIX)/share/doc/gadpp
	$(INSTALL) -m 644 $(PUBLIC_HEADERS) $(CONFIG_HOST)/gadpp/config.h $(I_INC)/
	$(INSTALL) -m 644 $(LIB_HOST) $(I_LIB)/libgadpp.a
	$(INSTALL) -m 755 $(LIB_SO) $(I_LIB)/
	ln -sf libgadpp.so.$(GADPP_VERSION) $(I_LIB)/$(LIB_SO_NAME)
	ln -sf $(LIB_SO_NAME) $(I_LIB)/libgadpp.so
	$(INSTALL) -m 644 $(LIB_M4) $(I_M4)/libgadpp.a
	$(INSTALL) -m 644 $(CONFIG_M4)/gadpp/config.h $(I_M4)/include/gadpp/config.h
	$(INSTALL) -m 644 $(PKG_GEN)/gadpp.pc $(PKG_GEN)/gadpp-cortex-m4.pc $(I_LIB)/pkgconfig/
	$(INSTALL) -m 644 $(PKG_GEN)/gadppConfig.cmake $(PKG_GEN)/gadppConfigVersion.cmake $(I_LIB)/cmake/gadpp/
	$(INSTALL) -m 644 LICENSE $(I_PREFIX)/share/doc/gadpp/LICENSE
install-tools: $(addprefix $(BIN)/,$(INSTALL_TOOLS)) $(MAN_PAGES)
	$(INSTALL) -d $(I_PREFIX)/bin $(I_MAN)
	$(INSTALL) -m 755 $(addprefix $(BIN)/,$(INSTALL_TOOLS)) $(I_PREFIX)/bin/
	$(INSTALL) -m 644 $(MAN_PAGES) $(I_MAN)/

uninstall:
	rm -f $(addprefix $(I_INC)/,$(notdir $(PUBLIC_HEADERS)) config.h)
	rm -f $(I_LIB)/libgadpp.a $(I_LIB)/libgadpp.so.$(GADPP_VERSION) $(I_LIB)/$(LIB_SO_NAME) $(I_LIB)/libgadpp.so
	rm -f $(I_M4)/libgadpp.a $(I_M4)/include/gadpp/config.h
	rm -f $(I_LIB)/pkgconfig/gadpp.pc $(I_LIB)/pkgconfig/gadpp-cortex-m4.pc
	rm -f $(I_LIB)/cmake/gadpp/gadppConfig.cmake $(I_LIB)/cmake/gadpp/gadppConfigVersion.cmake
	rm -f $(I_PREFIX)/share/doc/gadpp/LICENSE
	rm -f $(addprefix $(I_PREFIX)/bin/,$(INSTALL_TOOLS)) $(addprefix $(I_MAN)/,$(addsuffix .1,$(INSTALL_TOOLS)))
	@# Only the directories that are GADPP's own; bin/, pkgconfig/, man1/ are shared.
	-rmdir $(I_INC) $(I_M4)/include/gadpp $(I_M4)/include $(I_M4) $(I_LIB)/gadpp $(I_LIB)/cmake/gadpp \
	  $(I_PREFIX)/share/doc/gadpp 2>/dev/null

# make test-install: install into a temporary DESTDIR, build pkg/example
# through pkg-config and through find_package(gadpp), run both, check the
# M4 archive links for the target, that a mismatched config fails to link,
# and that uninstall leaves nothing behind.
.PHONY: test-install
test-install: $(LIB_HOST) $(LIB_SO) $(LIB_M4) $(addprefix $(BIN)/,$(INSTALL_TOOLS)) $(MAN_PAGES)
	@pkg/test_install.sh "$(MAKE)" $(BUILD)/test-install

TEST_STEPS += test-install

# make test-cli: every binary in build/bin follows gadpp_host/cli.h's rules
# (--help and --version exit 0, an unknown option exits 2 and is named) and
# every installed tool has a man page.
.PHONY: test-cli
test-cli: build-all
	@pkg/test_cli.sh $(BIN) $(MAN_DIR) $(GADPP_VERSION) "$(INSTALL_TOOLS)"

TEST_STEPS += test-cli
