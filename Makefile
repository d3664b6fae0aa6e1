# railvib — build, test and check targets.  See README.md.
CC      ?= cc
CSTD    := -std=c11 -D_DEFAULT_SOURCE
WARN    := -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes
OPT     ?= -O2 -g
CFLAGS  += $(CSTD) $(WARN) $(OPT) -Ilib -Itrack2d -Iground2d -Iground3d -Ipipeline -I/usr/include/suitesparse
LDLIBS  := -lumfpack -lcholmod -lamd -lsuitesparseconfig -llapack -lblas -lyaml -lm
BUILD   ?= build
BIN     ?= bin

LIB_SRC := $(wildcard lib/*.c)
T2_SRC  := $(filter-out track2d/main.c,$(wildcard track2d/*.c))
G2_SRC  := $(filter-out ground2d/main.c,$(wildcard ground2d/*.c))
G3_SRC  := $(filter-out ground3d/main.c,$(wildcard ground3d/*.c))
PL_SRC  := $(filter-out pipeline/main.c,$(wildcard pipeline/*.c))
LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/%.o)
T2_OBJ  := $(T2_SRC:%.c=$(BUILD)/%.o)
G2_OBJ  := $(G2_SRC:%.c=$(BUILD)/%.o)
G3_OBJ  := $(G3_SRC:%.c=$(BUILD)/%.o)
PL_OBJ  := $(PL_SRC:%.c=$(BUILD)/%.o)
TEST_SRC := $(wildcard tests/unit/test_*.c)
TEST_BIN := $(TEST_SRC:tests/unit/%.c=$(BUILD)/tests/%)

.PHONY: all test clean sanitize valgrind bench docs main plots

all: $(BIN)/track2d $(BIN)/ground2d $(BIN)/ground3d $(BIN)/pipeline $(TEST_BIN)

$(BUILD)/%.o: %.c $(wildcard lib/*.h track2d/*.h ground2d/*.h ground3d/*.h pipeline/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/librailvib.a: $(LIB_OBJ)
	$(AR) rcs $@ $^

$(BUILD)/libtrack2d.a: $(T2_OBJ)
	$(AR) rcs $@ $^

$(BUILD)/libground2d.a: $(G2_OBJ)
	$(AR) rcs $@ $^

$(BUILD)/libground3d.a: $(G3_OBJ)
	$(AR) rcs $@ $^

$(BUILD)/libpipeline.a: $(PL_OBJ)
	$(AR) rcs $@ $^

$(BIN)/pipeline: $(BUILD)/pipeline/main.o $(BUILD)/libpipeline.a $(BUILD)/libtrack2d.a $(BUILD)/libground2d.a $(BUILD)/libground3d.a $(BUILD)/librailvib.a
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

$(BIN)/track2d: $(BUILD)/track2d/main.o $(BUILD)/libtrack2d.a $(BUILD)/librailvib.a
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

# The ground programs check the track sections with track2d's schema
# (lib/rv_schemas.c): libtrack2d after librailvib, which refers to it.
$(BIN)/ground2d: $(BUILD)/ground2d/main.o $(BUILD)/libground2d.a $(BUILD)/librailvib.a $(BUILD)/libtrack2d.a
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

$(BIN)/ground3d: $(BUILD)/ground3d/main.o $(BUILD)/libground3d.a $(BUILD)/librailvib.a $(BUILD)/libtrack2d.a
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

TEST_LIBS := $(BUILD)/libpipeline.a $(BUILD)/libtrack2d.a $(BUILD)/libground2d.a $(BUILD)/libground3d.a $(BUILD)/librailvib.a $(BUILD)/libtrack2d.a
TEST_EXTRA := $(wildcard tests/unit/lamb2d.c tests/unit/lamb3d.c)

$(BUILD)/bench/%: tests/bench/%.c $(TEST_LIBS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $< $(TEST_LIBS) $(LDLIBS) -o $@

$(BUILD)/tests/%: tests/unit/%.c $(wildcard tests/unit/*.h) $(TEST_EXTRA) $(TEST_LIBS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -Itests/unit $< $(TEST_EXTRA) $(TEST_LIBS) $(LDLIBS) -o $@

# The whole suite: unit and verification tests, then command-line runs.
test: all
	@BUILD=$(BUILD) BIN=$(BIN) sh tests/run.sh

# The suite again under AddressSanitizer and UndefinedBehaviorSanitizer.
sanitize:
	$(MAKE) BUILD=build-san BIN=build-san/bin OPT="-O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all" LDFLAGS="-fsanitize=address,undefined" test

# The programs under valgrind memcheck: short runs through every path.
valgrind: all
	@BUILD=$(BUILD) BIN=$(BIN) sh tests/run.sh valgrind

# The main job: the sweep of Zakeri et al. through both stages, with its tables and
# plots in results/seed-sweep/ (and the reference case alone in
# results/reference/).
main: all
	@mkdir -p results/reference
	$(BIN)/track2d cases/reference.yaml -o results/reference/load.tsv
	$(BIN)/ground2d cases/reference.yaml --load results/reference/load.tsv \
	    -o results/reference/ppv.tsv --history results/reference/velocity.tsv \
	    --surface results/reference/surface.tsv
	$(BIN)/pipeline cases/seed-sweep.yaml -o results/seed-sweep -j 2
	$(BIN)/pipeline cases/ground-stages.yaml -o results/ground-stages -j 2
	@echo "tables: results/seed-sweep/runs.tsv, regression.tsv, regression.md; plots: results/seed-sweep/plots/"
	@echo "both ground stages: results/ground-stages/runs.tsv; PPV against distance: results/ground-stages/plots/ppv_vs_distance.png"

# Every figure of a sweep folder drawn again with the scripts in plots/
# (after editing one: a colour, a title): make plots DIR=results/x.
plots:
	@test -n "$(DIR)" && test -f "$(DIR)/plots/Makefile" || \
	    { echo "usage: make plots DIR=SWEEP_FOLDER (one the pipeline made)" >&2; exit 2; }
	$(MAKE) -s -C "$(DIR)/plots" SCRIPTS="$(CURDIR)/plots"

# Speed figures (never asserted by tests): see docs/performance.md.
bench: all $(BUILD)/bench/bench_solvers
	@BUILD=$(BUILD) BIN=$(BIN) sh tests/bench.sh

docs: $(BIN)/track2d $(BIN)/ground2d
	sh docs/make-keys.sh $(BIN) > docs/case-keys.md.tmp && mv docs/case-keys.md.tmp docs/case-keys.md

include fuzz/fuzz.mk

clean:
	rm -rf build build-san bin results
