# metaacl: the two commands a newcomer needs are `make run` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps build test run bench clean

all: build

deps:
	scripts/install-deps

build: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The quickstart: the whole Meta-ACL pipeline on the toy environment (about 40 s on 2 cores):
# a classroom builds the history H, then AGAIN-R, IN-R, ALP-GMM and Random train new students.
# Prints the results table; plots go to results/quickstart/plots. Rerunning resumes (nothing to do).
run: build
	$(BUILD)/metaacl run configs/quickstart.yaml --out results/quickstart

# Speed and memory, side by side with the Python references (installs python3-sklearn).
bench: build
	scripts/install-deps --bench
	$(BUILD)/bench/gmm_select
	$(BUILD)/bench/toy_run --seeds 5 --threads 2
	$(BUILD)/bench/box2d_step

clean:
	rm -rf $(BUILD)
