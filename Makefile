# uvtrack quick start: `make run` and `make test` on a fresh Debian 12 machine.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
OUT ?= out

.PHONY: deps configure build run test test-sanitize bench clean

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
SAN_DIR ?= build-sanitize
SAN_FLAGS = -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
test-sanitize: deps
	@cmake -S . -B $(SAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DUVTRACK_BUILD_TESTS=ON \
	  -DUVTRACK_BUILD_EXAMPLES=OFF -DUVTRACK_BUILD_BENCHMARKS=OFF \
	  "-DCMAKE_CXX_FLAGS=$(SAN_FLAGS)" "-DCMAKE_EXE_LINKER_FLAGS=$(SAN_FLAGS)" > /dev/null
	@cmake --build $(SAN_DIR) -j $(JOBS)
	cd $(SAN_DIR) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS)

bench: build
	$(BUILD_DIR)/benchmarks/uvtrack_benchmarks

clean:
	rm -rf $(BUILD_DIR) $(SAN_DIR) $(OUT)
