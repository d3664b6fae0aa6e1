# Fuzzing (libFuzzer, clang): `make fuzz` builds the harnesses of fuzz/ and
# runs each for FUZZ_SECONDS on a scratch copy of its seed corpus; it fails
# if any harness finds a crash, leak, UB or slow input (the input is kept in
# build-fuzz/run/HARNESS/).  `make fuzz-build` only builds.  Included from
# the top Makefile; see fuzz/README.md.
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_BUILD   ?= build-fuzz
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_CFLAGS  := $(CSTD) $(WARN) -O1 -g -fno-omit-frame-pointer $(FUZZ_SAN) \
                -Ilib -Itrack2d -Iground2d -Iground3d -Ipipeline -Itrackfreq -I/usr/include/suitesparse
FUZZ_HARNESSES := case record table esc forces signals power green3d history assess sound

# The library sources compiled for the fuzzer (coverage and sanitizers), in
# their own folder: never mixed with build/.
FUZZ_LIB_OBJ := $(patsubst %.c,$(FUZZ_BUILD)/%.o,$(LIB_SRC) $(T2_SRC) $(G2_SRC) $(G3_SRC) $(PL_SRC) $(TF_SRC))
FUZZ_BINS    := $(FUZZ_HARNESSES:%=$(FUZZ_BUILD)/fuzz_%)

.PHONY: fuzz fuzz-build fuzz-clean $(FUZZ_HARNESSES:%=fuzz-run-%)

fuzz-build: $(FUZZ_BINS)

$(FUZZ_BUILD)/%.o: %.c $(wildcard lib/*.h track2d/*.h ground2d/*.h ground3d/*.h pipeline/*.h trackfreq/*.h)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@

$(FUZZ_BUILD)/librailvib-fuzz.a: $(FUZZ_LIB_OBJ)
	rm -f $@
	$(AR) rcs $@ $^

$(FUZZ_BUILD)/fuzz_%: fuzz/fuzz_%.c fuzz/fuzz_stream.h $(FUZZ_BUILD)/librailvib-fuzz.a
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer $< $(FUZZ_BUILD)/librailvib-fuzz.a \
	    $(LDLIBS) -o $@

# Every harness runs (FUZZ_JOBS at a time: each is single-threaded), then
# the target fails if any found something.
FUZZ_JOBS ?= 2

fuzz: fuzz-build
	@$(MAKE) --no-print-directory -k -j$(FUZZ_JOBS) $(FUZZ_HARNESSES:%=fuzz-run-%) || \
	    { echo "fuzz: FINDINGS (see above)"; exit 1; }
	@echo "fuzz: no findings"

$(FUZZ_HARNESSES:%=fuzz-run-%): fuzz-run-%:
	@sh fuzz/run.sh "$*" "$(FUZZ_BUILD)" "$(FUZZ_SECONDS)"

fuzz-clean:
	rm -rf $(FUZZ_BUILD)

clean: fuzz-clean
