# taylorc: `make run` (demonstration) and `make test` (the test suite) do all
# set-up on a fresh Debian 12 machine: missing apt packages, CMake configure
# (Release), build on all cores.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

# Sanitizer and fuzz legs (docs/hardening.md): one build, clang-19 when
# installed (libFuzzer needs it), ASan + UBSan on every target, libFuzzer's
# coverage on top when the compiler is clang.
SANITIZE_BUILD ?= build-sanitize
SANITIZE ?= address,undefined
SANITIZE_CXX ?= $(shell command -v clang++-19 >/dev/null 2>&1 && echo clang++-19 || echo c++)
# The suites of `make check-sanitize` (ctest labels = folders of tests/) and
# the targets they need; all suites: SANITIZE_LABELS=. SANITIZE_TARGETS=all
# (the app suites reentry and horus are left to that, for CI time;
# docs/hardening.md).
SANITIZE_LABELS ?= frontend|compiler|llvm|events|tables|runtime|gstop|rk
SANITIZE_TARGETS ?= frontend_tests compiler_tests llvm_tests test_events test_tables runtime_tests gstop_tests \
  rk_tests taylorc
# The largest JIT cases once under the sanitizers: the three HORUS models
# against the interpreter at order 12 only (5 and 25 too in `make test`).
# SANITIZE_EXCLUDE= runs them all.
SANITIZE_EXCLUDE ?= JitVsInterpreter\.CoefficientsAgree/horus[a-z_]*_(5|25)( |$$)
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?=

.PHONY: all deps configure build test run bench clean format check-sanitize fuzz

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

run: build
	@bash scripts/demo.sh $(BUILD)

bench: build
	@bash scripts/bench.sh $(BUILD)

$(SANITIZE_BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_CXX_COMPILER=$(SANITIZE_CXX) -DTAYLORC_SANITIZE=$(SANITIZE) \
	  $(if $(findstring clang,$(SANITIZE_CXX)),-DTAYLORC_FUZZ=ON) -DTAYLORC_BUILD_BENCH=OFF $(CMAKE_FLAGS)

check-sanitize: $(SANITIZE_BUILD)/CMakeCache.txt
	cmake --build $(SANITIZE_BUILD) -j $(JOBS) --target $(SANITIZE_TARGETS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$(CURDIR)/cmake/ubsan.supp \
	LSAN_OPTIONS=suppressions=$(CURDIR)/cmake/lsan.supp \
	  ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j $(JOBS) -L '$(SANITIZE_LABELS)' \
	  $(if $(SANITIZE_EXCLUDE),-E '$(SANITIZE_EXCLUDE)')

fuzz: $(SANITIZE_BUILD)/CMakeCache.txt
	@grep -q 'TAYLORC_FUZZ:BOOL=ON' $(SANITIZE_BUILD)/CMakeCache.txt || \
	  { echo "make fuzz: needs clang-19 and libfuzzer-19-dev ($(SANITIZE_BUILD) was configured without)"; exit 2; }
	cmake --build $(SANITIZE_BUILD) -j $(JOBS) --target $(if $(FUZZ_TARGETS),$(FUZZ_TARGETS),fuzz_targets)
	LSAN_OPTIONS=suppressions=$(CURDIR)/cmake/lsan.supp bash fuzz/run.sh $(SANITIZE_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

format:
	find compiler runtime apps tests bench fuzz -name '*.?pp' | xargs clang-format -i

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD)
