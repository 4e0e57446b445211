# Thin wrapper around CMake: `make` builds ./paco_mt10, `make test` builds and runs every suite.
BUILD ?= build/release
JOBS  ?= $(shell nproc)

.PHONY: all test clean deps

all: $(BUILD)/Makefile
	cmake --build $(BUILD) -j $(JOBS)
	ln -sf $(BUILD)/paco_mt10 paco_mt10

$(BUILD)/Makefile: CMakeLists.txt
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

test: all
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

deps:
	bash run/install_deps.sh

clean:
	rm -rf build paco_mt10
