# mpsfem - top-level build.  `make` builds bin/mpsfem-{pre,solver,post}; `make test` runs the
# test suite (unit tests also under ASan/UBSan); `make study` runs the paper's study and
# `make demo` the same pipeline in about a minute (pipelines/study.mk);
# `make bench` measures speed; `make verify` runs the fluid verification cases.
# GNU Make only.  Dependencies come from Debian 12 (`make deps` installs what is missing).

CC      = gcc
OPT     = -O2
CFLAGS  = -std=c11 $(OPT) -g -Wall -Wextra -Werror -fopenmp
# HDF5 from its pkg-config file (Debian: hdf5-serial.pc); CHOLMOD from the standard include path
# (<suitesparse/cholmod.h>) and -lcholmod: Debian 12's SuiteSparse 5.12 ships no .pc file.
# Recursively expanded, so pkg-config is asked after `deps` has installed it.
PKG_CONFIG ?= pkg-config
HDF5_CFLAGS = $(shell $(PKG_CONFIG) --cflags hdf5)
HDF5_LIBS   = $(shell $(PKG_CONFIG) --libs hdf5)
CPPFLAGS = -Icommon -Isolver -Ipre -Ipost $(HDF5_CFLAGS) -MMD -MP
LDLIBS  = $(HDF5_LIBS:-lhdf5=-lhdf5_hl -lhdf5) -lcholmod -lm
LDFLAGS = -fopenmp
BUILD   = build
# `make Q=` shows the full compiler commands
Q       = @
BIN     = bin
SAN     = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined

COMMON_OBJ = $(patsubst %.c,$(BUILD)/%.o,$(wildcard common/*.c))
PRE_OBJ    = $(patsubst %.c,$(BUILD)/%.o,$(wildcard pre/*.c))
SOLVER_LIB = $(patsubst %.c,$(BUILD)/%.o,$(filter-out solver/solver_main.c,$(wildcard solver/*.c)))
POST_LIB   = $(patsubst %.c,$(BUILD)/%.o,$(filter-out post/post_main.c,$(wildcard post/*.c)))
PRE_LIB    = $(filter-out $(BUILD)/pre/pre_main.o,$(PRE_OBJ))
UNIT_SRC   = $(wildcard tests/unit_*.c)
UNIT_BIN   = $(patsubst tests/%.c,$(BUILD)/tests/%,$(UNIT_SRC))

PROGS = $(BIN)/mpsfem-pre $(BIN)/mpsfem-solver $(BIN)/mpsfem-post

.PHONY: all deps deps-test test unit sanitize demo bench verify docs clean
.DELETE_ON_ERROR:
.SECONDARY: # keep the unit tests' objects (intermediates of build/tests/%), so a second make rebuilds nothing

all: $(PROGS)

# Packages first, compiling after: every object waits for `deps` (order-only).  Sub-makes that
# the top level has already provisioned get NODEPS=1 and skip it.
deps:
	@sh scripts/deps.sh build tools
deps-test:
	@sh scripts/deps.sh build tools test
DEPS_STEP = $(if $(NODEPS),,deps)

$(BUILD)/%.o: %.c | $(DEPS_STEP)
	@mkdir -p $(dir $@)
	@echo "  CC  $<"
	$(Q)$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

$(BIN)/mpsfem-pre: $(PRE_OBJ) $(COMMON_OBJ)
	@mkdir -p $(BIN)
	@echo "  LD  $@"
	$(Q)$(CC) $(LDFLAGS) $^ -o $@ $(LDLIBS)

$(BIN)/mpsfem-solver: $(BUILD)/solver/solver_main.o $(SOLVER_LIB) $(COMMON_OBJ)
	@mkdir -p $(BIN)
	@echo "  LD  $@"
	$(Q)$(CC) $(LDFLAGS) $^ -o $@ $(LDLIBS)

$(BIN)/mpsfem-post: $(BUILD)/post/post_main.o $(POST_LIB) $(COMMON_OBJ)
	@mkdir -p $(BIN)
	@echo "  LD  $@"
	$(Q)$(CC) $(LDFLAGS) $^ -o $@ $(LDLIBS)

# unit tests link against every library object of the suite
$(BUILD)/tests/%: $(BUILD)/tests/%.o $(SOLVER_LIB) $(POST_LIB) $(PRE_LIB) $(COMMON_OBJ)
	@mkdir -p $(dir $@)
	@echo "  LD  $@"
	$(Q)$(CC) $(LDFLAGS) $^ -o $@ $(LDLIBS)

unit: $(UNIT_BIN)

# the unit tests again, built with AddressSanitizer and UBSan into build/san
sanitize: $(DEPS_STEP)
	@$(MAKE) --no-print-directory NODEPS=1 BUILD=build/san OPT="-O1" CFLAGS='-std=c11 -O1 -g -Wall -Wextra -Werror -fopenmp $(SAN)' \
	    LDFLAGS='-fopenmp $(SAN)' unit

# In stages, so that `make -j2 test` installs every package before compiling anything and runs
# one apt-get at most: packages, then programs and unit tests, then the sanitizer build, then
# the suite.
test:
	@sh scripts/deps.sh build tools test
	@$(MAKE) --no-print-directory NODEPS=1 all unit
	@$(MAKE) --no-print-directory NODEPS=1 sanitize
	@sh tests/run.sh

# the study pipeline (pipelines/study.mk) scaled to about a minute on 2 cores: the 2-D tank,
# rigid and with E = 20 MPa walls (beams with membrane tension), at l0 = 0.006 m over three roll
# periods (the ramp's two and the first impact cycle), the large-step scheme, two runs at once
DEMO_CASES ?= tank2d_rigid tank2d_e20
demo: all
	@$(MAKE) --no-print-directory -j2 study STUDY=demo STUDY_CASES="$(DEMO_CASES)" SPACING_2D=0.006 END=4.9 THREADS=1

bench: all
	@sh scripts/bench.sh

# the fluid checks of `make test` plus what is only reported: the paper's scheme on the deep
# tank, the shallow tank; then the coupled static equilibria over a settled window
verify: all
	@sh scripts/verify_fluid.sh; a=$$?; sh scripts/verify_couple.sh; b=$$?; [ $$a -eq 0 ] && [ $$b -eq 0 ]

docs: $(BIN)/mpsfem-pre
	@sh scripts/gen_docs.sh

clean:
	rm -rf build bin

include tests/fuzz/fuzz.mk
include pipelines/study.mk

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
