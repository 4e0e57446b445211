# Thin wrapper around CMake: `make` builds ./paco_mt10, `make test` builds and runs every suite.
BUILD ?= build/release
JOBS  ?= $(shell nproc)

.PHONY: all test sanitize clean deps

all: $(BUILD)/Makefile
	cmake --build $(BUILD) -j $(JOBS)
	ln -sf $(BUILD)/paco_mt10 paco_mt10

$(BUILD)/Makefile: CMakeLists.txt
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

test: all
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# every suite under AddressSanitizer + UBSan in build/asan (a debugging check: ~25 min on 2 cores
# from scratch; not part of CI). The allocation counters of test_nn / test_env_alloc are off there.
SAN_FLAGS = -fsanitize=address,undefined -fno-omit-frame-pointer
sanitize:
	cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS="$(SAN_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS="$(SAN_FLAGS)"
	cmake --build build/asan -j $(JOBS)
	cd build/asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j $(JOBS) --timeout 1200

deps:
	bash run/install_deps.sh

clean:
	rm -rf build paco_mt10
