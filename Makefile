# uvtrack quick start: `make run` and `make test` on a fresh Debian 12 machine.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
OUT ?= out

.PHONY: deps deps-fuzz configure build run test test-sanitize fuzz-build fuzz fuzz-ci bench clean

deps:
	@bash scripts/install_deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DUVTRACK_BUILD_TESTS=ON \
	  -DUVTRACK_BUILD_EXAMPLES=ON -DUVTRACK_BUILD_BENCHMARKS=ON > /dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	$(BUILD_DIR)/apps/uvtrack/uvtrack compare scenarios/default.yaml --out $(OUT)/default

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# The test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (separate build folder;
# every finding fails the test that triggers it). Slower than `make test`; not part of CI's run.
# Without the Python module: an instrumented extension cannot be loaded by an uninstrumented python3.
SAN_DIR ?= build-sanitize
SAN_FLAGS = -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
test-sanitize: deps
	@cmake -S . -B $(SAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DUVTRACK_BUILD_TESTS=ON \
	  -DUVTRACK_BUILD_EXAMPLES=OFF -DUVTRACK_BUILD_BENCHMARKS=OFF -DUVTRACK_WITH_PYTHON=OFF -DUVTRACK_WITH_MPI=OFF \
	  -DUVTRACK_TEST_TIMEOUT=3000 "-DCMAKE_CXX_FLAGS=$(SAN_FLAGS)" "-DCMAKE_EXE_LINKER_FLAGS=$(SAN_FLAGS)" > /dev/null
	@cmake --build $(SAN_DIR) -j $(JOBS)
	cd $(SAN_DIR) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS)

# libFuzzer harnesses (fuzz/, docs/fuzzing.md): clang builds the library with ASan + UBSan and
# coverage instrumentation into build-fuzz/. `make fuzz` runs every harness FUZZ_SECONDS each;
# `make fuzz-ci` a bounded FUZZ_CI_SECONDS each with libFuzzer seed FUZZ_CI_SEED (CI runs it after
# `make test`, .ci/run). A finding fails the target; its input is in build-fuzz/findings/<harness>/.
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_CI_SECONDS ?= 25
FUZZ_CI_SEED ?= 1
FUZZ_CXX ?= clang++-14
FUZZ_FLAGS = -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
deps-fuzz:
	@bash scripts/install_deps.sh --fuzz

fuzz-build: deps-fuzz
	@cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=$(FUZZ_CXX) \
	  -DUVTRACK_BUILD_FUZZERS=ON -DUVTRACK_BUILD_TESTS=OFF -DUVTRACK_BUILD_EXAMPLES=OFF \
	  -DUVTRACK_BUILD_BENCHMARKS=OFF -DUVTRACK_WITH_PYTHON=OFF -DUVTRACK_WITH_MPI=OFF "-DCMAKE_CXX_FLAGS=$(FUZZ_FLAGS)" \
	  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" > /dev/null
	@cmake --build $(FUZZ_DIR) -j $(JOBS) --target uvtrack_fuzzers uvtrack_cli

fuzz: fuzz-build
	bash scripts/fuzz.sh $(FUZZ_DIR) $(FUZZ_SECONDS)

fuzz-ci: fuzz-build
	FUZZ_SEED=$(FUZZ_CI_SEED) bash scripts/fuzz.sh $(FUZZ_DIR) $(FUZZ_CI_SECONDS)

bench: build
	$(BUILD_DIR)/benchmarks/uvtrack_benchmarks

clean:
	rm -rf $(BUILD_DIR) $(SAN_DIR) $(FUZZ_DIR) $(OUT)
