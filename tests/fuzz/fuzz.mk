# tests/fuzz/fuzz.mk - libFuzzer harnesses for the readers of untrusted input, included by the
# top-level Makefile.  Built with clang (not the project's gcc) and
# -fsanitize=fuzzer,address,undefined into $(BUILD)/fuzz; the library sources they call are
# compiled again there, with the same instrumentation, without OpenMP (the readers use none).
#
#   make fuzz-build    build $(BUILD)/fuzz/fuzz_{spec,mtable,model,ckpt,h5bytes}
#   make fuzz-smoke    replay tests/fuzz/corpus + tests/fuzz/regress, then a fixed budget
#                      (FUZZ_SMOKE_SECONDS per harness, fixed seed; fuzz_h5bytes replays only);
#                      what tests/test_fuzz.sh runs
#   make fuzz          a longer run: FUZZ_SECONDS per harness (default 300), the corpus grows in
#                      $(BUILD)/fuzz/corpus-<target>, crashes land in $(BUILD)/fuzz/crashes/<target>/
#   make fuzz FUZZ_TARGETS=model FUZZ_SECONDS=60     one harness
#   make fuzz-seeds    regenerate the generated seed corpora (model, ckpt: --make-seeds; h5bytes:
#                      tests/fuzz/make_h5_seeds.sh from bin/) and fuzz_model's hand-made
#                      regression inputs (--make-regress)
#
# Needs the Debian packages clang (clang-14) and libclang-rt-14-dev (libFuzzer and the
# sanitizer runtimes).  Without them `make` is unaffected; these targets fail with a message.

FUZZ_CC      ?= clang
FUZZ_DIR      = $(BUILD)/fuzz
FUZZ_TARGETS ?= spec mtable model ckpt h5bytes
FUZZ_SECONDS ?= 300
FUZZ_SMOKE_SECONDS ?= 12
# fuzz_h5bytes only replays its inputs in the smoke run: its byte mutants also reach crashes
# inside libhdf5 1.10 itself (tests/fuzz/known-libhdf5/), which no change of ours can fix
FUZZ_SMOKE_TARGETS ?= spec mtable model ckpt
FUZZ_REPLAY_TARGETS ?= h5bytes
FUZZ_SAN      = -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FUZZ_CFLAGS   = -std=c11 -O1 -g -Wall -Wextra -Werror -Wno-unknown-pragmas $(FUZZ_SAN) -fsanitize=fuzzer-no-link
FUZZ_CPPFLAGS = -Icommon -Isolver -Itests/fuzz $(HDF5_CFLAGS)
FUZZ_LDLIBS   = $(HDF5_LIBS:-lhdf5=-lhdf5_hl -lhdf5) -lm

# what each harness links (the smallest set of library sources that resolves)
FUZZ_LIB_spec    = common/spec.c common/case.c common/err.c tests/fuzz/fuzzlib.c
FUZZ_LIB_mtable  = common/mtable.c common/err.c tests/fuzz/fuzzlib.c
# fuzz_model links model.c built with FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION (no seal or hash
# checks: the harness writes its files through the raw HDF5 API; model.c says what is skipped)
FUZZ_LIB_model   = common/h5.c common/spec.c common/mtable.c common/err.c tests/fuzz/fuzzlib.c
FUZZ_EXTRA_model = $(FUZZ_DIR)/obj-unsafe/common/model.o
# fuzz_ckpt.c includes solver/ckpt.c (for its record hash); ckpt_restore needs the rest
FUZZ_LIB_ckpt    = common/h5.c common/spec.c common/err.c common/runio.c common/case.c common/model.c \
                   common/mtable.c solver/mps.c solver/nbr.c solver/ppe.c solver/motion.c tests/fuzz/fuzzlib.c
FUZZ_LIB_h5bytes = solver/ckpt.c common/model.c common/h5.c common/spec.c common/err.c common/runio.c common/case.c \
                   common/mtable.c solver/mps.c solver/nbr.c solver/ppe.c solver/motion.c tests/fuzz/fuzzlib.c

fuzz_objs = $(patsubst %.c,$(FUZZ_DIR)/obj/%.o,$(FUZZ_LIB_$(1)))
FUZZ_BINS = $(patsubst %,$(FUZZ_DIR)/fuzz_%,$(FUZZ_TARGETS))

.PHONY: fuzz-build fuzz-smoke fuzz fuzz-seeds fuzz-check-clang

fuzz-check-clang:
	@command -v $(FUZZ_CC) >/dev/null 2>&1 || { \
	    echo "fuzz: $(FUZZ_CC) not found: install the Debian packages clang and libclang-rt-14-dev" >&2; exit 2; }
	@echo 'int LLVMFuzzerTestOneInput(const char *d, unsigned long n) { (void)d; (void)n; return 0; }' | \
	    $(FUZZ_CC) -x c - -fsanitize=fuzzer,address,undefined -o /dev/null 2>/dev/null || { \
	    echo "fuzz: $(FUZZ_CC) cannot link -fsanitize=fuzzer,address,undefined: install the Debian package libclang-rt-14-dev" >&2; exit 2; }

fuzz-build: fuzz-check-clang
	@$(MAKE) --no-print-directory $(FUZZ_BINS)

$(FUZZ_DIR)/obj/%.o: %.c
	@mkdir -p $(dir $@)
	@echo "  FUZZCC  $<"
	$(Q)$(FUZZ_CC) $(FUZZ_CPPFLAGS) $(FUZZ_CFLAGS) -MMD -MP -c $< -o $@

$(FUZZ_DIR)/obj-unsafe/%.o: %.c
	@mkdir -p $(dir $@)
	@echo "  FUZZCC  $< (FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)"
	$(Q)$(FUZZ_CC) $(FUZZ_CPPFLAGS) $(FUZZ_CFLAGS) -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION -MMD -MP -c $< -o $@

.SECONDEXPANSION:
$(FUZZ_DIR)/fuzz_%: $(FUZZ_DIR)/obj/tests/fuzz/fuzz_%.o $$(call fuzz_objs,$$*) $$(FUZZ_EXTRA_$$*)
	@echo "  FUZZLD  $@"
	$(Q)$(FUZZ_CC) $(FUZZ_SAN) -fsanitize=fuzzer $^ -o $@ $(FUZZ_LDLIBS)

fuzz-smoke: fuzz-build
	@FUZZ_DIR=$(FUZZ_DIR) sh tests/fuzz/run.sh smoke $(FUZZ_SMOKE_SECONDS) $(FUZZ_SMOKE_TARGETS) && \
	    FUZZ_DIR=$(FUZZ_DIR) sh tests/fuzz/run.sh replay 0 $(FUZZ_REPLAY_TARGETS)

fuzz: fuzz-build
	@FUZZ_DIR=$(FUZZ_DIR) sh tests/fuzz/run.sh long $(FUZZ_SECONDS) $(FUZZ_TARGETS)

fuzz-seeds: fuzz-build $(PROGS)
	@for t in model ckpt; do \
	    rm -rf tests/fuzz/corpus/$$t && mkdir -p tests/fuzz/corpus/$$t && \
	    $(FUZZ_DIR)/fuzz_$$t --make-seeds tests/fuzz/corpus/$$t || exit 1; done
	@$(FUZZ_DIR)/fuzz_model --make-regress tests/fuzz/regress/model
	@rm -rf tests/fuzz/corpus/h5bytes && sh tests/fuzz/make_h5_seeds.sh tests/fuzz/corpus/h5bytes

-include $(shell find $(FUZZ_DIR)/obj -name '*.d' 2>/dev/null)
