# gesopt - groove elastic support optimiser for high-speed cylindrical roller
# bearings.  `make run` and `make test` set everything up on a fresh Debian 12
# machine: the deps step installs the Debian packages the build and the tests
# need (apt-get, only the missing ones) and says which.
#
# Switches:
#   make SAN=1 ...     build with -fsanitize=address,undefined (check-asan)
#   make CC=clang ...  build with clang
#   make OPT=-O0 ...   change the optimisation level
#   make FAULT=1 ...   fault-injection build (-DGS_FAULT, AddressSanitizer,
#                      in build-fault/): GS_FAULT_AT=k fails the k-th
#                      allocation (src/base/alloc.h; make check-fault)
#   make WERROR=1 ...  warnings are errors (-Werror)
#   make DEPS=0 ...    skip the package step (deps: no dpkg / apt-get)
#   make ARCH= ...     a portable binary (default: tuned for the build
#                      machine; the planar model's results are the same
#                      bit for bit, since -ffp-contract=off keeps the
#                      compiler from fusing multiply-adds: docs/performance.md)

ifeq ($(origin CC),default)
  CC := gcc
endif
OPT     ?= -O3
ARCH    ?= -march=native
BUILD   ?= build
SAN     ?=
FAULT   ?=
WERROR  ?=
DEPS    ?= 1
BENCH_ARGS ?=

PACKAGES := build-essential pkg-config libnlopt-dev libsundials-dev \
            libsuitesparse-dev liblapack-dev liblapacke-dev libfftw3-dev \
            libyaml-dev libjansson-dev libsqlite3-dev libcriterion-dev \
            gnuplot-nox libopenmpi-dev openmpi-bin clang libclang-rt-14-dev \
            valgrind python3 libgsl-dev time libblas3 liblapack3 \
            libblas-dev libarpack2-dev

WARN    := -Wall -Wextra -Wshadow -Wconversion -Wdouble-promotion \
           -Wstrict-prototypes -Wmissing-prototypes \
           -Werror=implicit-function-declaration
MPI_CFLAGS = $(shell pkg-config --cflags ompi-c 2>/dev/null)
MPI_LIBS   = $(shell pkg-config --libs ompi-c 2>/dev/null)
CPPFLAGS := -Isrc -I. -I/usr/include/suitesparse -D_DEFAULT_SOURCE
ifeq ($(WERROR),1)
  WARN  += -Werror
endif
CFLAGS  := -std=c17 $(OPT) $(ARCH) -ffp-contract=off -g $(WARN) -fopenmp
ifeq ($(SAN),1)
  CFLAGS  += -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
  LDFLAGS += -fsanitize=address,undefined
  BUILD   := build-asan
endif
ifeq ($(FAULT),1)
  CFLAGS  += -DGS_FAULT -fsanitize=address -fno-omit-frame-pointer
  LDFLAGS += -fsanitize=address
  BUILD   := build-fault
endif
# The reference BLAS and LAPACK, pinned: Debian chooses libblas.so.3 and
# liblapack.so.3 by update-alternatives, and a machine where a package pulled
# in OpenBLAS gets its multithreaded kernels, whose last bits follow the
# thread count (mpirun binds each rank to one core): the GP surrogate's
# Cholesky, and with it the optimiser's proposals, then differ between a
# serial and an MPI run and between machines (docs/optimiser.md).  The
# executables look in the reference implementation's own folders first
# (DT_RPATH, which also serves liblapacke's own liblapack.so.3), so every
# Debian 12 machine computes the same doubles.
MULTIARCH := $(shell gcc -print-multiarch 2>/dev/null || echo x86_64-linux-gnu)
REFLAPACK := /usr/lib/$(MULTIARCH)/lapack:/usr/lib/$(MULTIARCH)/blas
LDFLAGS += -Wl,--disable-new-dtags,-rpath,$(REFLAPACK)
# liblapack.so.3 and libblas.so.3 are the executables' own first NEEDED
# entries (not left to --as-needed): CHOLMOD and ARPACK need them too, and
# libcholmod.so.3 carries RUNPATH $ORIGIN, under which the loader ignores
# the executable's RPATH and would take the alternatives' choice (OpenBLAS
# where a package pulled it in); loaded first from REFLAPACK, the reference
# libraries are the ones every later request gets.
LDLIBS  := -Wl,--push-state,--no-as-needed -llapack -lblas -Wl,--pop-state \
           -lsundials_cvode -lsundials_kinsol -lsundials_nvecserial \
           -lsundials_sunlinsoldense -lsundials_sunmatrixdense \
           -lsundials_sunlinsolklu -lsundials_sunmatrixsparse \
           -lsundials_sunnonlinsolnewton -lklu -lamd -lcolamd -lbtf \
           -lcholmod -lsuitesparseconfig -larpack \
           -lnlopt -lgsl -lgslcblas -lfftw3 -lyaml -ljansson -lsqlite3 -llapacke -llapack \
           -lm -fopenmp

ENGINE   := base io physics fe solve signal
# test-only code (the analytic test problem) is in the test build only
TESTONLY_SRC := optim/testfn.c
LIB_SRC  := $(filter-out $(TESTONLY_SRC), \
            $(foreach d,$(ENGINE),$(wildcard src/$(d)/*.c)) \
            $(wildcard optim/*.c) $(wildcard studies/*.c) $(wildcard report/*.c))
CLI_SRC  := $(wildcard src/cli/*.c)
TEST_SRC := $(wildcard tests/test_*.c) tests/helpers.c
BENCH_SRC:= $(wildcard bench/*.c)

LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/%.o)
TEST_OBJ := $(TEST_SRC:%.c=$(BUILD)/%.o)
BENCH_OBJ:= $(BENCH_SRC:%.c=$(BUILD)/%.o)
# The test build of the program: the command line compiled with -DGS_TESTING
# (the GESOPT_TEST_OBJECTIVE switch, src/cli/cli.h cli_eval) and the
# test-only code; the release binary has neither.
TCLI_OBJ := $(CLI_SRC:%.c=$(BUILD)/testing/%.o)
TONLY_OBJ:= $(TESTONLY_SRC:%.c=$(BUILD)/testing/%.o)
TCLI_NOMAIN := $(filter-out $(BUILD)/testing/src/cli/main.o,$(TCLI_OBJ))

ifeq ($(DEPS),0)
  STAMP :=
else
  STAMP := .deps-installed
endif

.PHONY: all deps run test check-asan check-fault check-valgrind bench results fuzz fuzz-short clean man install uninstall FORCE

all: $(BUILD)/gesopt

# Install whatever Debian packages are missing; `apt-get update` once.
deps: .deps-installed
.deps-installed:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "deps: installing:$$missing"; \
	  SUDO=""; [ "$$(id -u)" -ne 0 ] && SUDO=sudo; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing >/dev/null \
	  || { echo "deps: apt-get install failed"; exit 1; }; \
	else echo "deps: all packages present"; fi
	@touch $@

$(BUILD)/testing/%.o: %.c | $(STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) -DGS_TESTING $(MPI_CFLAGS) $(CFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/%.o: %.c | $(STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(MPI_CFLAGS) $(CFLAGS) -MMD -MP -c $< -o $@

$(TEST_OBJ): CPPFLAGS += -DGS_TESTING

# The commit goes into src/base/version.c only; the stamp changes only when
# the commit does, so a new commit rebuilds one file.
GIT_COMMIT := $(shell git describe --always --dirty 2>/dev/null || echo unknown)
$(BUILD)/commit.stamp: FORCE
	@mkdir -p $(BUILD)
	@echo '$(GIT_COMMIT)' | cmp -s - $@ || echo '$(GIT_COMMIT)' > $@
$(BUILD)/src/base/version.o: $(BUILD)/commit.stamp
$(BUILD)/src/base/version.o: CPPFLAGS += -DGESOPT_COMMIT='"$(GIT_COMMIT)"'
FORCE:

# tests drive the commands too (cmd_* from src/cli/cli.h, included as cli/cli.h)

$(BUILD)/gesopt: $(CLI_OBJ) $(LIB_OBJ)
	$(CC) $(LDFLAGS) $^ -o $@ $(LDLIBS) $(MPI_LIBS)

$(BUILD)/gesopt_test: $(TCLI_OBJ) $(TONLY_OBJ) $(LIB_OBJ)
	$(CC) $(LDFLAGS) $^ -o $@ $(LDLIBS) $(MPI_LIBS)

$(BUILD)/gesopt_tests: $(TEST_OBJ) $(TCLI_NOMAIN) $(TONLY_OBJ) $(LIB_OBJ)
	$(CC) $(LDFLAGS) $^ -o $@ $(LDLIBS) $(MPI_LIBS) -lcriterion

$(BUILD)/gesopt_bench: $(BENCH_OBJ) $(LIB_OBJ)
	$(CC) $(LDFLAGS) $^ -o $@ $(LDLIBS) $(MPI_LIBS)

# libFuzzer harness over the config loader and the --set parser.
FUZZ_SRC := tests/fuzz/fuzz_config.c src/io/config_schema.c src/io/config_yaml.c src/io/config_check.c src/io/config_sensor.c src/io/csv_cells.c src/io/config_scenario.c src/io/config_ranges.c src/io/yaml_limits.c src/base/err.c src/base/util.c src/base/alloc.c \
            src/physics/ges.c src/physics/ring.c src/signal/objective.c
FUZZ_TIME ?= 300
build/fuzz_config: $(FUZZ_SRC) $(wildcard src/*/*.h) | $(STAMP)
	@mkdir -p build
	clang -std=c17 -O1 -g -fsanitize=fuzzer,address,undefined $(CPPFLAGS) $(FUZZ_SRC) \
	  -o $@ -lyaml -ljansson -llapacke -llapack -lm

fuzz-short: build/fuzz_config
	@mkdir -p build/fuzz-corpus
	./build/fuzz_config -max_total_time=8 -rss_limit_mb=2048 build/fuzz-corpus tests/fuzz/corpus \
	  2>build/fuzz.log || { tail -40 build/fuzz.log; exit 1; }
	@grep -E "^Done|DONE" build/fuzz.log | tail -1

fuzz: build/fuzz_config
	@mkdir -p build/fuzz-corpus
	./build/fuzz_config -max_total_time=$(FUZZ_TIME) build/fuzz-corpus tests/fuzz/corpus

# The main job: the default staged optimisation (docs/optimiser.md) on a
# budget a new user waits for: RUN_SCREEN screening designs (a sliced Latin
# hypercube, one design per n for 17: every n from 16 to 32, infeasible
# samples moved to the constraint boundary) at the screening fidelity,
# RUN_SEARCH GP expected-improvement designs, RUN_CONFIRM candidates of
# distinct n confirmed at full fidelity with a 12-revolution window, the
# seed's design, the rigid runs, the design run at the config's fidelity and
# the model-form spread: measured end to end in docs/optimiser.md (CPU time
# / 2 under 10 minutes).  The full study is `gesopt optimise
# configs/default.yaml --jobs N` (the config's stage budgets: 48 (rounded up
# to 51, 3 per n) + 24 + 3) or the same under mpirun (README).
# scripts/run.sh resumes an earlier runs/default.
RUN_SCREEN  ?= 17
RUN_SEARCH  ?= 11
RUN_CONFIRM ?= 2
RUN_JOBS    ?= 2

run: $(BUILD)/gesopt
	scripts/run.sh ./$(BUILD)/gesopt $(RUN_SCREEN) $(RUN_SEARCH) $(RUN_CONFIRM) $(RUN_JOBS)

test: $(BUILD)/gesopt $(BUILD)/gesopt_test $(BUILD)/gesopt_tests
	@rm -rf $(BUILD)/cache && mkdir -p $(BUILD)/cache # one FE build per design per run, never a stale one
	GESOPT=./$(BUILD)/gesopt_test GESOPT_CACHE_DIR=$(BUILD)/cache ./$(BUILD)/gesopt_tests --jobs 2
ifneq ($(SAN),1)
	$(MAKE) --no-print-directory fuzz-short
endif

# LSan: Criterion's runner keeps a few allocations until exit (tests/lsan.supp)
check-asan:
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 $(MAKE) SAN=1 test

# Fault injection (Lua's ltests.h): for every k, the k-th allocation of a
# short simulate and of a config load fails; each run must end with a clean
# error (exit 1 or 2 and a message, no crash) and leak nothing (LeakSanitizer).
check-fault:
	$(MAKE) --no-print-directory FAULT=1 OPT=-O1 build-fault/gesopt
	GESOPT=./build-fault/gesopt scripts/check_fault.sh

# valgrind on short runs of the binary: no errors, no leaks
# (a portable build: valgrind 3.19 does not decode AVX-512, which
# -march=native may emit on this machine)
check-valgrind:
	$(MAKE) --no-print-directory ARCH= BUILD=build-valgrind build-valgrind/gesopt
	GESOPT=./build-valgrind/gesopt tests/valgrind.sh

# make bench: the in-process benchmark (bench/bench.c), then the same
# points side by side with commit BENCH_BASE (issue 39's baseline), built
# once from `git archive` into build-base/ with this Makefile's flags, each
# binary on its own configs/default.yaml (bench/compare.py; COMPARE_ARGS,
# e.g. --repeats 3, passed on).  BENCH_BASE= skips the comparison.
BENCH_BASE ?= 462b5fa
BENCH_BASE_DIR = build-base/$(BENCH_BASE)
bench: $(BUILD)/gesopt_bench $(BUILD)/gesopt
	./$(BUILD)/gesopt_bench $(BENCH_ARGS)
ifneq ($(BENCH_BASE),)
	@test -x $(BENCH_BASE_DIR)/build/gesopt || { rm -rf $(BENCH_BASE_DIR) && mkdir -p $(BENCH_BASE_DIR) && \
	  git archive $(BENCH_BASE) | tar -x -C $(BENCH_BASE_DIR) && \
	  $(MAKE) --no-print-directory -C $(BENCH_BASE_DIR) build/gesopt >/dev/null; }
	python3 bench/compare.py --base $(BENCH_BASE_DIR)/build/gesopt \
	  --base-config $(BENCH_BASE_DIR)/configs/default.yaml --new ./$(BUILD)/gesopt \
	  --new-config configs/default.yaml $(COMPARE_ARGS)
endif

results: $(BUILD)/gesopt
	scripts/results.sh 2

# The man page, from the same text as `gesopt help` (src/cli/help.c).
man: $(BUILD)/gesopt.1
$(BUILD)/gesopt.1: $(BUILD)/gesopt
	./$(BUILD)/gesopt help --man > $@

# make install PREFIX=/opt/gesopt DESTDIR=/tmp/stage: the binary, the man
# page, the example configs and the docs.
PREFIX  ?= /usr/local
DESTDIR ?=
install: $(BUILD)/gesopt $(BUILD)/gesopt.1
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1 \
	  $(DESTDIR)$(PREFIX)/share/gesopt/configs $(DESTDIR)$(PREFIX)/share/doc/gesopt
	install -m 755 $(BUILD)/gesopt $(DESTDIR)$(PREFIX)/bin/gesopt
	install -m 644 $(BUILD)/gesopt.1 $(DESTDIR)$(PREFIX)/share/man/man1/gesopt.1
	install -m 644 configs/*.yaml $(DESTDIR)$(PREFIX)/share/gesopt/configs/
	install -m 644 README.md docs/*.md $(DESTDIR)$(PREFIX)/share/doc/gesopt/
	@echo "installed: $(DESTDIR)$(PREFIX)/bin/gesopt, $(DESTDIR)$(PREFIX)/share/man/man1/gesopt.1, \
	$(DESTDIR)$(PREFIX)/share/gesopt/configs/, $(DESTDIR)$(PREFIX)/share/doc/gesopt/"

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/gesopt $(DESTDIR)$(PREFIX)/share/man/man1/gesopt.1
	rm -rf $(DESTDIR)$(PREFIX)/share/gesopt $(DESTDIR)$(PREFIX)/share/doc/gesopt

clean:
	rm -rf build build-asan build-valgrind build-fault

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(TEST_OBJ:.o=.d) $(BENCH_OBJ:.o=.d) \
         $(TCLI_OBJ:.o=.d) $(TONLY_OBJ:.o=.d)
