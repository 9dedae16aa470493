# Sift — the two commands of the README's Quick start, and a few more.
#   make demo   install missing Debian packages, build Release, run the flagship demo
#   make study  the paper's whole study into build/study (sift study; under a minute)
#   make test   install, build Release, run the whole test suite through ctest
#   make asan   the test suite under AddressSanitizer + UndefinedBehaviorSanitizer
#   make plain-sundials  the sim tests with SUNDIALS' own kernels (SIFT_CVODE_WORKAROUNDS=OFF)
#   make tidy   clang-tidy-14 (.clang-tidy) over the library sources; fails on any finding
#   make format / format-check, make fuzz (the readers and the option parser), make bench, make clean
# Packages come from .ci/packages.txt (the one list; .ci/run reads it too).
JOBS ?= $(shell nproc)
CMAKE_ARGS ?=
FUZZ_SECONDS ?= 60
FUZZERS := csv audio npy config args
SIFT := build/release/bin/sift
FORMAT_FILES = $(shell git ls-files '*.cpp' '*.hpp' 2>/dev/null | grep -v '^tests/include_check/bad_tree/')

.PHONY: all deps configure build demo study test asan plain-sundials tidy format format-check fuzz bench clean

all: build

deps:
	@.ci/install-deps.sh

configure: deps
	cmake --preset release $(CMAKE_ARGS)

build: configure
	cmake --build --preset release -j $(JOBS)

demo: build
	@samples/demo.sh $(SIFT)

study: build
	$(SIFT) study build/study --force

test: build
	ctest --preset release -j $(JOBS)

asan: deps
	cmake --preset asan $(CMAKE_ARGS)
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS)

# sim_tests only (no CLI, benchmarks or samples), on SUNDIALS' serial vector, SUNLinSol_Dense and
# CVodeGetDky instead of Sift's workarounds for Debian's -O0 build of SUNDIALS.
plain-sundials: deps
	cmake --preset plain-sundials $(CMAKE_ARGS)
	cmake --build --preset plain-sundials -j $(JOBS)
	ctest --preset plain-sundials -j $(JOBS)

# The library sources (the files their CMakeLists compile) and, through .clang-tidy's
# HeaderFilterRegex, the Sift headers they include; compile commands from the configure-only
# `tidy` preset, so clang-tidy sees clang++-14's own flags whatever build/release was given.
# sim/ first: three of its files (Eigen's eigensolver, fixed-size kernels) take 20 s each, a
# third of the whole, and should not be the last ones left running.
TIDY_FILES = $(wildcard sim/src/*.cpp sim/src/cvode/*.cpp hht/src/*.cpp fft/src/*.cpp)
tidy:
	@command -v clang-tidy-14 >/dev/null || { echo "make tidy: needs clang-tidy-14 (apt-get install clang-tidy-14)" >&2; exit 1; }
	@cmake --preset tidy >/dev/null
	@echo "tidy: clang-tidy-14 over $(words $(TIDY_FILES)) files of fft/src, hht/src, sim/src ($(JOBS) jobs)"
	@start=$$(date +%s); \
	printf '%s\n' $(TIDY_FILES) | xargs -P $(JOBS) -n 1 clang-tidy-14 -p build/tidy --quiet \
	  > build/tidy/tidy.log 2>&1; rc=$$?; \
	grep -v -e ' warnings\{0,1\} generated\.$$' build/tidy/tidy.log; \
	echo "tidy: $$( [ $$rc -eq 0 ] && echo 'no findings' || echo 'FINDINGS (above)' ) in $$(( $$(date +%s) - start )) s"; \
	exit $$rc

format:
	clang-format -i $(FORMAT_FILES)

format-check:
	@clang-format --dry-run --Werror $(FORMAT_FILES)
	@echo "format-check: $(words $(FORMAT_FILES)) files formatted as .clang-format says"

fuzz: deps
	cmake --preset fuzz $(CMAKE_ARGS)
	cmake --build --preset fuzz -j $(JOBS) --target $(addprefix fuzz_,$(FUZZERS))
	@# The readers, the configuration reader and the option parser are fuzzed at once
	@# (FUZZ_SECONDS each, side by side on the cores); a fuzzer with tests/fuzz/NAME.dict gets it
	@# as its dictionary.
	@pids=""; for f in $(FUZZERS); do \
	  work=build/fuzz/corpus-$$f; rm -rf $$work; mkdir -p $$work; \
	  dict=""; [ -f tests/fuzz/$$f.dict ] && dict=-dict=tests/fuzz/$$f.dict; \
	  echo "fuzz: $$f for $(FUZZ_SECONDS) s"; \
	  build/fuzz/tests/fuzz/fuzz_$$f -max_total_time=$(FUZZ_SECONDS) -timeout=10 $$dict \
	    -rss_limit_mb=2048 -seed=1 -print_final_stats=1 -artifact_prefix=build/fuzz/ $$work tests/fuzz/corpus/$$f \
	    2> build/fuzz/fuzz_$$f.log & pids="$$pids $$!"; \
	done; \
	failed=0; for p in $$pids; do wait $$p || failed=1; done; \
	for f in $(FUZZERS); do \
	  if grep -qE "ERROR: libFuzzer|ERROR: AddressSanitizer|runtime error|SUMMARY: " build/fuzz/fuzz_$$f.log; then \
	    failed=1; tail -50 build/fuzz/fuzz_$$f.log; fi; \
	  echo "fuzz $$f: $$(grep -E '^stat::number_of_executed_units' build/fuzz/fuzz_$$f.log)"; \
	done; exit $$failed

bench: build
	$(SIFT) bench stft
	$(SIFT) bench emd
	$(SIFT) bench sim

clean:
	rm -rf build
